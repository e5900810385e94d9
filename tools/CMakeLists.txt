add_executable(carrt carrt.cc)
target_link_libraries(carrt PRIVATE carrt::engine CLI11::CLI11 carrt_warnings)
# `carrt render` runs this script; an installed carrt falls back to <exe dir>/../share/carrt/render.py.
target_compile_definitions(carrt PRIVATE CARRT_RENDER_SCRIPT="${PROJECT_SOURCE_DIR}/tools/render.py")
