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
option(CARRT_PROFILING "Compile in the per-phase profiler (switched on per solve)" ON)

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

# ---- Installation and the CMake package: find_package(carrt) -----------------
# cmake --install BUILD --prefix P puts the headers in P/include, the static
# libraries in P/lib, carrt in P/bin, render.py in P/share/carrt and the package
# files (carrtConfig.cmake, carrtConfigVersion.cmake, carrtTargets.cmake) in
# P/lib/cmake/carrt. The targets are exported as carrt::kernels, carrt::spatial and
# carrt::engine; carrt_warnings is linked as $<BUILD_INTERFACE:...> and not exported.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(CARRT_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/carrt")
set(CARRT_INSTALL_DATADIR "${CMAKE_INSTALL_DATADIR}/carrt")
set_target_properties(carrt_kernels PROPERTIES EXPORT_NAME kernels)
set_target_properties(carrt_spatial PROPERTIES EXPORT_NAME spatial)
set_target_properties(carrt_engine PROPERTIES EXPORT_NAME engine)
# The public headers are C++20; consumers get the standard from the targets.
target_compile_features(carrt_kernels INTERFACE cxx_std_20)
install(DIRECTORY kernels/include/ spatial/include/ engine/include/
        DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")
# (The include directory is already in each target's $<INSTALL_INTERFACE:include>.)
install(TARGETS carrt_kernels carrt_spatial carrt_engine EXPORT carrtTargets
        ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}")
install(TARGETS carrt RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
install(PROGRAMS tools/render.py DESTINATION "${CARRT_INSTALL_DATADIR}")
# The arm pictures (render.py calls render_arm.py, which uses the model in nao_arm.py)
# and the input helpers both share (render_io.py).
install(PROGRAMS tools/render_arm.py tools/nao_arm.py tools/render_io.py DESTINATION "${CARRT_INSTALL_DATADIR}")
install(EXPORT carrtTargets NAMESPACE carrt:: DESTINATION "${CARRT_INSTALL_CMAKEDIR}")
configure_package_config_file(cmake/carrtConfig.cmake.in "${PROJECT_BINARY_DIR}/carrtConfig.cmake"
                              INSTALL_DESTINATION "${CARRT_INSTALL_CMAKEDIR}"
                              PATH_VARS CMAKE_INSTALL_INCLUDEDIR CARRT_INSTALL_DATADIR)
# The version comes from project(carrt VERSION ...) above, its only definition.
write_basic_package_version_file("${PROJECT_BINARY_DIR}/carrtConfigVersion.cmake"
                                 VERSION "${PROJECT_VERSION}" COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/carrtConfig.cmake" "${PROJECT_BINARY_DIR}/carrtConfigVersion.cmake"
        DESTINATION "${CARRT_INSTALL_CMAKEDIR}")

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

# libFuzzer targets for the scenario loader and the planners (tests/fuzz/,
# docs/hardening.md): a separate clang configuration, built and run by tools/fuzz.sh.
option(CARRT_FUZZ "Build the libFuzzer targets tests/fuzz/scenario_fuzz and plan_fuzz (clang only)" OFF)
if(CARRT_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
