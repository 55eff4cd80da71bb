# VoxelFeatureEstimation: hand-computed cases, brute-force comparisons on random clouds and on
# the real sample frames, and the vote3deep_features app end to end.
vote3deep_add_gtest(test_features
  SOURCES test_voxel_feature_estimation.cpp test_features_real_frames.cpp
  LIBS pcl_vote3deep_features pcl_vote3deep_io pcl_common)
vote3deep_add_gtest(test_features_no_precompile
  SOURCES test_features_no_precompile.cpp
  LIBS pcl_vote3deep_features pcl_common pcl_filters)
if(TARGET vote3deep_features)
  vote3deep_add_gtest(test_features_app
    SOURCES test_features_app.cpp
    LIBS pcl_vote3deep_features pcl_vote3deep_io pcl_io)
  target_compile_definitions(test_features_app PRIVATE
    VOTE3DEEP_FEATURES_APP="$<TARGET_FILE:vote3deep_features>")
  add_dependencies(test_features_app vote3deep_features)
endif()
# The same unit tests through the portable scalar path (no SSE2 intrinsics): the template from
# its header, the cell grouping compiled here without SIMD instead of linked from the library.
vote3deep_add_gtest(test_features_scalar
  SOURCES test_voxel_feature_estimation.cpp ${PROJECT_SOURCE_DIR}/src/features/cell_grouping.cpp
  LIBS pcl_vote3deep_engine pcl_common pcl_filters)
target_compile_definitions(test_features_scalar PRIVATE PCL_NO_PRECOMPILE PCL_VOTE3DEEP_NO_SIMD)
