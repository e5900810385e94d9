# The libFuzzer target of the scenario loader (docs/hardening.md). Configured only
# with -DCARRT_FUZZ=ON and clang; tools/fuzz.sh builds it in build-fuzz/ with every
# target compiled with -fsanitize=fuzzer-no-link,address,undefined (CMAKE_CXX_FLAGS),
# and links this binary with libFuzzer's main.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "CARRT_FUZZ=ON needs clang (libFuzzer), e.g. -DCMAKE_CXX_COMPILER=clang++-14")
endif()
add_executable(scenario_fuzz scenario_fuzz.cc)
target_link_libraries(scenario_fuzz PRIVATE carrt::engine carrt_warnings)
target_compile_options(scenario_fuzz PRIVATE -Werror)
target_link_options(scenario_fuzz PRIVATE -fsanitize=fuzzer)
