add_library(carrt_engine
  src/api.cc
  src/reference.cc
  src/scenario.cc
  src/settings.cc
  src/profile.cc
  src/arm_problem.cc
  src/arm_scenario.cc
  src/arm_api.cc
)
add_library(carrt::engine ALIAS carrt_engine)
target_include_directories(carrt_engine PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(carrt_engine PUBLIC carrt::spatial carrt::kernels nlohmann_json::nlohmann_json
                                          TBB::tbb PRIVATE $<BUILD_INTERFACE:carrt_warnings>)
target_compile_definitions(carrt_engine PRIVATE CARRT_VERSION="${PROJECT_VERSION}")
if(NOT CARRT_PROFILING)
  target_compile_definitions(carrt_engine PUBLIC CARRT_NO_PROFILING)
endif()
set_target_properties(carrt_engine PROPERTIES POSITION_INDEPENDENT_CODE ON)
