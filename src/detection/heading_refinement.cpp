#include "pcl_vote3deep/detection/heading_refinement.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "pcl_vote3deep/geometry/angle.h"

namespace pcl_vote3deep {

double headingCloseness(const std::vector<Eigen::Vector2f>& points, double heading,
                        double min_distance) {
  const double c = std::cos(heading), s = std::sin(heading);
  double lo1 = std::numeric_limits<double>::infinity(), hi1 = -lo1, lo2 = lo1, hi2 = -lo1;
  for (const Eigen::Vector2f& p : points) {
    if (!p.allFinite()) continue;
    const double a = c * p.x() + s * p.y(), b = -s * p.x() + c * p.y();
    lo1 = std::min(lo1, a);
    hi1 = std::max(hi1, a);
    lo2 = std::min(lo2, b);
    hi2 = std::max(hi2, b);
  }
  if (!(lo1 <= hi1)) return 0.0;
  double score = 0.0;
  for (const Eigen::Vector2f& p : points) {
    if (!p.allFinite()) continue;
    const double a = c * p.x() + s * p.y(), b = -s * p.x() + c * p.y();
    const double d1 = std::min(hi1 - a, a - lo1), d2 = std::min(hi2 - b, b - lo2);
    score += 1.0 / std::max(std::min(d1, d2), min_distance);
  }
  return score;
}

double refineHeading(const std::vector<Eigen::Vector2f>& points, double heading,
                     const HeadingSearch& search) {
  if (!(search.half_width >= 0.0) || !std::isfinite(search.half_width))
    throw std::invalid_argument("refineHeading: half width must be finite and >= 0");
  if (!(search.step > 0.0) || !(search.min_distance > 0.0))
    throw std::invalid_argument("refineHeading: step and min_distance must be > 0");
  const double steps = std::floor(search.half_width / search.step);
  if (steps > 100000.0)
    throw std::invalid_argument("refineHeading: " + std::to_string(steps) +
                                " search steps (at most 100000)");
  std::size_t finite = 0;
  for (const Eigen::Vector2f& p : points) finite += p.allFinite() ? 1 : 0;
  if (finite < static_cast<std::size_t>(std::max(1, search.min_points)) || !std::isfinite(heading))
    return heading;
  const int n = static_cast<int>(steps);
  double best = heading, best_score = headingCloseness(points, heading, search.min_distance);
  // Nearest offsets first (+i before -i), strict improvement: ties keep the nearer heading.
  for (int i = 1; i <= n; ++i)
    for (const int sign : {1, -1}) {
      const double h = heading + sign * i * search.step;
      const double sc = headingCloseness(points, h, search.min_distance);
      if (sc > best_score) {
        best_score = sc;
        best = h;
      }
    }
  return best;
}

PrincipalAxis principalAxis(const std::vector<Eigen::Vector2f>& points) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  std::size_t n = 0;
  for (const Eigen::Vector2f& p : points)
    if (p.allFinite()) {
      mean += p.cast<double>();
      ++n;
    }
  if (n < 2) return PrincipalAxis();
  mean /= static_cast<double>(n);
  double sxx = 0.0, syy = 0.0, sxy = 0.0;
  for (const Eigen::Vector2f& p : points)
    if (p.allFinite()) {
      const Eigen::Vector2d d = p.cast<double>() - mean;
      sxx += d.x() * d.x();
      syy += d.y() * d.y();
      sxy += d.x() * d.y();
    }
  // The 2 x 2 symmetric eigenproblem in closed form: the major axis at half the angle of
  // (sxx - syy, 2 sxy), the eigenvalues (sxx + syy) / 2 +- half that vector's length.
  const double half_trace = 0.5 * (sxx + syy);
  const double radius = 0.5 * std::hypot(sxx - syy, 2.0 * sxy);
  PrincipalAxis axis;
  axis.direction = 0.5 * std::atan2(2.0 * sxy, sxx - syy);
  const double major = half_trace + radius, minor = std::max(0.0, half_trace - radius);
  if (!(major > 0.0)) return PrincipalAxis();  // coincident points
  axis.spread = std::sqrt(major / static_cast<double>(n));
  axis.elongation =
      minor > 0.0 ? std::sqrt(major / minor) : std::numeric_limits<double>::infinity();
  return axis;
}

double principalAxisHeading(const std::vector<Eigen::Vector2f>& points, double heading,
                            const PrincipalAxisSearch& search) {
  if (!(search.min_elongation >= 1.0) || !std::isfinite(search.min_elongation))
    throw std::invalid_argument("principalAxisHeading: min_elongation must be finite and >= 1");
  if (!(search.min_spread >= 0.0) || !std::isfinite(search.min_spread))
    throw std::invalid_argument("principalAxisHeading: min_spread must be finite and >= 0");
  std::size_t finite = 0;
  for (const Eigen::Vector2f& p : points) finite += p.allFinite() ? 1 : 0;
  if (finite < static_cast<std::size_t>(std::max(2, search.min_points)) || !std::isfinite(heading))
    return heading;
  const PrincipalAxis axis = principalAxis(points);
  if (!(axis.elongation >= search.min_elongation) || !(axis.spread >= search.min_spread))
    return heading;
  // The axis's direction within a quarter turn of the heading: same axis, same side.
  return heading + std::remainder(axis.direction - heading, kPi);
}

}  // namespace pcl_vote3deep
