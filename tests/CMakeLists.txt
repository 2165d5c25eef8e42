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
