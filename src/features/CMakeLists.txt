# features: VoxelFeatureEstimation (pcl::Filter computing the Vote3Deep cell features) and the
# VoxelFeature point type.  Explicit instantiations for common point types live here.
vote3deep_add_module(features
  SOURCES
    voxel_feature_estimation.cpp
    cell_grouping.cpp
  PUBLIC_DEPS pcl_vote3deep_engine pcl_common pcl_filters)
# Let the compiler inline the template's helpers inside the shared library (they are not meant
# to be interposed).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(pcl_vote3deep_features PRIVATE -fno-semantic-interposition)
endif()
