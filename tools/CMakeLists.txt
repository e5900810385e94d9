add_executable(carrt carrt.cc)
target_link_libraries(carrt PRIVATE carrt::engine CLI11::CLI11 carrt_warnings)
# `carrt render` runs this script; an installed carrt falls back to <exe dir>/../share/carrt/render.py.
target_compile_definitions(carrt PRIVATE CARRT_RENDER_SCRIPT="${PROJECT_SOURCE_DIR}/tools/render.py")

# The benchmark runner of `carrt bench` (also linked by carrt_ompl and the tests).
add_library(carrt_bench STATIC bench_runner.cc)
target_include_directories(carrt_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(carrt_bench PUBLIC carrt::engine CLI11::CLI11 PRIVATE carrt_warnings)
# The presets (--quick, --full) find the shipped scenarios in the source tree by default.
target_compile_definitions(carrt_bench PRIVATE CARRT_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
target_link_libraries(carrt PRIVATE carrt_bench)

# `carrt bench --mpi` (bench_mpi.cc, docs/cluster.md). MPI is optional: without it
# carrt builds the same and --mpi is an input error naming the missing packages.
# The project is C++ only: the CXX component, with the C API (no MPI C++ bindings).
set(MPI_CXX_SKIP_MPICXX ON)
find_package(MPI COMPONENTS CXX)
add_library(carrt_bench_mpi STATIC bench_mpi.cc)
target_link_libraries(carrt_bench_mpi PUBLIC carrt_bench PRIVATE carrt_warnings)
if(MPI_CXX_FOUND)
  target_link_libraries(carrt_bench_mpi PRIVATE MPI::MPI_CXX)
  target_compile_definitions(carrt_bench_mpi PRIVATE CARRT_HAVE_MPI=1)
  set(CARRT_HAVE_MPI ON PARENT_SCOPE)
  set(CARRT_MPIEXEC "${MPIEXEC_EXECUTABLE}" PARENT_SCOPE)
else()
  message(STATUS "carrt: carrt bench --mpi not available (no MPI; apt-get install libopenmpi-dev openmpi-bin)")
endif()
# The same source without MPI, for the test of that build's --mpi error.
add_library(carrt_bench_nompi STATIC EXCLUDE_FROM_ALL bench_mpi.cc)
target_link_libraries(carrt_bench_nompi PUBLIC carrt_bench PRIVATE carrt_warnings)
target_link_libraries(carrt PRIVATE carrt_bench_mpi)
