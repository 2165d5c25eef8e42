find_package(GTest REQUIRED)
include(GoogleTest)

string(JOIN "," EMDEM_LAYER_LIST ${EMDEM_LAYERS})

function(emdem_test name label)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE emdem_lib GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE EMDEM_BIN="$<TARGET_FILE:emdem>"
                                             EMDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             EMDEM_LAYERS="${EMDEM_LAYER_LIST}")
  add_dependencies(${name} emdem)
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

emdem_test(test_units unit)
emdem_test(test_contact unit)
emdem_test(test_walls unit)
emdem_test(test_engine unit)
emdem_test(test_cli e2e)
emdem_test(test_electric unit)
emdem_test(test_rigs e2e)
emdem_test(test_bonds unit)
emdem_test(test_pack unit)
emdem_test(test_layers unit)
emdem_test(test_stages e2e)
emdem_test(test_models unit)
emdem_test(test_keys unit)
emdem_test(test_hpt e2e)
emdem_test(test_sweep e2e)
emdem_test(test_triaxial e2e)
emdem_test(test_files unit)

# The Python package (python/emdem: the engine module and the readers) under Debian's
# interpreter, with pytest, against runs of the emdem just built.
find_program(EMDEM_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(EMDEM_SYSTEM_PYTHON)
  execute_process(COMMAND ${EMDEM_SYSTEM_PYTHON} -c "import pytest, numpy" RESULT_VARIABLE EMDEM_PYTEST_MISSING
                  OUTPUT_QUIET ERROR_QUIET)
endif()
if(EMDEM_SYSTEM_PYTHON AND NOT EMDEM_PYTEST_MISSING)
  add_test(NAME python_package
           COMMAND ${EMDEM_SYSTEM_PYTHON} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/python/tests
                   --ignore=${PROJECT_SOURCE_DIR}/python/tests/test_tools.py)
  set_tests_properties(python_package PROPERTIES LABELS python ENVIRONMENT "EMDEM_BIN=$<TARGET_FILE:emdem>")
  # the docs' tools (tools/*.py) on small runs: Python code, whose emdem runs are ordinary sweeps,
  # so the sanitizer build leaves them out (label tools)
  add_test(NAME python_tools
           COMMAND ${EMDEM_SYSTEM_PYTHON} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/python/tests/test_tools.py)
  set_tests_properties(python_tools PROPERTIES LABELS "python;tools" ENVIRONMENT "EMDEM_BIN=$<TARGET_FILE:emdem>")
else()
  message(WARNING "python3-pytest or python3-numpy missing for /usr/bin/python3: the Python reader tests are left out (scripts/bootstrap.sh installs them)")
endif()

# emdem-lammps against emdem's own network and the closed conditions of tests/lammps/check.sh
# (label mpi); where emdem-lammps is not built each says so and counts as skipped
set(EMDEM_MPI_CHECKS "same 1" "same 2" "floating 2" "open 1" "run 2" "errors 1" "keys 1" "periodic 1" "periodic 2" "servo 1" "servo 2" "law 1")
foreach(check IN LISTS EMDEM_MPI_CHECKS)
  string(REPLACE " " "_" name "lammps_${check}")
  separate_arguments(args UNIX_COMMAND "${check}")
  list(GET args 1 ranks)
  if(EMDEM_HAVE_LAMMPS_DRIVER)
    add_test(NAME ${name} COMMAND ${PROJECT_SOURCE_DIR}/tests/lammps/check.sh $<TARGET_FILE:emdem>
                                  $<TARGET_FILE:emdem-lammps> ${args})
    set_tests_properties(${name} PROPERTIES LABELS mpi PROCESSORS ${ranks} SKIP_RETURN_CODE 77)
  else()
    add_test(NAME ${name} COMMAND sh -c "echo 'skipped: emdem-lammps is not built (it needs liblammps-dev, an MPI and libhypre-dev; scripts/bootstrap.sh installs them)'; exit 77")
    set_tests_properties(${name} PROPERTIES LABELS mpi SKIP_RETURN_CODE 77)
  endif()
endforeach()
