# The readers' fuzz targets. With EMDEM_FUZZ (clang) each is a libFuzzer binary fuzz_NAME
# (scripts/fuzz.sh runs them); in every other build each is linked with replay.cpp into
# fuzz_replay_NAME, and the test FuzzCorpus.NAME runs the kept corpus (corpus/NAME) through it.
set(EMDEM_FUZZ_TARGETS case stl particle_csv lammps_data psd checkpoint)
foreach(t IN LISTS EMDEM_FUZZ_TARGETS)
  if(EMDEM_FUZZ)
    set(exe fuzz_${t})
    add_executable(${exe} ${t}.cpp)
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
  else()
    set(exe fuzz_replay_${t})
    add_executable(${exe} ${t}.cpp replay.cpp)
    add_test(NAME FuzzCorpus.${t} COMMAND ${exe} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
    set_tests_properties(FuzzCorpus.${t} PROPERTIES LABELS unit)
  endif()
  target_link_libraries(${exe} PRIVATE emdem_lib)
  target_compile_definitions(${exe} PRIVATE EMDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
