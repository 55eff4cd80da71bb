// Rotated rectangles and their intersection (see rotated_rectangle.h).
#include "pcl_vote3deep/geometry/rotated_rectangle.h"

#include <algorithm>
#include <cmath>
#include <vector>

// Boost 1.74 rescales coordinates to integers for robustness by default; later releases dropped
// that (its code also trips GCC 12's -Wmaybe-uninitialized).  Metre-sized footprints need no
// rescaling.
#ifndef BOOST_GEOMETRY_NO_ROBUSTNESS
#define BOOST_GEOMETRY_NO_ROBUSTNESS
#endif
#include <boost/geometry.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>

namespace pcl_vote3deep {

namespace bg = boost::geometry;
using Point2 = bg::model::d2::point_xy<double>;
using Polygon2 = bg::model::polygon<Point2>;

std::array<Eigen::Vector2d, 4> RotatedRectangle::corners() const {
  const double c = std::cos(angle), s = std::sin(angle);
  const double hl = 0.5 * length, hw = 0.5 * width;
  const double u[4] = {hl, -hl, -hl, hl};
  const double v[4] = {hw, hw, -hw, -hw};
  std::array<Eigen::Vector2d, 4> out;
  for (int i = 0; i < 4; ++i)
    out[i] = Eigen::Vector2d(cx + c * u[i] - s * v[i], cy + s * u[i] + c * v[i]);
  return out;
}

bool RotatedRectangle::contains(double x, double y, double margin) const {
  const double c = std::cos(angle), s = std::sin(angle);
  const double dx = x - cx, dy = y - cy;
  const double u = c * dx + s * dy, v = -s * dx + c * dy;
  return std::abs(u) <= 0.5 * length + margin && std::abs(v) <= 0.5 * width + margin;
}

namespace {
Polygon2 toPolygon(const RotatedRectangle& r) {
  Polygon2 poly;
  const auto c = r.corners();
  for (const auto& p : c) bg::append(poly.outer(), Point2(p.x(), p.y()));
  bg::append(poly.outer(), Point2(c[0].x(), c[0].y()));
  bg::correct(poly);  // orientation and closure as Boost.Geometry expects
  return poly;
}
}  // namespace

double intersectionArea(const RotatedRectangle& a, const RotatedRectangle& b) {
  if (!(a.length > 0 && a.width > 0 && b.length > 0 && b.width > 0)) return 0.0;
  // Disjoint circumscribed circles: no intersection (also spares Boost the far-apart cases).
  const double ra = 0.5 * std::hypot(a.length, a.width), rb = 0.5 * std::hypot(b.length, b.width);
  const double d = std::hypot(a.cx - b.cx, a.cy - b.cy);
  if (!(d <= ra + rb)) return 0.0;  // also false for NaN centres
  std::vector<Polygon2> out;
  bg::intersection(toPolygon(a), toPolygon(b), out);
  double area = 0.0;
  for (const auto& p : out) area += bg::area(p);
  // Never more than the smaller rectangle (guards rounding in near-identical ones).
  return std::clamp(area, 0.0, std::min(a.area(), b.area()));
}

}  // namespace pcl_vote3deep
