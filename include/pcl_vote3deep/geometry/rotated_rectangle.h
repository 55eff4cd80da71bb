// RotatedRectangle: a rectangle in a plane with a centre, extents and an angle, and the area of
// the intersection of two of them (Boost.Geometry polygons).  The ground footprint of every box
// in the project (sensor-frame OrientedBox, camera-frame label boxes) is one of these, so the
// bird's-eye-view and 3D overlaps of detection, NMS, training and evaluation share one
// intersection.
#pragma once

#include <Eigen/Core>
#include <array>

namespace pcl_vote3deep {

struct RotatedRectangle {
  double cx = 0, cy = 0;         ///< centre
  double length = 0, width = 0;  ///< extent along the direction `angle`, and across it
  double angle = 0;              ///< direction of the length axis (rad, counter-clockwise from +x)

  double area() const { return length * width; }
  /// Corners counter-clockwise, starting at (+length/2, +width/2) in the rectangle's frame.
  std::array<Eigen::Vector2d, 4> corners() const;
  /// True if (x, y) lies inside or on the border (with an optional margin).
  bool contains(double x, double y, double margin = 0.0) const;
};

/// Area of the intersection of two rectangles; 0 for disjoint ones or a non-positive extent.
/// Never more than the smaller area.
double intersectionArea(const RotatedRectangle& a, const RotatedRectangle& b);

}  // namespace pcl_vote3deep
