# A standalone project that uses an installed carrt through its CMake package:
#   cmake --install build --prefix /opt/carrt
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=/opt/carrt
#   cmake --build build-examples && build-examples/in_memory_costmap && build-examples/arm_planner
#   build-examples/replanning_loop
cmake_minimum_required(VERSION 3.22)
project(carrt_examples LANGUAGES CXX)

find_package(carrt REQUIRED)
message(STATUS "carrt ${carrt_VERSION}: ${carrt_DIR}")

add_executable(in_memory_costmap in_memory_costmap.cc)
target_link_libraries(in_memory_costmap PRIVATE carrt::engine)

# The arm planner (Nao arms, docs/arm.md) on a scenario built in memory.
add_executable(arm_planner arm_planner.cc)
target_link_libraries(arm_planner PRIVATE carrt::engine)

# A controller's loop: solve() under a hard budget per cycle, best() read meanwhile.
add_executable(replanning_loop replanning_loop.cc)
target_link_libraries(replanning_loop PRIVATE carrt::engine)
