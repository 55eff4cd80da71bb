vote3deep_add_gtest(test_io
  SOURCES test_point_cloud_io.cpp test_kitti_label.cpp test_kitti_calibration.cpp test_file_io.cpp
          test_frame_source.cpp test_camera_frustum_filter.cpp test_scalar_field.cpp
          test_semantic_kitti_labels.cpp
  LIBS pcl_vote3deep_io)
