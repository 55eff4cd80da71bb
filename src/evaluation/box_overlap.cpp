// Box overlaps of the KITTI object benchmark (see box_overlap.h).
#include "pcl_vote3deep/evaluation/box_overlap.h"

#include <algorithm>

// Boost 1.74 rescales coordinates to integers for robustness by default; later releases dropped
// that (its code also trips GCC 12's -Wmaybe-uninitialized).  Footprints of metre-sized boxes
// need no rescaling.
#ifndef BOOST_GEOMETRY_NO_ROBUSTNESS
#define BOOST_GEOMETRY_NO_ROBUSTNESS
#endif
#include <boost/geometry.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>
#include <cmath>
#include <vector>

#include "decimal_value.h"

namespace pcl_vote3deep {

namespace bg = boost::geometry;
using Point2 = bg::model::d2::point_xy<double>;
using Polygon2 = bg::model::polygon<Point2>;

ImageBox imageBoxOf(const KittiObject& o) {
  using detail::decimalValue;
  return ImageBox{decimalValue(o.bbox[0]), decimalValue(o.bbox[1]), decimalValue(o.bbox[2]),
                  decimalValue(o.bbox[3])};
}

CameraBox3D cameraBoxOf(const KittiObject& o) {
  using detail::decimalValue;
  CameraBox3D b;
  b.x = decimalValue(o.location.x());
  b.y = decimalValue(o.location.y());
  b.z = decimalValue(o.location.z());
  b.height = decimalValue(o.height);
  b.width = decimalValue(o.width);
  b.length = decimalValue(o.length);
  b.rotation_y = decimalValue(o.rotation_y);
  return b;
}

double imageBoxOverlap(const ImageBox& a, const ImageBox& b, OverlapCriterion criterion) {
  const double w = std::min(a.right, b.right) - std::max(a.left, b.left);
  const double h = std::min(a.bottom, b.bottom) - std::max(a.top, b.top);
  if (w <= 0 || h <= 0) return 0.0;
  const double inter = w * h;
  if (criterion == OverlapCriterion::kFirst) return inter / a.area();
  return inter / (a.area() + b.area() - inter);
}

std::array<std::array<double, 2>, 4> groundFootprint(const CameraBox3D& box) {
  // Yaw about the camera y axis (pointing down): an object-frame point (u forward, v to the
  // side) lands at x = cos*u + sin*v, z = -sin*u + cos*v.
  const double c = std::cos(box.rotation_y), s = std::sin(box.rotation_y);
  const double hl = box.length / 2, hw = box.width / 2;
  const double u[4] = {hl, hl, -hl, -hl};
  const double v[4] = {hw, -hw, -hw, hw};
  std::array<std::array<double, 2>, 4> corners;
  for (int i = 0; i < 4; ++i) {
    corners[i][0] = box.x + c * u[i] + s * v[i];
    corners[i][1] = box.z - s * u[i] + c * v[i];
  }
  return corners;
}

namespace {

Polygon2 footprintPolygon(const CameraBox3D& box) {
  Polygon2 poly;
  const auto corners = groundFootprint(box);
  for (const auto& p : corners) bg::append(poly.outer(), Point2(p[0], p[1]));
  bg::append(poly.outer(), Point2(corners[0][0], corners[0][1]));
  bg::correct(poly);  // orientation and closure as Boost.Geometry expects
  return poly;
}

double footprintArea(const CameraBox3D& box) { return box.length * box.width; }

}  // namespace

double rotatedFootprintIntersectionArea(const CameraBox3D& a, const CameraBox3D& b) {
  if (a.length <= 0 || a.width <= 0 || b.length <= 0 || b.width <= 0) return 0.0;
  // Disjoint circumscribed circles: no intersection (also spares Boost the far-apart cases).
  const double ra = 0.5 * std::hypot(a.length, a.width), rb = 0.5 * std::hypot(b.length, b.width);
  if (std::hypot(a.x - b.x, a.z - b.z) > ra + rb) return 0.0;
  std::vector<Polygon2> out;
  bg::intersection(footprintPolygon(a), footprintPolygon(b), out);
  double area = 0.0;
  for (const auto& p : out) area += bg::area(p);
  // Never more than the smaller footprint (guards rounding in near-identical boxes).
  return std::clamp(area, 0.0, std::min(footprintArea(a), footprintArea(b)));
}

double verticalOverlap(const CameraBox3D& a, const CameraBox3D& b) {
  const double top = std::max(a.y - a.height, b.y - b.height);
  const double bottom = std::min(a.y, b.y);
  return std::max(0.0, bottom - top);
}

double rotatedBoxIouBev(const CameraBox3D& a, const CameraBox3D& b, OverlapCriterion criterion) {
  const double inter = rotatedFootprintIntersectionArea(a, b);
  if (inter <= 0) return 0.0;
  if (criterion == OverlapCriterion::kFirst) return inter / footprintArea(a);
  return inter / (footprintArea(a) + footprintArea(b) - inter);
}

double rotatedBoxIou3d(const CameraBox3D& a, const CameraBox3D& b, OverlapCriterion criterion) {
  const double dy = verticalOverlap(a, b);
  if (dy <= 0) return 0.0;
  const double inter = rotatedFootprintIntersectionArea(a, b) * dy;
  if (inter <= 0) return 0.0;
  if (criterion == OverlapCriterion::kFirst) return inter / a.volume();
  return inter / (a.volume() + b.volume() - inter);
}

}  // namespace pcl_vote3deep
