cmake_minimum_required(VERSION 3.22)
project(carrt VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CARRT_BUILD_TESTS "Build the GoogleTest suite" ON)
option(CARRT_BUILD_BENCHMARKS "Build the Google Benchmark suite" ON)
option(CARRT_NATIVE "Compile the hot libraries with -march=native" OFF)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(nanoflann REQUIRED)
find_package(xsimd REQUIRED)
# Debian's xsimd 8 exports a link to "xtl" (it was built with xtl support) although
# xsimd is header-only and we use no xtl type; drop the dangling link.
if(NOT TARGET xtl)
  set_target_properties(xsimd PROPERTIES INTERFACE_LINK_LIBRARIES "")
endif()
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

# Strict warnings are applied per target (tests and our own libraries), never globally.
add_library(carrt_warnings INTERFACE)
target_compile_options(carrt_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                                -Wno-sign-conversion)

# -march=native goes on the kernels target as a PUBLIC option, so every target that
# includes the SIMD kernel headers (engine, tools, tests, benchmarks) sees the same
# batch width; mixing widths across translation units would break the ODR.
function(carrt_arch_flags target)
  if(CARRT_NATIVE)
    target_compile_options(${target} PUBLIC -march=native)
  endif()
endfunction()

add_subdirectory(kernels)
add_subdirectory(spatial)
add_subdirectory(engine)
add_subdirectory(tools)

if(CARRT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(CARRT_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  if(CARRT_BUILD_TESTS)
    enable_testing()
  endif()
  add_subdirectory(bench)
endif()
