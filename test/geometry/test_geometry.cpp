// Geometry: angle wrap, rotated rectangles and boxes, overlaps vs brute-force sampling.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "pcl_vote3deep/common/order_statistics.h"
#include "pcl_vote3deep/geometry/angle.h"
#include "pcl_vote3deep/geometry/axis_aligned_box.h"
#include "pcl_vote3deep/geometry/oriented_box.h"
#include "pcl_vote3deep/geometry/rotated_rectangle.h"

using namespace pcl_vote3deep;

namespace {
// The straightforward loop wrap: the reference wrapAngle() must agree with.
double loopWrap(double a) {
  while (a > kPi) a -= kTwoPi;
  while (a < -kPi) a += kTwoPi;
  return a;
}

// Brute-force intersection area: fraction of a fine lattice over a's bounding square that is in
// both rectangles.
double sampledIntersection(const RotatedRectangle& a, const RotatedRectangle& b, int n = 400) {
  const double r = 0.5 * std::hypot(a.length, a.width);
  const double step = 2 * r / n;
  int hits = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double x = a.cx - r + (i + 0.5) * step, y = a.cy - r + (j + 0.5) * step;
      if (a.contains(x, y) && b.contains(x, y)) ++hits;
    }
  return hits * step * step;
}
}  // namespace

TEST(Angle, WrapMatchesLoopAndNeverHangs) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-100.0, 100.0);
  for (int i = 0; i < 10000; ++i) {
    const double a = u(rng);
    const double w = wrapAngle(a);
    EXPECT_LE(std::abs(w), kPi + 1e-12);
    // Same angle (modulo 2 pi) as the loop version.
    EXPECT_NEAR(std::remainder(w - loopWrap(a), kTwoPi), 0.0, 1e-9);
  }
  EXPECT_TRUE(std::isnan(wrapAngle(INFINITY)));
  EXPECT_TRUE(std::isnan(wrapAngle(NAN)));
  EXPECT_NEAR(wrapAngle(1e30), std::remainder(1e30, kTwoPi), 1e-6);
  EXPECT_NEAR(wrapAnglePositive(-0.5, kPi), kPi - 0.5, 1e-12);
  EXPECT_GE(wrapAnglePositive(-1e-18, kPi), 0.0);
  EXPECT_LT(wrapAnglePositive(-1e-18, kPi), kPi);
}

TEST(RotatedRectangle, IntersectionMatchesSampling) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> pos(-2.0, 2.0), ext(0.3, 4.5), ang(-4.0, 4.0);
  double worst = 0;
  for (int t = 0; t < 150; ++t) {
    const RotatedRectangle a{pos(rng), pos(rng), ext(rng), ext(rng), ang(rng)};
    const RotatedRectangle b{pos(rng), pos(rng), ext(rng), ext(rng), ang(rng)};
    const double exact = intersectionArea(a, b);
    const double ref = sampledIntersection(a, b);
    const double tol = 0.02 * std::min(a.area(), b.area()) + 0.01;
    EXPECT_NEAR(exact, ref, tol) << "case " << t;
    worst = std::max(worst, std::abs(exact - ref));
    EXPECT_NEAR(intersectionArea(b, a), exact, 1e-9);
  }
  RecordProperty("worst_abs_error_m2", std::to_string(worst));
}

TEST(RotatedRectangle, SpecialCases) {
  const RotatedRectangle a{0, 0, 4, 2, 0.3};
  EXPECT_NEAR(intersectionArea(a, a), 8.0, 1e-9);
  EXPECT_EQ(intersectionArea(a, RotatedRectangle{100, 0, 4, 2, 0}), 0.0);
  EXPECT_EQ(intersectionArea(a, RotatedRectangle{0, 0, 0, 2, 0}), 0.0);
  EXPECT_EQ(intersectionArea(a, RotatedRectangle{NAN, 0, 4, 2, 0}), 0.0);
  // A half turn is the same rectangle.
  EXPECT_NEAR(intersectionArea(a, RotatedRectangle{0, 0, 4, 2, 0.3 + kPi}), 8.0, 1e-9);
  // Crossed at 90 degrees: a 2 x 2 square.
  EXPECT_NEAR(
      intersectionArea(RotatedRectangle{0, 0, 4, 2, 0}, RotatedRectangle{0, 0, 4, 2, kPi / 2}), 4.0,
      1e-9);
}

TEST(OrientedBox, ContainsCornersAndFootprintAgree) {
  OrientedBox b = OrientedBox::fromCenter(Eigen::Vector3f(5, -3, 0.2f), 4.0f, 1.8f, 1.5f, 0.7f);
  EXPECT_NEAR(b.bottom_center.z(), 0.2f - 0.75f, 1e-6);
  EXPECT_TRUE(b.contains(b.center()));
  const auto c = b.corners();
  for (int i = 0; i < 8; ++i) {
    EXPECT_TRUE(b.contains(c.col(i), 1e-4f));
    // Just beyond a corner, away from the centre, is outside.
    const Eigen::Vector3f out = c.col(i) + 0.05f * (c.col(i) - b.center()).normalized();
    EXPECT_FALSE(b.contains(out));
  }
  // Corner 0 is front-left: +length/2 along the heading, +width/2 to the left.
  const Eigen::Vector3f fwd(std::cos(0.7f), std::sin(0.7f), 0),
      left(-std::sin(0.7f), std::cos(0.7f), 0);
  const Eigen::Vector3f expect0 = b.bottom_center + 2.0f * fwd + 0.9f * left;
  EXPECT_NEAR((c.col(0) - expect0).norm(), 0.0f, 1e-5f);
  EXPECT_NEAR(b.footprint().area(), 4.0 * 1.8, 1e-6);
}

TEST(OrientedBox, OverlapsMatchBruteForce) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> pos(-1.5f, 1.5f), ext(0.5f, 4.0f), ang(-3.2f, 3.2f),
      z(-0.5f, 0.5f);
  for (int t = 0; t < 40; ++t) {
    OrientedBox a, b;
    a.bottom_center = {pos(rng), pos(rng), z(rng)};
    b.bottom_center = {pos(rng), pos(rng), z(rng)};
    a.length = ext(rng), a.width = ext(rng), a.height = ext(rng) * 0.5f, a.yaw = ang(rng);
    b.length = ext(rng), b.width = ext(rng), b.height = ext(rng) * 0.5f, b.yaw = ang(rng);
    // Monte Carlo in a's bounding volume.
    std::mt19937 mc(t);
    const float r = 0.5f * std::hypot(a.length, a.width);
    std::uniform_real_distribution<float> ux(-r, r), uz(0.0f, a.height);
    const int n = 60000;
    int in_both = 0;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3f p = a.bottom_center + Eigen::Vector3f(ux(mc), ux(mc), uz(mc));
      if (a.contains(p) && b.contains(p)) ++in_both;
    }
    const double inter = static_cast<double>(in_both) / n * (2 * r) * (2 * r) * a.height;
    const double iou_ref = inter / (a.volume() + b.volume() - inter);
    EXPECT_NEAR(overlap3d(a, b), iou_ref, 0.02) << "case " << t;
    EXPECT_NEAR(overlap3d(a, b, OverlapCriterion::kFirst), inter / a.volume(), 0.03);
    EXPECT_LE(overlap3d(a, b), bevOverlap(a, b) + 1e-9 + (a.height != b.height ? 1.0 : 0.0));
  }
  OrientedBox a = OrientedBox::fromCenter(Eigen::Vector3f(0, 0, 0), 4, 2, 1.5f, 0.2f);
  EXPECT_NEAR(overlap3d(a, a), 1.0, 1e-9);
  EXPECT_NEAR(bevOverlap(a, a), 1.0, 1e-9);
  OrientedBox above = a;
  above.bottom_center.z() += 2.0f;
  EXPECT_EQ(overlap3d(a, above), 0.0);
  EXPECT_NEAR(bevOverlap(a, above), 1.0, 1e-9);  // same footprint
}

TEST(AxisAlignedBox, FacesAreInsideAndInvalidBoundsAreNamed) {
  const AxisAlignedBox box{Eigen::Vector3f(-1.0f, -2.0f, -3.0f), Eigen::Vector3f(1.0f, 2.0f, 3.0f)};
  EXPECT_EQ(box.invalidAxis(), -1);
  EXPECT_FALSE(box.excludes(1.0f, -2.0f, 3.0f));  // a corner
  EXPECT_FALSE(box.excludes(0.0f, 0.0f, 0.0f));
  EXPECT_TRUE(box.excludes(1.0001f, 0.0f, 0.0f));
  EXPECT_TRUE(box.excludes(0.0f, 0.0f, -3.0001f));
  AxisAlignedBox flat = box;
  flat.max_pt.y() = flat.min_pt.y();  // a flat box is valid, but has no volume
  EXPECT_EQ(flat.invalidAxis(), -1);
  EXPECT_EQ(flat.flatAxis(), 1);
  EXPECT_EQ(box.flatAxis(), -1);
  AxisAlignedBox bad = box;
  bad.min_pt.z() = 4.0f;
  EXPECT_EQ(bad.invalidAxis(), 2);
  bad.min_pt.y() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(bad.invalidAxis(), 1);
}

TEST(OrderStatistics, MedianPercentileAndQuantileDefinitions) {
  const std::vector<double> v = {5, 1, 4, 2, 3, 6};  // sorted: 1 2 3 4 5 6
  EXPECT_EQ(median(v), 3.5);                         // mean of the two middle values
  EXPECT_EQ(medianElement(v), 4.0);                  // the upper middle sample
  // Nearest rank: rank ceil(p / 100 * 6) of the sorted sample, always a sample.
  EXPECT_EQ(nearestRankPercentile(v, 50.0), 3.0);
  EXPECT_EQ(nearestRankPercentile(v, 95.0), 6.0);
  EXPECT_EQ(nearestRankPercentile(v, 100.0 / 6.0), 1.0);  // exactly rank 1 despite rounding
  EXPECT_EQ(nearestRankPercentile(v, 1.0), 1.0);
  EXPECT_EQ(nearestRankPercentile(v, 100.0), 6.0);
  // Interpolated: position q (n - 1) between the order statistics.
  const std::vector<double> sorted = {1, 2, 3, 4, 5, 6};
  EXPECT_EQ(interpolatedQuantile(sorted, 0.0), 1.0);
  EXPECT_EQ(interpolatedQuantile(sorted, 1.0), 6.0);
  EXPECT_DOUBLE_EQ(interpolatedQuantile(sorted, 0.5), 3.5);
  EXPECT_DOUBLE_EQ(interpolatedQuantile(sorted, 0.1), 1.5);
  EXPECT_EQ(interpolatedQuantile({7.0}, 0.3), 7.0);
}
