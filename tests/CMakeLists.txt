include(GoogleTest)

# One GoogleTest binary per area; strict warnings as errors for test code.
function(carrt_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE carrt::engine GTest::gtest_main carrt_warnings)
  target_compile_options(${name} PRIVATE -Werror)
  target_compile_definitions(${name} PRIVATE
    CARRT_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios"
    CARRT_CLI_PATH="$<TARGET_FILE:carrt>")
  add_dependencies(${name} carrt)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

carrt_add_test(costs_test costs_test.cc)
carrt_add_test(collision_test collision_test.cc)
carrt_add_test(kd_index_test kd_index_test.cc)
carrt_add_test(kernels_batch_test kernels_batch_test.cc)
carrt_add_test(profile_test profile_test.cc)
carrt_add_test(scenario_test scenario_test.cc)
carrt_add_test(planner_test planner_test.cc)
carrt_add_test(shipped_scenarios_test shipped_scenarios_test.cc)
carrt_add_test(cli_errors_test cli_errors_test.cc)

# The CLI's result file, held against the independent standard-library checker.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME check_result_py
           COMMAND ${CMAKE_COMMAND}
                   -DCARRT=$<TARGET_FILE:carrt>
                   -DPYTHON=${Python3_EXECUTABLE}
                   -DCHECKER=${PROJECT_SOURCE_DIR}/tools/check_result.py
                   -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_result.cmake)
endif()
