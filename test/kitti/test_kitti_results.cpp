// KITTI result lines from sensor-frame detections (kitti_results.h), and the KITTI composition
// the apps use: camera view filter -> detector -> adaptor.
#include <gtest/gtest.h>

#include <cmath>

#include "common/detection_test_support.h"
#include "pcl_vote3deep/detection/vote3deep_detector.h"
#include "pcl_vote3deep/kitti/camera_frustum_filter.h"
#include "pcl_vote3deep/kitti/kitti_box.h"
#include "pcl_vote3deep/kitti/kitti_results.h"

using namespace pcl_vote3deep;
using pcl_vote3deep::test::addSolidBox;
using pcl_vote3deep::test::carAt;
using pcl_vote3deep::test::templateModel;

namespace {
const std::string kSample = std::string(VOTE3DEEP_DATA_DIR) + "/kitti_sample";

Detection detectionAt(const OrientedBox& box, const std::string& cls = "Car", float score = 1) {
  Detection d;
  d.class_name = cls;
  d.score = score;
  d.box = box;
  return d;
}
}  // namespace

TEST(KittiResults, ResultLineIsTheSensorBoxInTheCameraFrame) {
  const KittiCalibration calib = KittiCalibration::load(kSample + "/calib/000000.txt");
  const Detection d = detectionAt(carAt(15.0f, 1.0f, 0.3f), "Car", 2.5f);
  const auto o = toKittiResult(d, calib);
  ASSERT_TRUE(o.has_value());
  EXPECT_EQ(o->type, "Car");
  EXPECT_TRUE(o->has_score);
  EXPECT_FLOAT_EQ(o->score, 2.5f);
  EXPECT_GT(o->bbox[2], o->bbox[0]);
  EXPECT_GE(o->bbox[0], 0.0f);
  EXPECT_LE(o->bbox[2], kKittiImageWidth - 1);
  const OrientedBox back = sensorBoxFromLabel(*o, calib);
  EXPECT_LT((back.bottom_center - d.box.bottom_center).norm(), 1e-3f);
  // The 2D box is KittiCalibration::projectBoxToImage's, for any image size.
  const auto small = toKittiResult(d, calib, 700, 300);
  ASSERT_TRUE(small.has_value());
  const auto expect = calib.projectBoxToImage(*small, 700, 300);
  ASSERT_TRUE(expect.has_value());
  EXPECT_TRUE(small->bbox.isApprox(expect->cast<float>()));
  // Behind the camera: no result line.
  EXPECT_FALSE(toKittiResult(detectionAt(carAt(-15.0f, 0.0f, 0.0f)), calib).has_value());
}

TEST(KittiResults, DropsBoxesOutsideTheImageAndLimitsPerClassAmongTheRest) {
  const KittiCalibration calib = KittiCalibration::load(kSample + "/calib/000000.txt");
  const std::vector<Detection> dets = {
      detectionAt(carAt(-15.0f, 0.0f, 0.0f), "Car", 5),  // behind: dropped, not counted
      detectionAt(carAt(15.0f, 1.0f, 0.0f), "Car", 4),
      detectionAt(carAt(25.0f, -3.0f, 0.0f), "Car", 3),
      detectionAt(carAt(20.0f, 4.0f, 0.0f), "Pedestrian", 2)};
  const auto all = toKittiResults(dets, calib);
  ASSERT_EQ(all.size(), 3u);
  EXPECT_FLOAT_EQ(all[0].score, 4.0f);  // in the detections' order
  const auto one = toKittiResults(dets, calib, kKittiImageWidth, kKittiImageHeight, 1);
  ASSERT_EQ(one.size(), 2u);
  EXPECT_FLOAT_EQ(one[0].score, 4.0f);
  EXPECT_EQ(one[1].type, "Pedestrian");
  // The detections behind the lines, for sensor-frame output of the same objects.
  std::vector<Detection> in_image = {dets[0]};  // replaced, not appended to
  const auto lines = toKittiResults(dets, calib, kKittiImageWidth, kKittiImageHeight, 1, &in_image);
  ASSERT_EQ(in_image.size(), lines.size());
  EXPECT_FLOAT_EQ(in_image[0].score, 4.0f);
  EXPECT_EQ(in_image[1].class_name, "Pedestrian");
  EXPECT_EQ(in_image[1].box.bottom_center, dets[3].box.bottom_center);
}

TEST(KittiResults, WithoutCalibrationTheSensorBoxInKittiAxes) {
  const Detection d = detectionAt(carAt(10.0f, 2.0f, 0.5f), "Cyclist", 0.7f);
  const auto lines = toUncalibratedKittiResults({d});
  ASSERT_EQ(lines.size(), 1u);
  const KittiObject& o = lines[0];
  EXPECT_EQ(o.type, "Cyclist");
  EXPECT_TRUE(o.has_score);
  EXPECT_FLOAT_EQ(o.score, 0.7f);
  EXPECT_EQ(o.bbox, Eigen::Vector4f::Zero());
  // camera x = -sensor y, y = -z, z = x
  EXPECT_NEAR(o.location.x(), -2.0f, 1e-5f);
  EXPECT_NEAR(o.location.y(), -d.box.bottom_center.z(), 1e-5f);
  EXPECT_NEAR(o.location.z(), 10.0f, 1e-5f);
  EXPECT_LT(
      (sensorBoxFromLabel(o, KittiCalibration::axisSwap()).bottom_center - d.box.bottom_center)
          .norm(),
      1e-4f);
}

TEST(KittiResults, CameraViewFilterThenDetectorThenAdaptor) {
  const KittiCalibration calib = KittiCalibration::load(kSample + "/calib/000000.txt");
  const OrientedBox front = carAt(15.0f, 1.0f, 0.0f), behind = carAt(-15.0f, 0.0f, 0.0f);
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZI>>();
  for (const OrientedBox& b : {front, behind}) addSolidBox(*cloud, b);
  CameraFrustumFilter<pcl::PointXYZI> view;
  view.setCalibration(calib);
  view.setInputCloud(cloud);
  auto in_view = std::make_shared<pcl::Indices>();
  view.filter(*in_view);
  Vote3DeepDetector<pcl::PointXYZI> det;
  det.addModel(templateModel("Car", 4.0f, 1.6f, 1.4f, 4, 500.0f));
  det.setInputCloud(cloud);
  det.setIndices(in_view);
  std::vector<Detection> dets;
  det.detect(dets);
  ASSERT_EQ(dets.size(), 1u);
  EXPECT_GT(overlap3d(dets[0].box, front), 0.5);
  const auto lines = toKittiResults(dets, calib);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_FLOAT_EQ(lines[0].score, dets[0].score);
}
