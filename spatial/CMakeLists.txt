add_library(carrt_spatial
  src/collision2d.cc
  src/collision3d.cc
)
add_library(carrt::spatial ALIAS carrt_spatial)
target_include_directories(carrt_spatial PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(carrt_spatial PUBLIC carrt::kernels nanoflann::nanoflann PRIVATE $<BUILD_INTERFACE:carrt_warnings>)
set_target_properties(carrt_spatial PROPERTIES POSITION_INDEPENDENT_CODE ON)
