// refineHeading: the L-shape closeness fit recovers the heading of box outlines seen from a
// sensor, and the detector applies it only to the classes it is asked to.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "common/detection_test_support.h"
#include "pcl_vote3deep/detection/heading_refinement.h"
#include "pcl_vote3deep/detection/vote3deep_detector.h"
#include "pcl_vote3deep/geometry/angle.h"

using namespace pcl_vote3deep;

namespace {
/// The outline a sensor at the origin sees of an l x w rectangle centred at c with heading h:
/// points every `spacing` m along the (one or two) sides facing the origin, with Gaussian noise.
std::vector<Eigen::Vector2f> visibleOutline(const Eigen::Vector2f& c, float l, float w, double h,
                                            float spacing, float noise, std::mt19937& rng) {
  std::normal_distribution<float> n(0.0f, noise);
  const Eigen::Vector2f e1(std::cos(h), std::sin(h)), e2(-std::sin(h), std::cos(h));
  std::vector<Eigen::Vector2f> out;
  // Side k: outward normal and half extents (along the normal, along the side).
  const Eigen::Vector2f normals[4] = {e1, -e1, e2, -e2};
  const float half_n[4] = {0.5f * l, 0.5f * l, 0.5f * w, 0.5f * w};
  const float half_t[4] = {0.5f * w, 0.5f * w, 0.5f * l, 0.5f * l};
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector2f mid = c + half_n[k] * normals[k];
    if (normals[k].dot(-mid) <= 0.0f) continue;  // faces away from the sensor
    const Eigen::Vector2f t(-normals[k].y(), normals[k].x());
    for (float s = -half_t[k]; s <= half_t[k]; s += spacing)
      out.push_back(mid + s * t + Eigen::Vector2f(n(rng), n(rng)));
  }
  return out;
}
}  // namespace

TEST(HeadingRefinement, RecoversTheHeadingOfNoisyOutlines) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> off(-0.38, 0.38), ang(0.0, kTwoPi), dist(6.0, 35.0),
      bin(0.0, kPi);
  HeadingSearch search;
  search.half_width = kPi / 8;  // 4 bins over a half turn
  double worst = 0.0;
  int within_3deg = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const double start = bin(rng), truth = start + off(rng);
    const double r = dist(rng), a = ang(rng);
    const Eigen::Vector2f c(static_cast<float>(r * std::cos(a)),
                            static_cast<float>(r * std::sin(a)));
    const auto pts = visibleOutline(c, 4.2f, 1.7f, truth, 0.1f, 0.03f, rng);
    const double got = refineHeading(pts, start, search);
    EXPECT_LE(std::abs(got - start), search.half_width + 1e-9);
    // Only the axis is observable: compare modulo a quarter turn (a rectangle's sides).
    const double err = std::abs(std::remainder(got - truth, 0.5 * kPi));
    worst = std::max(worst, err);
    within_3deg += err < 0.05 ? 1 : 0;
    EXPECT_LT(err, 0.1) << "trial " << trial << " truth " << truth << " start " << start;
  }
  // Nearly every outline within 3 deg (one seen almost end-on may miss by a little more); the
  // noise is not a no-op.
  EXPECT_GE(within_3deg, 195);
  EXPECT_GT(worst, 0.0);
}

TEST(HeadingRefinement, IsTheBestHeadingOfTheSearchGrid) {
  std::mt19937 rng(3);
  const auto pts = visibleOutline(Eigen::Vector2f(15.0f, 4.0f), 4.0f, 1.6f, 0.6, 0.15f, 0.05f, rng);
  HeadingSearch search;
  search.half_width = 0.4;
  search.step = 0.01;
  const double got = refineHeading(pts, 0.5, search);
  const double best = headingCloseness(pts, got, search.min_distance);
  for (int i = -40; i <= 40; ++i)
    EXPECT_LE(headingCloseness(pts, 0.5 + 0.01 * i, search.min_distance), best + 1e-9) << i;
}

TEST(HeadingRefinement, DegenerateInputsAndArguments) {
  std::mt19937 rng(1);
  auto pts = visibleOutline(Eigen::Vector2f(10.0f, 0.0f), 4.0f, 1.6f, 0.3, 0.1f, 0.0f, rng);
  HeadingSearch search;
  search.half_width = 0.4;
  const double clean = refineHeading(pts, 0.0, search);
  EXPECT_GT(std::abs(clean), 0.2);
  // Non-finite points are skipped: same answer.
  pts.emplace_back(std::nanf(""), 1.0f);
  pts.emplace_back(INFINITY, 0.0f);
  EXPECT_DOUBLE_EQ(refineHeading(pts, 0.0, search), clean);
  // Too few points, a zero-width search, a non-finite heading: unchanged.
  const std::vector<Eigen::Vector2f> few(pts.begin(), pts.begin() + 3);
  EXPECT_DOUBLE_EQ(refineHeading(few, 0.1, search), 0.1);
  HeadingSearch none = search;
  none.half_width = 0.0;
  EXPECT_DOUBLE_EQ(refineHeading(pts, 0.1, none), 0.1);
  EXPECT_TRUE(std::isnan(refineHeading(pts, std::nan(""), search)));
  EXPECT_EQ(headingCloseness({}, 0.0, 0.01), 0.0);
  HeadingSearch bad = search;
  bad.half_width = -1.0;
  EXPECT_THROW(refineHeading(pts, 0.0, bad), std::invalid_argument);
  bad = search;
  bad.step = 0.0;
  EXPECT_THROW(refineHeading(pts, 0.0, bad), std::invalid_argument);
  bad = search;
  bad.half_width = 1e9;
  EXPECT_THROW(refineHeading(pts, 0.0, bad), std::invalid_argument);
}

// End to end: a car turned 0.25 rad off bin 0 of 4 is reported at the bin's heading without
// refinement and at its own with it; classes not listed keep their bin headings.
TEST(Vote3DeepDetector, HeadingRefinementFitsListedClassesOnly) {
  const float truth_yaw = 0.25f;
  const OrientedBox truth =
      OrientedBox::fromCenter(Eigen::Vector3f(12.0f, -3.0f, -0.9f), 4.0f, 1.6f, 1.4f, truth_yaw);
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZI>>();
  test::addSolidBox(*cloud, truth);
  Vote3DeepDetector<pcl::PointXYZI> det;
  test::useTemplateModel(det, test::templateModel("Car", 4.0f, 1.6f, 1.4f, 4, 200.0f), cloud);
  std::vector<Detection> plain, refined, other;
  det.detect(plain);
  ASSERT_FALSE(plain.empty());
  EXPECT_NEAR(plain.front().box.yaw, 0.0f, 1e-6);
  det.setHeadingRefinement({"Car"});
  det.detect(refined);
  ASSERT_EQ(refined.size(), plain.size());
  EXPECT_NEAR(refined.front().box.yaw, truth_yaw, 0.035f);
  EXPECT_FLOAT_EQ(refined.front().score, plain.front().score);
  EXPECT_GT(bevOverlap(refined.front().box, truth), bevOverlap(plain.front().box, truth));
  // A class without a model is refused (issue 37 row 4); an empty list leaves the boxes.
  EXPECT_THROW(det.setHeadingRefinement({"Cyclist"}), std::invalid_argument);
  det.setHeadingRefinement({});
  det.detect(other);
  ASSERT_EQ(other.size(), plain.size());
  EXPECT_FLOAT_EQ(other.front().box.yaw, plain.front().box.yaw);
  EXPECT_THROW(det.setHeadingRefinement({"Car"}, -1.0f), std::invalid_argument);
  EXPECT_THROW(det.setHeadingRefinement({"Car"}, 0.2f, NAN), std::invalid_argument);
}
