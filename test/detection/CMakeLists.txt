# Detector tests: orientation convention, grid mapping, NMS, robustness, thread independence.
vote3deep_add_gtest(test_detection
  SOURCES test_detector.cpp test_nms.cpp
  LIBS pcl_vote3deep_detection nlohmann_json::nlohmann_json)
