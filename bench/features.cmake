# features_benchmark: VoxelFeatureEstimation (filter() and computeFeatureGrid) next to
# pcl::VoxelGrid<PointXYZI> at the same leaf size on the real sample frames.
# Run: build/bench/features_benchmark --benchmark_repetitions=5 --benchmark_report_aggregates_only
if(benchmark_FOUND AND TARGET pcl_vote3deep_features AND TARGET pcl_vote3deep_io)
  add_executable(features_benchmark ${CMAKE_CURRENT_LIST_DIR}/features_benchmark.cpp)
  target_compile_options(features_benchmark PRIVATE ${VOTE3DEEP_WARNINGS})
  target_compile_definitions(features_benchmark PRIVATE
    VOTE3DEEP_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  target_link_libraries(features_benchmark PRIVATE pcl_vote3deep_features pcl_vote3deep_io
                        pcl_filters benchmark::benchmark)
endif()
