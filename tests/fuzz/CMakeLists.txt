# The libFuzzer targets of the scenario loader (scenario_fuzz) and of the planners on
# fuzzed scenarios (plan_fuzz), docs/hardening.md. Configured only
# with -DCARRT_FUZZ=ON and clang; tools/fuzz.sh builds it in build-fuzz/ with every
# target compiled with -fsanitize=fuzzer-no-link,address,undefined (CMAKE_CXX_FLAGS),
# and links these binaries with libFuzzer's main.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "CARRT_FUZZ=ON needs clang (libFuzzer), e.g. -DCMAKE_CXX_COMPILER=clang++-14")
endif()
foreach(target scenario_fuzz plan_fuzz)
  add_executable(${target} ${target}.cc)
  target_link_libraries(${target} PRIVATE carrt::engine carrt_warnings)
  target_compile_options(${target} PRIVATE -Werror)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
