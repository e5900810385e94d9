# Installs the build tree into a fresh prefix, configures examples/ against it with
# find_package(carrt) in a fresh build directory, builds the example with strict
# warnings as errors and runs it. Fails on any error.
#   cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK_DIR=... -DCXX_COMPILER=... -DBUILD_TYPE=...
#         -DBINDIR=bin -DLIBDIR=lib -DINCLUDEDIR=include -DDATADIR=share -P install_and_consume.cmake
foreach(var BUILD_DIR SOURCE_DIR WORK_DIR CXX_COMPILER BUILD_TYPE BINDIR LIBDIR INCLUDEDIR DATADIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "install_and_consume.cmake: -D${var}=... is required")
  endif()
endforeach()

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${ARGN}\n${out}\n${err}")
  endif()
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

set(prefix "${WORK_DIR}/prefix")
set(build "${WORK_DIR}/build")
file(REMOVE_RECURSE "${WORK_DIR}")

run("cmake --install" "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --config "${BUILD_TYPE}" --prefix "${prefix}")
foreach(f ${INCLUDEDIR}/carrt/engine/api.hpp ${INCLUDEDIR}/carrt/spatial/collision2d.hpp
          ${INCLUDEDIR}/carrt/kernels/grid.hpp ${INCLUDEDIR}/carrt/engine/arm_scenario.hpp ${DATADIR}/carrt/render_arm.py ${LIBDIR}/libcarrt_engine.a ${LIBDIR}/libcarrt_spatial.a
          ${LIBDIR}/libcarrt_kernels.a ${BINDIR}/carrt ${DATADIR}/carrt/render.py
          ${LIBDIR}/cmake/carrt/carrtConfig.cmake ${LIBDIR}/cmake/carrt/carrtConfigVersion.cmake
          ${LIBDIR}/cmake/carrt/carrtTargets.cmake)
  if(NOT EXISTS "${prefix}/${f}")
    message(FATAL_ERROR "cmake --install did not install ${f}")
  endif()
endforeach()
file(READ "${prefix}/${LIBDIR}/cmake/carrt/carrtTargets.cmake" targets)
if(targets MATCHES "carrt_warnings")
  message(FATAL_ERROR "the exported targets refer to the build-only target carrt_warnings")
endif()
run("installed carrt --version" "${prefix}/${BINDIR}/carrt" --version)

set(generator)
find_program(NINJA ninja)
if(NINJA)
  set(generator -G Ninja "-DCMAKE_MAKE_PROGRAM=${NINJA}")
endif()
run("configuring examples/ against the installed carrt"
    "${CMAKE_COMMAND}" -S "${SOURCE_DIR}/examples" -B "${build}" ${generator}
    "-DCMAKE_PREFIX_PATH=${prefix}" "-DCMAKE_BUILD_TYPE=${BUILD_TYPE}"
    "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}" -DCMAKE_FIND_PACKAGE_NO_PACKAGE_REGISTRY=ON
    "-DCMAKE_CXX_FLAGS=-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Werror")
# The package must come from the prefix, not from the source or build tree.
file(STRINGS "${build}/CMakeCache.txt" carrt_dir REGEX "^carrt_DIR:")
string(REGEX REPLACE "^carrt_DIR:[A-Z]+=" "" carrt_dir "${carrt_dir}")
file(REAL_PATH "${carrt_dir}" carrt_dir)
file(REAL_PATH "${prefix}" real_prefix)
string(FIND "${carrt_dir}" "${real_prefix}/" at)
if(NOT at EQUAL 0)
  message(FATAL_ERROR "find_package(carrt) used '${carrt_dir}', not the prefix '${real_prefix}'")
endif()
run("building the example" "${CMAKE_COMMAND}" --build "${build}" --config "${BUILD_TYPE}")
run("running the example" "${build}/in_memory_costmap" 300)
if(NOT run_output MATCHES "cost [0-9.]+, [0-9]+ points")
  message(FATAL_ERROR "unexpected output of in_memory_costmap:\n${run_output}")
endif()
message(STATUS "in_memory_costmap:\n${run_output}")
run("running the arm example" "${build}/arm_planner" 600)
if(NOT run_output MATCHES "energy [0-9.]+ J \\(check [0-9.]+, valid\\), [0-9]+ joint vectors")
  message(FATAL_ERROR "unexpected output of arm_planner:\n${run_output}")
endif()
message(STATUS "arm_planner:\n${run_output}")
# Budgets far above the first solution's time: the exit code checks the
# invariants (valid, exact, non-increasing costs, the last snapshot), not timings.
run("running the replanning example" "${build}/replanning_loop" 3 100 2)
if(NOT run_output MATCHES "cycle 3: solve [0-9.]+ ms [^\n]* cost [0-9.]+ \\(check [0-9.]+, valid\\)")
  message(FATAL_ERROR "unexpected output of replanning_loop:\n${run_output}")
endif()
message(STATUS "replanning_loop:\n${run_output}")
execute_process(COMMAND "${build}/replanning_loop" 0 RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "usage: replanning_loop")
  message(FATAL_ERROR "replanning_loop 0 should fail with its usage and exit code 2, got ${rc}: ${err}")
endif()
