vote3deep_add_gtest(test_io
  SOURCES test_point_cloud_io.cpp test_file_io.cpp test_scalar_field.cpp
  LIBS pcl_vote3deep_io)
