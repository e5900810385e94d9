add_library(carrt_kernels
  src/segment_cost.cc
  src/cell_lists.cc
  src/cross_entropy.cc
  src/nao_arm.cc
)
add_library(carrt::kernels ALIAS carrt_kernels)
target_include_directories(carrt_kernels PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(carrt_kernels PUBLIC Eigen3::Eigen xsimd TBB::tbb PRIVATE $<BUILD_INTERFACE:carrt_warnings>)
set_target_properties(carrt_kernels PROPERTIES POSITION_INDEPENDENT_CODE ON)
carrt_arch_flags(carrt_kernels)
