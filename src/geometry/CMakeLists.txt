# geometry: the one home of boxes, footprints, overlaps and angle wraps (no PCL).
vote3deep_add_module(geometry
  SOURCES
    rotated_rectangle.cpp
    oriented_box.cpp
  PUBLIC_DEPS pcl_vote3deep_common Eigen3::Eigen
  PRIVATE_DEPS Boost::boost)
