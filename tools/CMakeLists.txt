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
