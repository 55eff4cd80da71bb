# Geometry tests: overlaps against brute-force sampling, angle wraps, box corners.
vote3deep_add_gtest(test_geometry
  SOURCES test_geometry.cpp
  LIBS pcl_vote3deep_geometry)
