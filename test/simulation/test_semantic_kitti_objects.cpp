// SemanticKITTI instances as KITTI objects (simulation/semantic_kitti_objects.h), on synthetic
// scans ray-cast from the sensor against turned boxes over flat ground: the fitted box of a car
// seen from one side against the true box, the box fit's heading against a brute-force search
// over the whole half turn, the visible fraction against a second cast without the occluder (the
// share of the car's rays it hides), and the object bank's entries keep the instance's points.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "common/semantic_kitti_test_support.h"
#include "pcl_vote3deep/detection/heading_refinement.h"
#include "pcl_vote3deep/geometry/angle.h"
#include "pcl_vote3deep/kitti/kitti_label_convention.h"
#include "pcl_vote3deep/simulation/default_calibration.h"
#include "pcl_vote3deep/simulation/semantic_kitti_objects.h"

using namespace pcl_vote3deep;
using pcl_vote3deep::test::carBox;
using pcl_vote3deep::test::cast;
using pcl_vote3deep::test::kGround;
using pcl_vote3deep::test::Solid;

namespace {

// The heading difference modulo a half turn (a box's direction is not known from its points).
double axisError(double a, double b) { return std::abs(std::remainder(a - b, kPi)); }

}  // namespace

TEST(SemanticKittiObjects, FitsTheBoxOfACarSeenFromOneCorner) {
  const KittiCalibration calib = defaultKittiCalibration();
  for (const float yaw : {0.0f, 0.5f, 1.2f, -0.8f}) {
    const OrientedBox truth = carBox(14.0f, 3.0f, yaw);
    pcl::PointCloud<pcl::PointXYZI> cloud;
    std::vector<SemanticKittiPointLabel> labels;
    cast({{truth, 10, 1}}, cloud, labels);
    const auto objects = semanticKittiObjects(cloud, labels, calib);
    ASSERT_EQ(objects.size(), 1u);
    const SemanticKittiObject& o = objects[0];
    EXPECT_EQ(o.type, "Car");
    EXPECT_EQ(o.instance, 1);
    EXPECT_GT(o.indices.size(), 200u);
    EXPECT_GT(bevOverlap(o.box, truth), 0.75) << "yaw " << yaw;
    EXPECT_LT(axisError(o.box.yaw, truth.yaw), 0.05) << "yaw " << yaw;
    EXPECT_NEAR(o.box.bottom_center.z(), kGround,
                0.02);  // the road's height, not the lowest return
    EXPECT_EQ(o.occlusion, 0);
    EXPECT_FLOAT_EQ(o.visible_fraction, 1.0f);
    EXPECT_TRUE(o.in_camera_view);
    EXPECT_EQ(o.difficulty, 0);
    EXPECT_NEAR(o.range(), std::hypot(14.0, 3.0), 0.6);
  }
}

TEST(SemanticKittiObjects, HeadingOfRandomCarsMatchesABruteForceClosenessSearch) {
  // Reference: the closeness criterion at every 0.1 deg of the half turn on the same low points
  // (the search fitInstanceBox runs over +-45 deg, a quarter turn's repeat); and the true box.
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> angle(-kPiF, kPiF), range(8.0f, 30.0f);
  SemanticKittiObjectParameters params;
  int close_to_truth = 0;
  const int trials = 12;
  for (int trial = 0; trial < trials; ++trial) {
    const float azimuth = angle(rng), r = range(rng), yaw = angle(rng);
    const OrientedBox truth = carBox(r * std::cos(azimuth), r * std::sin(azimuth), yaw);
    pcl::PointCloud<pcl::PointXYZI> cloud;
    std::vector<SemanticKittiPointLabel> labels;
    cast({{truth, 10, 4}}, cloud, labels);
    std::vector<Eigen::Vector3f> points;
    Eigen::Vector2f centre = Eigen::Vector2f::Zero();
    for (std::size_t i = 0; i < cloud.size(); ++i)
      if (labels[i].instance == 4) points.push_back(cloud[i].getVector3fMap());
    ASSERT_GT(points.size(), 20u);
    for (const auto& p : points) centre += p.head<2>();
    centre /= static_cast<float>(points.size());
    std::vector<Eigen::Vector2f> low;
    for (const auto& p : points)
      if (p.z() < kGround + params.heading_band) low.push_back(p.head<2>() - centre);
    double best = -1.0, best_heading = 0.0;
    for (int k = 0; k < 1800; ++k) {
      const double h = k * kPi / 1800.0;
      const double c = headingCloseness(low, h, params.fit.heading.min_distance);
      if (c > best) best = c, best_heading = h;
    }
    const OrientedBox fitted = fitInstanceBox(points, "Car", kGround, params);
    EXPECT_LT(std::abs(std::remainder(fitted.yaw - best_heading, 0.5 * kPi)), 1.2 * kPi / 180.0)
        << "trial " << trial;
    if (axisError(fitted.yaw, truth.yaw) < 5.0 * kPi / 180.0 && bevOverlap(fitted, truth) > 0.6)
      ++close_to_truth;
  }
  EXPECT_GE(close_to_truth, trials - 2);
}

TEST(SemanticKittiObjects, VisibleFractionAgreesWithTheRaysAnOccluderHides) {
  const KittiCalibration calib = defaultKittiCalibration();
  const OrientedBox car = carBox(20.0f, 0.0f, 0.2f);
  for (const float offset : {0.0f, 0.4f, 0.8f, 1.2f}) {
    // A wall 1.5 m wide, 1 m tall, between the sensor and the car (class 50, building).
    OrientedBox wall;
    wall.bottom_center = Eigen::Vector3f(12.0f, offset, kGround);
    wall.length = 0.3f, wall.width = 1.5f, wall.height = 1.0f + offset;
    pcl::PointCloud<pcl::PointXYZI> open_cloud, cloud;
    std::vector<SemanticKittiPointLabel> open_labels, labels;
    std::vector<int> open_count, count;
    cast({{car, 10, 2}}, open_cloud, open_labels, &open_count);
    cast({{car, 10, 2}, {wall, 50, 0}}, cloud, labels, &count);
    const double reference = static_cast<double>(count[0]) / open_count[0];
    const auto objects = semanticKittiObjects(cloud, labels, calib);
    ASSERT_EQ(objects.size(), 1u);
    EXPECT_NEAR(objects[0].visible_fraction, reference, 0.12) << "offset " << offset;
    EXPECT_LT(objects[0].visible_fraction, 0.95);
    LabelingParameters labeling;
    const int level = reference >= labeling.occlusion0_min_visible   ? 0
                      : reference >= labeling.occlusion1_min_visible ? 1
                                                                     : 2;
    EXPECT_LE(std::abs(objects[0].occlusion - level), 1);
  }
}

TEST(SemanticKittiObjects, ObjectsOutsideTheCameraGetADifficultyAndKeepTheirPoints) {
  const KittiCalibration calib = defaultKittiCalibration();
  pcl::PointCloud<pcl::PointXYZI> cloud;
  std::vector<SemanticKittiPointLabel> labels;
  OrientedBox person;
  person.bottom_center = Eigen::Vector3f(-8.0f, -2.0f, kGround);
  person.length = 0.5f, person.width = 0.5f, person.height = 1.75f;
  cast(
      {{carBox(-15.0f, 4.0f, 0.1f), 252, 9}, {person, 30, 3}, {carBox(30.0f, -12.0f, 0.0f), 11, 5}},
      cloud, labels);
  const auto objects = semanticKittiObjects(cloud, labels, calib);
  ASSERT_EQ(objects.size(), 2u);             // class 11 (a parked bicycle) is no KITTI object
  EXPECT_EQ(objects[0].type, "Pedestrian");  // by class: person (30) before moving-car (252)
  EXPECT_EQ(objects[1].type, "Car");
  for (const auto& o : objects) {
    EXPECT_FALSE(o.in_camera_view);
    EXPECT_GE(o.difficulty, 0) << o.type;
    const BankObject b = bankObjectOf(o, cloud, "scan");
    ASSERT_EQ(b.points.size(), o.indices.size());
    for (std::size_t i = 0; i < o.indices.size(); ++i)
      EXPECT_EQ(b.points[i].x, cloud[o.indices[i]].x);
    EXPECT_EQ(b.source_id, "scan");
  }
  ObjectBank bank;
  EXPECT_TRUE(bank.addObject(bankObjectOf(objects[0], cloud, "scan")));
  BankObject few = bankObjectOf(objects[0], cloud, "scan");
  few.points.resize(3);
  EXPECT_FALSE(bank.addObject(few));
  EXPECT_EQ(bank.size(), 1u);
}
