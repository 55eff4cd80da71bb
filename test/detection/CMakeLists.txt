# Detector tests: orientation convention, grid mapping, NMS, robustness, thread independence.
vote3deep_add_gtest(test_detection
  SOURCES test_box_fit.cpp test_centre_refinement.cpp test_detector.cpp test_heading_refinement.cpp test_nms.cpp
          test_detection_json.cpp
  LIBS pcl_vote3deep_detection pcl_vote3deep_kitti nlohmann_json::nlohmann_json)
if(TARGET vote3deep_detect AND TARGET vote3deep_eval AND TARGET vote3deep_demo)
  vote3deep_add_gtest(test_detect_app
    SOURCES test_detect_app.cpp
    LIBS pcl_vote3deep_kitti nlohmann_json::nlohmann_json)
  target_compile_definitions(test_detect_app PRIVATE
    VOTE3DEEP_DETECT_APP="$<TARGET_FILE:vote3deep_detect>"
    VOTE3DEEP_EVAL_APP="$<TARGET_FILE:vote3deep_eval>"
    VOTE3DEEP_DEMO_APP="$<TARGET_FILE:vote3deep_demo>"
    VOTE3DEEP_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden"
    VOTE3DEEP_GOLDEN_SCRIPT="${PROJECT_SOURCE_DIR}/scripts/golden_outputs.sh")
  add_dependencies(test_detect_app vote3deep_detect vote3deep_eval vote3deep_demo)
endif()
