// refineCentreAcrossRay: the centre moves across the line of sight onto the points' mean and
// keeps its range; the detector applies it only to the classes it is asked to.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "common/detection_test_support.h"
#include "pcl_vote3deep/detection/centre_refinement.h"
#include "pcl_vote3deep/detection/vote3deep_detector.h"
#include "pcl_vote3deep/geometry/angle.h"

using namespace pcl_vote3deep;

namespace {
/// Reference: the frame turned so that the ray sensor -> centre is its x axis; the points'
/// mean y there, turned back.
Eigen::Vector2f referenceCentre(const std::vector<Eigen::Vector2f>& pts, const Eigen::Vector2f& c,
                                const Eigen::Vector2f& sensor) {
  const double a = std::atan2(c.y() - sensor.y(), c.x() - sensor.x());
  const double ca = std::cos(a), sa = std::sin(a);
  double sum = 0.0;
  for (const Eigen::Vector2f& p : pts) sum += -sa * (p.x() - c.x()) + ca * (p.y() - c.y());
  const double m = sum / static_cast<double>(pts.size());
  return Eigen::Vector2f(static_cast<float>(c.x() - sa * m), static_cast<float>(c.y() + ca * m));
}

/// The near half of a circle of radius r around `truth` as a sensor at `sensor` sees it.
std::vector<Eigen::Vector2f> visibleArc(const Eigen::Vector2f& truth, float r,
                                        const Eigen::Vector2f& sensor, int n, float noise,
                                        std::mt19937& rng) {
  std::normal_distribution<float> g(0.0f, noise);
  const Eigen::Vector2f ray = truth - sensor;
  const double a0 = std::atan2(-ray.y(), -ray.x());  // towards the sensor
  std::vector<Eigen::Vector2f> out;
  for (int i = 0; i < n; ++i) {
    const double a = a0 - 0.5 * kPi + kPi * (i + 0.5) / n;
    out.emplace_back(truth.x() + r * std::cos(a) + g(rng), truth.y() + r * std::sin(a) + g(rng));
  }
  return out;
}
}  // namespace

TEST(CentreRefinement, MatchesTheReferenceAndKeepsTheRange) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> pos(-40.0f, 40.0f), off(-0.3f, 0.3f);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector2f sensor(pos(rng) * 0.05f, pos(rng) * 0.05f);
    const Eigen::Vector2f truth(pos(rng), pos(rng));
    if ((truth - sensor).norm() < 3.0f) continue;
    const std::vector<Eigen::Vector2f> pts = visibleArc(truth, 0.3f, sensor, 40, 0.02f, rng);
    const Eigen::Vector2f start = truth + Eigen::Vector2f(off(rng), off(rng));
    const Eigen::Vector2f got = refineCentreAcrossRay(pts, start, sensor);
    const Eigen::Vector2f ref = referenceCentre(pts, start, sensor);
    EXPECT_NEAR(got.x(), ref.x(), 1e-3f) << trial;
    EXPECT_NEAR(got.y(), ref.y(), 1e-3f) << trial;
    // Along the ray nothing moves: the range is kept.
    const Eigen::Vector2f ray = (start - sensor).normalized();
    EXPECT_NEAR(ray.dot(got - sensor), ray.dot(start - sensor), 1e-3f) << trial;
    // Across it, the object's centre is found to within the noise and the arc's curvature
    // (the start is up to 0.3 m off).
    const Eigen::Vector2f across(-ray.y(), ray.x());
    EXPECT_LT(std::abs(across.dot(got - truth)), 0.03f) << trial;
  }
}

TEST(CentreRefinement, DegenerateInputsKeepTheCentre) {
  const Eigen::Vector2f c(10.0f, 2.0f), o(0.0f, 0.0f);
  EXPECT_EQ(refineCentreAcrossRay({}, c, o), c);
  EXPECT_EQ(refineCentreAcrossRay({{10.0f, 2.5f}, {10.0f, 2.5f}}, c, o), c);  // < 3 points
  EXPECT_EQ(refineCentreAcrossRay({{1.0f, 1.0f}, {2.0f, 2.0f}, {3.0f, 3.0f}}, o, o), o);
  // Non-finite points are skipped: three finite points decide.
  const float nan = std::nanf("");
  const Eigen::Vector2f got = refineCentreAcrossRay(
      {{10.0f, 2.4f}, {nan, 1.0f}, {10.0f, 2.4f}, {10.0f, 2.4f}, {1.0f, nan}}, {10.0f, 2.0f}, o);
  EXPECT_TRUE(got.allFinite());
  EXPECT_GT(got.y(), 2.2f);
  EXPECT_THROW(refineCentreAcrossRay({}, {nan, 0.0f}, o), std::invalid_argument);
  EXPECT_THROW(refineCentreAcrossRay({}, c, {0.0f, INFINITY}), std::invalid_argument);
}

TEST(Vote3DeepDetector, CentreRefinementMovesListedClassesOnly) {
  // A pedestrian-sized block whose centre lies between the 0.2 m score cells.
  const OrientedBox truth =
      OrientedBox::fromCenter(Eigen::Vector3f(12.0f, -3.07f, -0.05f), 0.6f, 0.6f, 1.7f, 0.0f);
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZI>>();
  test::addSolidBox(*cloud, truth);
  Vote3DeepDetector<pcl::PointXYZI> det;
  test::useTemplateModel(det, test::templateModel("Pedestrian", 0.6f, 0.6f, 1.7f, 2, 20.0f), cloud);
  std::vector<Detection> plain, refined, other;
  det.detect(plain);
  ASSERT_FALSE(plain.empty());
  // Across the line of sight from the origin, the block's centre is the points' mean.
  const Eigen::Vector2f t = truth.bottom_center.head<2>();
  const Eigen::Vector2f across = Eigen::Vector2f(-t.y(), t.x()).normalized();
  const auto lateral = [&](const Detection& d) {
    return across.dot(d.box.bottom_center.head<2>() - t);
  };
  EXPECT_GT(std::abs(lateral(plain.front())), 0.02f);
  det.setCentreRefinement({"Pedestrian"});
  det.detect(refined);
  ASSERT_EQ(refined.size(), plain.size());
  EXPECT_NEAR(lateral(refined.front()), 0.0f, 0.005f);
  EXPECT_FLOAT_EQ(refined.front().score, plain.front().score);
  // Along the line of sight from the score cell's centre, nothing moves.
  const Eigen::Vector2f c0 = plain.front().box.bottom_center.head<2>();
  EXPECT_NEAR(c0.normalized().dot(refined.front().box.bottom_center.head<2>() - c0), 0.0f, 1e-4f);
  EXPECT_FLOAT_EQ(refined.front().box.bottom_center.z(), plain.front().box.bottom_center.z());
  // A class without a model is refused (issue 37 row 4); an empty list leaves the boxes.
  EXPECT_THROW(det.setCentreRefinement({"Cyclist"}), std::invalid_argument);
  det.setCentreRefinement({});
  det.detect(other);
  ASSERT_EQ(other.size(), plain.size());
  EXPECT_EQ(other.front().box.bottom_center, plain.front().box.bottom_center);
  EXPECT_THROW(det.setCentreRefinement({"Pedestrian"}, -1.0f), std::invalid_argument);
  EXPECT_THROW(det.setCentreRefinement({"Pedestrian"}, 0.2f, NAN), std::invalid_argument);
}

TEST(Vote3DeepDetector, CentreRefinementUsesTheCloudsSensorOrigin) {
  // Seen from a sensor beside it (+y), the across-ray direction is x: the block's y stays.
  const OrientedBox truth =
      OrientedBox::fromCenter(Eigen::Vector3f(12.07f, -3.07f, -0.05f), 0.6f, 0.6f, 1.7f, 0.0f);
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZI>>();
  test::addSolidBox(*cloud, truth);
  cloud->sensor_origin_ = Eigen::Vector4f(12.0f, 10.0f, 0.0f, 0.0f);
  Vote3DeepDetector<pcl::PointXYZI> det;
  test::useTemplateModel(det, test::templateModel("Pedestrian", 0.6f, 0.6f, 1.7f, 2, 20.0f), cloud);
  std::vector<Detection> plain, refined;
  det.detect(plain);
  det.setCentreRefinement({"Pedestrian"});
  det.detect(refined);
  ASSERT_FALSE(plain.empty());
  ASSERT_EQ(refined.size(), plain.size());
  EXPECT_GT(std::abs(plain.front().box.bottom_center.x() - truth.bottom_center.x()), 0.02f);
  EXPECT_NEAR(refined.front().box.bottom_center.x(), truth.bottom_center.x(), 0.015f);
  EXPECT_NEAR(refined.front().box.bottom_center.y(), plain.front().box.bottom_center.y(), 0.015f);
  // A non-finite sensor origin: the centres are kept, nothing fails.
  cloud->sensor_origin_ = Eigen::Vector4f(NAN, 10.0f, 0.0f, 0.0f);
  std::vector<Detection> unknown;
  det.detect(unknown);
  ASSERT_EQ(unknown.size(), plain.size());
  EXPECT_EQ(unknown.front().box.bottom_center, plain.front().box.bottom_center);
}

TEST(CentreRefinement, GroundHeightIsTheMedian) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> h(-2.0f, 1.0f);
  for (int n = 5; n < 60; ++n) {
    std::vector<float> v(static_cast<std::size_t>(n));
    for (float& x : v) x = h(rng);
    std::vector<float> sorted = v;
    std::sort(sorted.begin(), sorted.end());
    const std::size_t m = sorted.size() / 2;
    const float ref = n % 2 ? sorted[m] : 0.5f * (sorted[m - 1] + sorted[m]);
    const auto got = groundHeight(v);
    ASSERT_TRUE(got.has_value()) << n;
    EXPECT_FLOAT_EQ(*got, ref) << n;
  }
  EXPECT_FALSE(groundHeight({1.0f, 2.0f, 3.0f, 4.0f}).has_value());  // < 5 heights
  EXPECT_FALSE(groundHeight({}, 0).has_value());
  const float nan = std::nanf("");
  EXPECT_FLOAT_EQ(*groundHeight({nan, 1.0f, INFINITY, 2.0f, 3.0f}, 3), 2.0f);
  EXPECT_FALSE(groundHeight({nan, 1.0f, INFINITY, 2.0f, 3.0f}, 4).has_value());
}

TEST(Vote3DeepDetector, CentreRefinementPutsTheBottomOnTheGround) {
  // A pedestrian-sized block standing on a flat ground at a height between the score cells'.
  const float ground = -1.63f;
  const OrientedBox truth = OrientedBox::fromCenter(Eigen::Vector3f(12.0f, -3.0f, ground + 0.85f),
                                                    0.6f, 0.6f, 1.7f, 0.0f);
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZI>>();
  test::addSolidBox(*cloud, truth);
  pcl::PointCloud<pcl::PointXYZI> road;
  // The road around it: beyond the template's kernel (0.5 m) and within the ground ring.
  for (float x = 10.0f; x < 14.0f; x += 0.25f)
    for (float y = -5.0f; y < -1.0f; y += 0.25f) {
      const float beyond = std::max(std::abs(x - 12.0f), std::abs(y + 3.0f));
      if (beyond < 0.8f || beyond > 2.0f) continue;
      pcl::PointXYZI p;
      p.x = x;
      p.y = y;
      p.z = ground;
      p.intensity = 0.2f;
      road.push_back(p);
    }
  *cloud += road;
  Vote3DeepDetector<pcl::PointXYZI> det;
  test::useTemplateModel(det, test::templateModel("Pedestrian", 0.6f, 0.6f, 1.7f, 2, 10.0f), cloud);
  std::vector<Detection> plain, refined;
  det.detect(plain);
  ASSERT_FALSE(plain.empty());
  // The strongest detection is the block's; its bottom lies on a score cell's height.
  ASSERT_LT((plain.front().box.bottom_center.head<2>() - truth.bottom_center.head<2>()).norm(),
            0.3f);
  EXPECT_GT(std::abs(plain.front().box.bottom_center.z() - ground), 0.02f);
  det.setCentreRefinement({"Pedestrian"});
  det.detect(refined);
  ASSERT_EQ(refined.size(), plain.size());
  EXPECT_NEAR(refined.front().box.bottom_center.z(), ground, 1e-4f);
  EXPECT_FLOAT_EQ(refined.front().box.height, plain.front().box.height);
}
