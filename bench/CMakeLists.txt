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
carrt_add_benchmark(deadline_bench deadline_bench.cc)
# The full sweep (about 1 000 solves per thread count) takes about a minute; the smoke run takes 24.
if(CARRT_BUILD_TESTS)
  set_tests_properties(deadline_bench_smoke PROPERTIES ENVIRONMENT CARRT_DEADLINE_SOLVES=24)
endif()
