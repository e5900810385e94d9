# Google Benchmark binaries; each gets a CTest smoke run with a tiny min time.
function(carrt_add_benchmark name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE carrt::engine benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE CARRT_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
  if(CARRT_BUILD_TESTS)
    add_test(NAME ${name}_smoke COMMAND ${name} --benchmark_min_time=0.001 --benchmark_filter=.)
  endif()
endfunction()

carrt_add_benchmark(planner_bench planner_bench.cc)
carrt_add_benchmark(kernels_bench kernels_bench.cc)
carrt_add_benchmark(kdtree_bench kdtree_bench.cc)
carrt_add_benchmark(collision_bench collision_bench.cc)
carrt_add_benchmark(arm_bench arm_bench.cc)
carrt_add_benchmark(deadline_bench deadline_bench.cc)
carrt_add_benchmark(machine_bench machine_bench.cc)
# tools/speedup.py with the round trip next to its rows (one seed, short budgets:
# the format, not the figures).
if(CARRT_BUILD_TESTS)
  find_package(Python3 COMPONENTS Interpreter)
endif()
if(CARRT_BUILD_TESTS AND Python3_Interpreter_FOUND)
  add_test(NAME speedup_py
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/speedup.py --carrt $<TARGET_FILE:carrt>
                   --scenarios ${PROJECT_SOURCE_DIR}/scenarios/shared/p1-s2.json
                   --ref ${PROJECT_SOURCE_DIR}/scenarios/shared/README.md --seeds 1 --budget 0.05
                   --threads 1 2 --round-trip $<TARGET_FILE:machine_bench>)
  set_tests_properties(speedup_py PROPERTIES
                       PASS_REGULAR_EXPRESSION "\\| p1-s2 \\| 6\\.6502 \\|[^\n]* [0-9]+ ns \\|.*round trip at the end: [0-9]+ ns")
endif()
# The full sweep (about 1 000 solves per thread count) takes about a minute; the smoke run takes 24.
if(CARRT_BUILD_TESTS)
  set_tests_properties(deadline_bench_smoke PROPERTIES ENVIRONMENT CARRT_DEADLINE_SOLVES=24)
endif()

# OMPL side by side (optional): carrt_ompl runs `carrt bench` with OMPL's RRT*,
# Informed RRT*, BIT* and T-RRT next to the carrt planners. Built only when
# find_package(ompl) succeeds (Debian: libompl-dev; tools/install-deps.sh --bench).
find_package(ompl QUIET)
if(ompl_FOUND OR OMPL_FOUND)
  add_executable(carrt_ompl ompl_side_by_side.cc)
  target_include_directories(carrt_ompl SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
  target_link_libraries(carrt_ompl PRIVATE carrt_bench_mpi ${OMPL_LIBRARIES})
  if(CARRT_BUILD_TESTS)
    # Smoke run: the OMPL planners but BIT* (below) and one carrt planner, one seed, 0.2 s, on a P1 and a P2 scenario.
    # (A fresh output directory each run: an existing journal is only continued with --resume.)
    add_test(NAME carrt_ompl_smoke
             COMMAND sh -c "rm -rf '${CMAKE_CURRENT_BINARY_DIR}/ompl_smoke' && '$<TARGET_FILE:carrt_ompl>' bench \
--no-progress --out '${CMAKE_CURRENT_BINARY_DIR}/ompl_smoke' --seeds 1 --deadlines 0.05,0.2 --jobs 2 \
--planners ompl-rrtstar,ompl-informed-rrtstar,ompl-trrt,ompl-rrtstar+polish,carrt-w \
--scenarios '${PROJECT_SOURCE_DIR}/scenarios/shared/p1o-s2.json' '${PROJECT_SOURCE_DIR}/scenarios/toy-valley.json'")
    set_tests_properties(carrt_ompl_smoke PROPERTIES TIMEOUT 120)
    # ompl-bitstar is not in the CTests: OMPL 1.5.2's BIT* still segfaults in about
    # 0.2 % of short runs on the toy valley (docs/benchmarks.md, quirks), which would
    # make CI flaky; the sweeps run it.
    # The OMPL planners are 2-D: an arm scenario is bad input (exit 2, named), not a crash.
    add_test(NAME carrt_ompl_rejects_arm_scenarios
             COMMAND sh -c "rm -rf '${CMAKE_CURRENT_BINARY_DIR}/ompl_arm'; out=$('$<TARGET_FILE:carrt_ompl>' bench \
--no-progress --out '${CMAKE_CURRENT_BINARY_DIR}/ompl_arm' --seeds 1 --deadlines 0.05 --planners ompl-rrtstar \
--scenarios '${PROJECT_SOURCE_DIR}/scenarios/p3-toy-1arm.json' 2>&1); rc=$?; echo \"$out\"; \
test $rc -eq 2 && echo \"$out\" | grep -q 'OMPL planners run on 2-D scenarios only'")
    set_tests_properties(carrt_ompl_rejects_arm_scenarios PROPERTIES TIMEOUT 60)
    if(CARRT_HAVE_MPI)
      # carrt_ompl bench --mpi: two ranks, OMPL and carrt jobs, every job journalled once.
      add_test(NAME carrt_ompl_mpi
               COMMAND sh -c "rm -rf '${CMAKE_CURRENT_BINARY_DIR}/ompl_mpi' && \
OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_btl=self,vader,tcp \
OMPI_MCA_btl_vader_single_copy_mechanism=none '${CARRT_MPIEXEC}' -n 2 --oversubscribe '$<TARGET_FILE:carrt_ompl>' bench \
--mpi --no-progress --out '${CMAKE_CURRENT_BINARY_DIR}/ompl_mpi' --seeds 2 --deadlines 0.05 --jobs 1 \
--planners ompl-rrtstar,carrt-w --scenarios '${PROJECT_SOURCE_DIR}/scenarios/shared/p1o-s2.json' && \
test $(grep -c '\"key\"' '${CMAKE_CURRENT_BINARY_DIR}/ompl_mpi/journal.jsonl') -eq 4")
      set_tests_properties(carrt_ompl_mpi PROPERTIES TIMEOUT 120 RESOURCE_LOCK bench_mpi)
    endif()
  endif()
else()
  message(STATUS "carrt: carrt_ompl not built (no OMPL; apt-get install libompl-dev, or tools/install-deps.sh --bench)")
endif()
