# KITTI module tests: label and calib files, the camera view filter, data set folders, the
# detections' result lines and the apps' default refinement.
vote3deep_add_gtest(test_kitti
  SOURCES test_kitti_label.cpp test_kitti_calibration.cpp test_camera_frustum_filter.cpp
          test_frame_source.cpp test_kitti_results.cpp test_default_refinement.cpp
          test_semantic_kitti_labels.cpp
  LIBS pcl_vote3deep_kitti nlohmann_json::nlohmann_json)
