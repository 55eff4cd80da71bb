# detection: Vote3DeepDetector (N orientations, class networks, fixed boxes, 3D NMS) in the sensor
# frame, detections and their JSON files (detection_json).  Their KITTI result lines: kitti/.
vote3deep_add_module(detection
  SOURCES
    box_fit.cpp
    centre_refinement.cpp
    detection_json.cpp
    heading_refinement.cpp
    input_check.cpp
    intensity_scale.cpp
    non_maximum_suppression.cpp
    score_local_maxima.cpp
    vote3deep_detector.cpp
  PUBLIC_DEPS pcl_vote3deep_features pcl_vote3deep_io pcl_vote3deep_geometry pcl_filters
              OpenMP::OpenMP_CXX
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(pcl_vote3deep_detection PRIVATE -fno-semantic-interposition)
endif()
