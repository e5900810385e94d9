include(GoogleTest)

# Strict warnings as errors for test code.
function(carrt_strict_test_code name)
  target_link_libraries(${name} PRIVATE carrt_warnings)
  # GCC 12 reports false (maybe-)uninitialized warnings inside its own AVX-512 intrinsics
  # headers (reached through xsimd and Eigen) in native builds: keep them as warnings.
  # (Clang has no -Wmaybe-uninitialized.)
  target_compile_options(${name} PRIVATE -Werror
    $<$<CXX_COMPILER_ID:GNU>:-Wno-error=maybe-uninitialized -Wno-error=uninitialized>)
endfunction()

# One GoogleTest binary per area.
function(carrt_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE carrt::engine GTest::gtest_main)
  carrt_strict_test_code(${name})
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
carrt_add_test(reference_test reference_test.cc)
carrt_add_test(ce_sampling_test ce_sampling_test.cc)
carrt_add_test(arm_test arm_test.cc)
carrt_add_test(parallel_test parallel_test.cc)
carrt_add_test(polish_test polish_test.cc)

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
  # tools/scatter_obstacles.py: 3 000 obstacles on a shipped scenario, planned with
  # the obstacle grid (carrt-m's rollouts, rrtstar's edges) and checked.
  add_test(NAME scatter_obstacles_py
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/scatter_test.py
                   --carrt $<TARGET_FILE:carrt> --source-dir ${PROJECT_SOURCE_DIR}
                   --work-dir ${CMAKE_CURRENT_BINARY_DIR}/scatter)
  # tools/param_study.py: iteration-limited studies on shipped and generated
  # scenarios, settings reaching the solves, reuse of unchanged configs, bad input.
  add_test(NAME param_study_py
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/param_study_test.py
                   --carrt $<TARGET_FILE:carrt> --source-dir ${PROJECT_SOURCE_DIR}
                   --work-dir ${CMAKE_CURRENT_BINARY_DIR}/param_study)
  # tools/speedup_ab.py on one case, the CLI against itself: iteration-bounded
  # throughout, so it checks the table and that one- and two-thread solves agree,
  # never a time.
  add_test(NAME speedup_ab_py
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/speedup_ab.py
                   --old $<TARGET_FILE:carrt> --new $<TARGET_FILE:carrt>
                   --scenarios ${PROJECT_SOURCE_DIR}/scenarios/shared/p1-s2.json
                   --ref ${PROJECT_SOURCE_DIR}/scenarios/shared/README.md
                   --seeds 1 --reps 1 --search-iterations 300 --pin-core -1)
  set_tests_properties(speedup_ab_py PROPERTIES
                       PASS_REGULAR_EXPRESSION "median over scenarios: old [0-9.]+x, new [0-9.]+x")
endif()

# The sources follow the root .clang-format. Only with the clang-format of
# Debian 12 (14): other versions format some constructs differently.
find_program(CARRT_CLANG_FORMAT NAMES clang-format-14 clang-format)
if(CARRT_CLANG_FORMAT)
  execute_process(COMMAND "${CARRT_CLANG_FORMAT}" --version OUTPUT_VARIABLE carrt_cf_version)
  if(carrt_cf_version MATCHES "version 14\\.")
    add_test(NAME clang_format_check
             COMMAND ${CMAKE_COMMAND} -DCLANG_FORMAT=${CARRT_CLANG_FORMAT} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/format_check.cmake)
  endif()
endif()

# The installed package: cmake --install into a fresh prefix, then build and run
# examples/ against it with find_package(carrt) (tests/install_and_consume.cmake).
add_test(NAME install_and_consume
         COMMAND ${CMAKE_COMMAND}
                 -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_and_consume
                 -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
                 -DBUILD_TYPE=$<IF:$<CONFIG:>,Release,$<CONFIG>>
                 -DBINDIR=${CMAKE_INSTALL_BINDIR}
                 -DLIBDIR=${CMAKE_INSTALL_LIBDIR}
                 -DINCLUDEDIR=${CMAKE_INSTALL_INCLUDEDIR}
                 -DDATADIR=${CMAKE_INSTALL_DATADIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install_and_consume.cmake)
set_tests_properties(install_and_consume PROPERTIES TIMEOUT 110)

# Pictures: tools/render.py and `carrt render` on a 500-iteration plan of
# scenarios/p1o-s2.json (tests/render_test.py), with a python3 that has matplotlib
# and numpy (Debian's /usr/bin/python3 when the first python3 found lacks them).
set(carrt_render_python "")
foreach(py ${Python3_EXECUTABLE} /usr/bin/python3)
  if(NOT carrt_render_python AND EXISTS "${py}")
    execute_process(COMMAND "${py}" -c "import matplotlib, numpy"
                    RESULT_VARIABLE carrt_mpl_rc OUTPUT_QUIET ERROR_QUIET)
    if(carrt_mpl_rc EQUAL 0)
      set(carrt_render_python "${py}")
    endif()
  endif()
endforeach()
if(carrt_render_python)
  foreach(case plan png png-custom-size svg unsolved other-scenario path-3d missing-path malformed cli
               arm-png arm-wrong-dimension arm-missing-path)
    add_test(NAME render_${case}
             COMMAND ${carrt_render_python} ${CMAKE_CURRENT_SOURCE_DIR}/render_test.py ${case}
                     --carrt $<TARGET_FILE:carrt>
                     --render ${PROJECT_SOURCE_DIR}/tools/render.py
                     --source-dir ${PROJECT_SOURCE_DIR}
                     --work-dir ${CMAKE_CURRENT_BINARY_DIR}/render)
    if(case STREQUAL "plan")
      set_tests_properties(render_${case} PROPERTIES FIXTURES_SETUP carrt_render_plan)
    else()
      set_tests_properties(render_${case} PROPERTIES FIXTURES_REQUIRED carrt_render_plan)
    endif()
  endforeach()
else()
  message(STATUS "carrt: rendering tests skipped (no python3 with matplotlib and numpy; "
                 "apt-get install python3-matplotlib python3-numpy)")
endif()

# The benchmark runner (tools/bench_runner.cc, `carrt bench`).
carrt_add_test(bench_runner_test bench_runner_test.cc)
target_link_libraries(bench_runner_test PRIVATE carrt_bench)
# `carrt bench` end to end: a tiny iteration-bounded suite (outputs, OMPL logs read by
# ompl_benchmark_statistics when installed, figures) and a sweep killed with SIGKILL
# and resumed (tests/bench_e2e_test.py).
if(Python3_Interpreter_FOUND)
  set(carrt_bench_python ${Python3_EXECUTABLE})
  if(carrt_render_python)
    set(carrt_bench_python ${carrt_render_python})  # with matplotlib: the figures are checked too
  endif()
  foreach(case quick-like kill)
    add_test(NAME bench_e2e_${case}
             COMMAND ${carrt_bench_python} ${CMAKE_CURRENT_SOURCE_DIR}/bench_e2e_test.py ${case}
                     --carrt $<TARGET_FILE:carrt> --source-dir ${PROJECT_SOURCE_DIR}
                     --work-dir ${CMAKE_CURRENT_BINARY_DIR}/bench_e2e)
    set_tests_properties(bench_e2e_${case} PROPERTIES TIMEOUT 300)
  endforeach()
endif()
# What CI runs of the benchmark suite: the --quick preset (about a minute on 2 cores;
# time-limited, so it checks that the sweep completes, not its numbers).
add_test(NAME bench_quick
         COMMAND sh -c "rm -rf '${CMAKE_CURRENT_BINARY_DIR}/bench_quick' && '$<TARGET_FILE:carrt>' bench --quick --jobs 2 --no-progress --out '${CMAKE_CURRENT_BINARY_DIR}/bench_quick'")
set_tests_properties(bench_quick PROPERTIES TIMEOUT 240)
# The fuzz targets' seed corpus (tests/fuzz/corpus/, which holds the inputs of past
# findings too) replayed through the targets without libFuzzer, so every build,
# including the sanitizer builds, runs them: scenario_fuzz on every input, plan_fuzz
# on the scenario inputs with every planner, thread count and polish setting.
foreach(target scenario_fuzz plan_fuzz)
  add_executable(${target}_replay fuzz/${target}.cc fuzz/replay_main.cc)
  target_link_libraries(${target}_replay PRIVATE carrt::engine)
  carrt_strict_test_code(${target}_replay)
endforeach()
add_test(NAME fuzz_replay_scenario
         COMMAND scenario_fuzz_replay ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus)
add_test(NAME fuzz_replay_plan
         COMMAND sh -c "'$<TARGET_FILE:plan_fuzz_replay>' --sweep-runs '${CMAKE_CURRENT_SOURCE_DIR}'/fuzz/corpus/json-*")
set_tests_properties(fuzz_replay_scenario fuzz_replay_plan PROPERTIES TIMEOUT 600)
# `carrt plan` on pathological scenarios (tests/pathological_test.cc): solved results
# are also held against tools/check_result.py when a Python interpreter was found.
carrt_add_test(pathological_test pathological_test.cc)
target_compile_definitions(pathological_test PRIVATE
  CARRT_PYTHON="$<$<BOOL:${Python3_Interpreter_FOUND}>:${Python3_EXECUTABLE}>"
  CARRT_CHECKER="${PROJECT_SOURCE_DIR}/tools/check_result.py")
# `carrt bench --mpi` (docs/cluster.md): the same tiny sweep in one process and
# under mpiexec -n 1 / 2, with a rank killed, the launcher killed, a rank dying
# or stuck, each compared with the single-process outputs (tests/bench_mpi_test.py).
carrt_add_test(bench_mpi_test bench_mpi_test.cc)
target_link_libraries(bench_mpi_test PRIVATE carrt_bench_nompi)
if(CARRT_HAVE_MPI AND Python3_Interpreter_FOUND)
  foreach(case single np2 np1 master_only stop_resume kill_resume kill_launcher dead_rank lost_rank no_flag)
    add_test(NAME bench_mpi_${case}
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/bench_mpi_test.py ${case}
                     --carrt $<TARGET_FILE:carrt>
                     --mpiexec ${CARRT_MPIEXEC}
                     --source-dir ${PROJECT_SOURCE_DIR}
                     --work-dir ${CMAKE_CURRENT_BINARY_DIR}/bench_mpi)
    set_tests_properties(bench_mpi_${case} PROPERTIES TIMEOUT 300 RESOURCE_LOCK bench_mpi)
    if(case STREQUAL "single")
      set_tests_properties(bench_mpi_${case} PROPERTIES FIXTURES_SETUP carrt_bench_mpi_single)
    else()
      set_tests_properties(bench_mpi_${case} PROPERTIES FIXTURES_REQUIRED carrt_bench_mpi_single)
    endif()
  endforeach()
else()
  message(STATUS "carrt: carrt bench --mpi tests skipped (no MPI or no python3)")
endif()
