// The box fit of a car to its visible faces (see box_fit.h).
#include "pcl_vote3deep/detection/box_fit.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "pcl_vote3deep/geometry/angle.h"

namespace pcl_vote3deep {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
/// A side counts as seen where the points within kFaceBand m of the points' extreme on its axis
/// spread at least kMinFaceSpan m along it (a car's end is 1.4-1.9 m wide).
constexpr double kFaceBand = 0.15;
constexpr double kMinFaceSpan = 0.6;

void checkInputs(const BoxSizePrior& prior, const BoxFitOptions& o) {
  if (!(o.outside_weight > 0.0f) || !(o.visible_weight >= 0.0f) || !(o.prior_weight > 0.0f) ||
      !(o.max_sds > 0.0f) || !std::isfinite(o.outside_weight) || !std::isfinite(o.visible_weight) ||
      !std::isfinite(o.prior_weight) || !std::isfinite(o.max_sds))
    throw std::invalid_argument(
        "BoxFit: weights must be finite, outside and prior > 0, visible >= 0, max_sds > 0");
  if (!(o.heading_band >= 0.0f) || !std::isfinite(o.heading_band))
    throw std::invalid_argument("BoxFit: heading_band must be finite and >= 0");
  if (const char* dim = prior.invalidDimension())
    throw std::invalid_argument(std::string("BoxFit: the prior's ") + dim +
                                " mean and spread must be finite and > 0");
}

/// The points in a box frame: a along the heading, b across it, z above the bottom.
struct FramePoints {
  std::vector<Eigen::Vector3d> p;
  Eigen::Vector2d sensor{0.0, 0.0};
  /// Per axis (a, b): -1 the sensor lies below the points' extent (it sees the low side), +1
  /// above it (the high side), 0 within it (it sees neither).
  int seen[2] = {0, 0};
};

FramePoints toFrame(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector2d& origin,
                    double yaw, double bottom, const Eigen::Vector2f& sensor,
                    std::size_t max_points) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  auto rotate = [&](double x, double y) {
    const double dx = x - origin.x(), dy = y - origin.y();
    return Eigen::Vector2d(c * dx + s * dy, -s * dx + c * dy);
  };
  FramePoints f;
  std::size_t finite = 0;
  for (const Eigen::Vector3f& q : points) finite += q.allFinite() ? 1 : 0;
  const std::size_t stride = std::max<std::size_t>(1, (finite + max_points - 1) / max_points);
  f.p.reserve(finite / stride + 1);
  std::size_t k = 0;
  for (const Eigen::Vector3f& q : points) {
    if (!q.allFinite()) continue;
    if (k++ % stride != 0) continue;
    const Eigen::Vector2d ab = rotate(q.x(), q.y());
    f.p.emplace_back(ab.x(), ab.y(), q.z() - bottom);
  }
  f.sensor = rotate(sensor.x(), sensor.y());
  for (int axis = 0; axis < 2; ++axis) {
    double lo = kInf, hi = -kInf;
    for (const Eigen::Vector3d& q : f.p) {
      lo = std::min(lo, q[axis]);
      hi = std::max(hi, q[axis]);
    }
    const int side = f.sensor[axis] < lo ? -1 : (f.sensor[axis] > hi ? 1 : 0);
    if (side == 0) continue;
    // A seen side is a face: its points (within kFaceBand of the extreme) spread along it.  The
    // edge of a face cut short by an occluder is a column of points, not a side.
    const double edge = side < 0 ? lo : hi;
    double along_lo = kInf, along_hi = -kInf;
    for (const Eigen::Vector3d& q : f.p)
      if (std::abs(q[axis] - edge) <= kFaceBand) {
        along_lo = std::min(along_lo, q[1 - axis]);
        along_hi = std::max(along_hi, q[1 - axis]);
      }
    if (along_hi - along_lo >= kMinFaceSpan) f.seen[axis] = side;
  }
  return f;
}

/// The box's sides in its frame (a0 < a1 along the heading, b0 < b1 across) and its height.
struct Sides {
  std::array<double, 4> v{0.0, 0.0, 0.0, 0.0};  // a0, a1, b0, b1
  double height = 0.0;
};

struct Limits {
  double mean[3], sd[3], lo[3], hi[3];
};

Limits limitsOf(const BoxSizePrior& prior, const BoxFitOptions& o) {
  Limits l{};
  const SizeDistribution* d[3] = {&prior.length, &prior.width, &prior.height};
  for (int i = 0; i < 3; ++i) {
    l.mean[i] = d[i]->mean;
    l.sd[i] = d[i]->sd;
    l.lo[i] = std::max(0.01, static_cast<double>(d[i]->mean) - o.max_sds * d[i]->sd);
    l.hi[i] = static_cast<double>(d[i]->mean) + o.max_sds * d[i]->sd;
  }
  return l;
}

double priorTerm(double size, int dim, const Limits& l, double weight) {
  if (!(size >= l.lo[dim] - 1e-5 && size <= l.hi[dim] + 1e-5)) return kInf;  // float boxes
  const double z = (size - l.mean[dim]) / l.sd[dim];
  return weight * z * z;
}

/// The ground-plane part of the objective (outside and visible-side terms, length and width
/// prior).
double planeCost(const FramePoints& f, const std::array<double, 4>& s, const Limits& l,
                 const BoxFitOptions& o) {
  const double a0 = s[0], a1 = s[1], b0 = s[2], b1 = s[3];
  const double n = static_cast<double>(f.p.size());
  const double w_prior = o.prior_weight * n;
  double cost = priorTerm(a1 - a0, 0, l, w_prior) + priorTerm(b1 - b0, 1, l, w_prior);
  if (!std::isfinite(cost)) return kInf;
  // The sides the sensor sees: on each axis, the side facing it where it lies beyond the points'
  // extent (fixed by the points, so that moving a box can never make a side visible).
  const bool see_a = f.seen[0] != 0, see_b = f.seen[1] != 0;
  const double fa = f.seen[0] < 0 ? a0 : a1, fb = f.seen[1] < 0 ? b0 : b1;
  double out = 0.0, vis = 0.0;
  for (const Eigen::Vector3d& p : f.p) {
    out += std::max(0.0, a0 - p.x()) + std::max(0.0, p.x() - a1) + std::max(0.0, b0 - p.y()) +
           std::max(0.0, p.y() - b1);
    double d = kInf;
    if (see_a) d = std::abs(p.x() - fa);
    if (see_b) d = std::min(d, std::abs(p.y() - fb));
    if (see_a || see_b) vis += d;
  }
  return cost + o.outside_weight * out + o.visible_weight * vis;
}

/// The vertical part: points above the top, the height prior.
double heightCost(const FramePoints& f, double height, const Limits& l, const BoxFitOptions& o) {
  double cost = priorTerm(height, 2, l, o.prior_weight * static_cast<double>(f.p.size()));
  if (!std::isfinite(cost)) return kInf;
  double out = 0.0;
  for (const Eigen::Vector3d& p : f.p) out += std::max(0.0, p.z() - height);
  return cost + o.outside_weight * out;
}

/// Coarse-to-fine 1D search of x around its value: strict improvements only, so ties keep it.
template <typename Cost>
bool search1d(double& x, double& best, const Cost& cost) {
  bool moved = false;
  for (const double step : {0.16, 0.04, 0.01, 0.0025}) {
    const double centre = x;
    for (int k = -4; k <= 4; ++k) {
      if (k == 0) continue;
      const double c = cost(centre + k * step);
      if (c < best - 1e-12) {
        best = c;
        x = centre + k * step;
        moved = true;
      }
    }
  }
  return moved;
}

/// The starting interval on one axis: the points' span, widened to the prior's mean (or cut to
/// its limits) away from the side the sensor sees, or about the detection's centre where it
/// sees neither.
void startInterval(double lo, double hi, int seen, int dim, const Limits& l, double& s0,
                   double& s1) {
  const double span = hi - lo;
  const double size = std::clamp(std::max(span, l.mean[dim]), l.lo[dim], l.hi[dim]);
  if (seen < 0) {
    s0 = lo;
    s1 = lo + size;
  } else if (seen > 0) {
    s1 = hi;
    s0 = hi - size;
  } else {
    // Neither side seen: the detection's own centre (the frame's origin), moved as little as
    // covering the points takes.
    s0 = std::min(-0.5 * size, lo);
    s0 = std::max(s0, hi - size);
    s1 = s0 + size;
  }
}

OrientedBox priorBox(const OrientedBox& box, std::optional<float> ground,
                     const BoxSizePrior& prior) {
  OrientedBox out = box;
  out.length = prior.length.mean;
  out.width = prior.width.mean;
  out.height = prior.height.mean;
  if (ground && std::isfinite(*ground)) out.bottom_center.z() = *ground;
  return out;
}

constexpr std::size_t kMaxFitPoints = 1024;

/// The sides and the top fitted at heading `yaw` (the coordinate descent of fitBox); `cost` the
/// objective of the result (plane and height parts), +infinity where no size within the prior's
/// limits is feasible.
OrientedBox fitSidesAt(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector2d& origin,
                       double yaw, double bottom, const Eigen::Vector2f& sensor, const Limits& l,
                       const BoxFitOptions& options, double& cost) {
  const FramePoints f = toFrame(points, origin, yaw, bottom, sensor, kMaxFitPoints);
  double lo[3] = {kInf, kInf, kInf}, hi[3] = {-kInf, -kInf, -kInf};
  for (const Eigen::Vector3d& p : f.p)
    for (int i = 0; i < 3; ++i) {
      lo[i] = std::min(lo[i], p[i]);
      hi[i] = std::max(hi[i], p[i]);
    }
  Sides s;
  startInterval(lo[0], hi[0], f.seen[0], 0, l, s.v[0], s.v[1]);
  startInterval(lo[1], hi[1], f.seen[1], 1, l, s.v[2], s.v[3]);
  s.height = std::clamp(std::max(hi[2], l.mean[2]), l.lo[2], l.hi[2]);

  // Coordinate descent over the four sides and the two shifts of a pair of opposite sides (a
  // size held by its prior moves only as a pair); the height is independent of them.
  double best = planeCost(f, s.v, l, options);
  for (int round = 0; round < 8; ++round) {
    bool moved = false;
    for (int k = 0; k < 6; ++k) {
      double x = 0.0;
      const std::array<double, 4> from = s.v;
      auto moveBy = [&](double v) {
        std::array<double, 4> t = from;
        if (k < 4) {
          t[k] += v;
        } else {
          t[2 * (k - 4)] += v;
          t[2 * (k - 4) + 1] += v;
        }
        return t;
      };
      if (search1d(x, best, [&](double v) { return planeCost(f, moveBy(v), l, options); })) {
        s.v = moveBy(x);
        moved = true;
      }
    }
    if (!moved) break;
  }
  double best_h = heightCost(f, s.height, l, options);
  search1d(s.height, best_h, [&](double h) { return heightCost(f, h, l, options); });
  cost = best + best_h;

  const double ca = 0.5 * (s.v[0] + s.v[1]), cb = 0.5 * (s.v[2] + s.v[3]);
  const double c = std::cos(yaw), sn = std::sin(yaw);
  OrientedBox out;
  out.bottom_center = Eigen::Vector3f(static_cast<float>(origin.x() + c * ca - sn * cb),
                                      static_cast<float>(origin.y() + sn * ca + c * cb),
                                      static_cast<float>(bottom));
  out.length = static_cast<float>(s.v[1] - s.v[0]);
  out.width = static_cast<float>(s.v[3] - s.v[2]);
  out.height = static_cast<float>(s.height);
  out.yaw = static_cast<float>(yaw);
  return out;
}

}  // namespace

double boxFitCost(const std::vector<Eigen::Vector3f>& points, const OrientedBox& box,
                  const Eigen::Vector2f& sensor, const BoxSizePrior& prior,
                  const BoxFitOptions& options) {
  checkInputs(prior, options);
  const Eigen::Vector2d origin = box.bottom_center.head<2>().cast<double>();
  const FramePoints f = toFrame(points, origin, box.yaw, box.bottom_center.z(), sensor,
                                std::numeric_limits<std::size_t>::max());
  const Limits l = limitsOf(prior, options);
  const std::array<double, 4> s{-0.5 * box.length, 0.5 * box.length, -0.5 * box.width,
                                0.5 * box.width};
  return planeCost(f, s, l, options) + heightCost(f, box.height, l, options);
}

OrientedBox fitBox(const std::vector<Eigen::Vector3f>& points, const OrientedBox& box,
                   const Eigen::Vector2f& sensor, std::optional<float> ground,
                   const BoxSizePrior& prior, const BoxFitOptions& options) {
  checkInputs(prior, options);
  if (!box.bottom_center.allFinite() || !std::isfinite(box.yaw))
    throw std::invalid_argument("fitBox: the box's centre and heading must be finite");
  std::size_t finite = 0;
  for (const Eigen::Vector3f& p : points) finite += p.allFinite() ? 1 : 0;
  if (finite < static_cast<std::size_t>(std::max(1, options.min_points)) || !sensor.allFinite())
    return priorBox(box, ground, prior);

  // The heading: the closeness fit around the detection's (relative to the box centre, as the
  // floats' precision wants), on the points low on the object where asked.
  const double bottom =
      ground && std::isfinite(*ground) ? static_cast<double>(*ground) : box.bottom_center.z();
  std::vector<Eigen::Vector2f> plane;
  plane.reserve(finite);
  auto collect = [&](bool low_only) {
    plane.clear();
    for (const Eigen::Vector3f& p : points)
      if (p.allFinite() &&
          (!low_only || static_cast<double>(p.z()) <= bottom + options.heading_band))
        plane.push_back(p.head<2>() - box.bottom_center.head<2>());
  };
  collect(options.heading_band > 0.0f);
  if (options.heading_band > 0.0f &&
      static_cast<int>(plane.size()) < std::max(1, options.heading.min_points))
    collect(false);
  const double yaw = refineHeading(plane, box.yaw, options.heading);

  const Eigen::Vector2d origin = box.bottom_center.head<2>().cast<double>();
  const Limits l = limitsOf(prior, options);
  double cost = kInf;
  OrientedBox out = fitSidesAt(points, origin, yaw, bottom, sensor, l, options, cost);
  if (options.quarter_turn) {
    // The other axis as the length, turned towards the detection's heading.
    const double turned = yaw + (yaw <= box.yaw ? 0.5 : -0.5) * kPi;
    double turned_cost = kInf;
    const OrientedBox other =
        fitSidesAt(points, origin, turned, bottom, sensor, l, options, turned_cost);
    if (turned_cost < cost) out = other;
  }
  return out;
}

}  // namespace pcl_vote3deep
