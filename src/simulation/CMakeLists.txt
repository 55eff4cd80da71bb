# Simulation: HDL-64E LiDAR scene simulator writing KITTI-format data sets (Embree ray casting).
# Every .cpp in this folder belongs to the module (the glob picks up the hybrid-frame sources).
if(NOT TARGET embree)
  message(STATUS "pcl_vote3deep: Embree 3 not found -- simulation module disabled")
  return()
endif()
file(GLOB VOTE3DEEP_SIMULATION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
vote3deep_add_module(simulation PRIVATE  # for the apps only: docs/architecture.md
  SOURCES ${VOTE3DEEP_SIMULATION_SOURCES}
  PUBLIC_DEPS pcl_vote3deep_kitti pcl_vote3deep_detection pcl_vote3deep_io ${PCL_LIBRARIES} Eigen3::Eigen OpenMP::OpenMP_CXX
  PRIVATE_DEPS embree nlohmann_json::nlohmann_json)
