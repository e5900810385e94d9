add_executable(carrt carrt.cc)
target_link_libraries(carrt PRIVATE carrt::engine CLI11::CLI11 carrt_warnings)
