# detector_benchmark: the whole detector on the real frames in data/ (camera view and 360,
# orientations, threads, per-class time, cells per layer, memory).  An app printing a table.
# Run: build/bench/detector_benchmark [--orientations 1,2,4,8] [--threads 1,2] [--memory-frames 1000]
if(TARGET pcl_vote3deep_kitti)
  add_executable(detector_benchmark ${CMAKE_CURRENT_LIST_DIR}/detector_benchmark.cpp)
  target_compile_options(detector_benchmark PRIVATE ${VOTE3DEEP_WARNINGS})
  target_compile_definitions(detector_benchmark PRIVATE
    VOTE3DEEP_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  target_link_libraries(detector_benchmark PRIVATE pcl_vote3deep_kitti vote3deep_app_common
                        nlohmann_json::nlohmann_json)
endif()
