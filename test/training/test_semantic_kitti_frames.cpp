// SemanticKITTI scans as KITTI training frames (training/semantic_kitti_frames.h), on a synthetic
// labelled scan (common/semantic_kitti_test_support.h): a car ahead, a car behind and a parked
// bicycle.  Every view of the scan becomes a frame the trainer loads; each car is labelled in
// the views that see it and only there, its box the fitted box of its instance; the bicycle,
// which has no KITTI type, becomes a DontCare region over its points' image extent.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>

#include "common/dirs_test_support.h"
#include "common/semantic_kitti_test_support.h"
#include "pcl_vote3deep/geometry/angle.h"
#include "pcl_vote3deep/io/io_error.h"
#include "pcl_vote3deep/io/point_cloud_io.h"
#include "pcl_vote3deep/simulation/default_calibration.h"
#include "pcl_vote3deep/training/scan_views.h"
#include "pcl_vote3deep/training/semantic_kitti_frames.h"
#include "pcl_vote3deep/training/training_set.h"

using namespace pcl_vote3deep;
namespace fs = std::filesystem;

namespace {

OrientedBox bicycleBox(float x, float y) {
  OrientedBox b;
  b.bottom_center = Eigen::Vector3f(x, y, test::kGround);
  b.length = 1.7f, b.width = 0.5f, b.height = 1.1f, b.yaw = 0.3f;
  return b;
}

// Writes the scan as DIR/velodyne/ID.bin and DIR/labels/ID.label.
void writeScan(const fs::path& dir, const std::string& id,
               const pcl::PointCloud<pcl::PointXYZI>& cloud,
               const std::vector<SemanticKittiPointLabel>& labels) {
  fs::create_directories(dir / "velodyne");
  fs::create_directories(dir / "labels");
  saveVelodyneBin((dir / "velodyne" / (id + ".bin")).string(), cloud);
  std::ofstream f(dir / "labels" / (id + ".label"), std::ios::binary);
  for (const auto& l : labels) {
    const std::uint32_t v =
        static_cast<std::uint32_t>(l.semantic) | (static_cast<std::uint32_t>(l.instance) << 16);
    f.write(reinterpret_cast<const char*>(&v), sizeof(v));
  }
}

// Whether azimuth a (rad) lies within half_fov of the view's axis.
bool inView(double a, const ScanView& v, double half_fov) {
  return std::abs(wrapAngle(a - v.azimuth)) <= half_fov;
}

}  // namespace

TEST(SemanticKittiFrames, EveryViewIsAFrameLabelledWithTheObjectsItSees) {
  test::TempDir tmp;
  const OrientedBox ahead = test::carBox(14.0f, 3.0f, 0.5f);
  const OrientedBox behind = test::carBox(-15.0f, 2.0f, -0.3f);
  const OrientedBox bicycle = bicycleBox(10.0f, -3.0f);
  pcl::PointCloud<pcl::PointXYZI> cloud;
  std::vector<SemanticKittiPointLabel> labels;
  test::cast({{ahead, 10, 1}, {behind, 10, 2}, {bicycle, 11, 7}}, cloud, labels);
  const fs::path sk = tmp.path() / "sk", out = tmp.path() / "frames";
  writeScan(sk, "s1", cloud, labels);

  const KittiCalibration reference = defaultKittiCalibration();
  const std::vector<ScanView> views = fullScanViews(reference);
  ASSERT_GE(views.size(), 4u);
  const SemanticKittiFrameCounts n =
      writeSemanticKittiFrames(sk.string(), {}, out.string(), reference);
  EXPECT_EQ(n.scans, 1);
  EXPECT_EQ(n.frames, static_cast<int>(views.size()));

  // The trainer reads them as any KITTI folder.
  const TrainingSet set = TrainingSet::load({{out.string(), 1.0}}, "Car", std::nullopt, "training");
  ASSERT_EQ(set.frames().size(), views.size());
  const double half_fov = cameraHalfFieldOfView(reference);
  int ahead_views = 0, behind_views = 0, car_labels = 0;
  for (const TrainingFrame& f : set.frames()) {
    const std::size_t k = static_cast<std::size_t>(std::stoi(f.id.substr(f.id.rfind('v') + 1)));
    ASSERT_LT(k, views.size());
    EXPECT_EQ(f.id, "s1_v" + std::to_string(k));
    EXPECT_NEAR(wrapAngle(cameraAzimuth(f.calibration) - views[k].azimuth), 0.0, 1e-6);
    for (const OrientedBox& b : f.objects) {
      ++car_labels;
      // Labelled only where the view sees the car (its centre's azimuth within the field of
      // view, up to the half-width of the car's angular extent).
      const double a = std::atan2(b.bottom_center.y(), b.bottom_center.x());
      EXPECT_TRUE(inView(a, views[k], half_fov + 0.2)) << f.id;
      const bool is_ahead = (b.bottom_center - ahead.bottom_center).head<2>().norm() < 0.6f;
      const bool is_behind = (b.bottom_center - behind.bottom_center).head<2>().norm() < 0.6f;
      EXPECT_TRUE(is_ahead || is_behind) << f.id << ": a car where there is none";
      ahead_views += is_ahead, behind_views += is_behind;
    }
    // The views that see a car's centre all label it.
    for (const OrientedBox* car : {&ahead, &behind}) {
      const double a = std::atan2(car->bottom_center.y(), car->bottom_center.x());
      if (!inView(a, views[k], half_fov - 0.2)) continue;
      bool found = false;
      for (const OrientedBox& b : f.objects)
        found |= (b.bottom_center - car->bottom_center).head<2>().norm() < 0.6f;
      EXPECT_TRUE(found) << f.id << " sees a car it does not label";
    }
    // The bicycle: a DontCare region exactly where the view sees it, covering its centre.
    const double ab = std::atan2(bicycle.bottom_center.y(), bicycle.bottom_center.x());
    if (inView(ab, views[k], half_fov - 0.2)) {
      ASSERT_EQ(f.dont_care.size(), 1u) << f.id;
      double depth = 0.0;
      const Eigen::Vector2d uv = f.calibration.projectRectToImage(
          f.calibration.velodyneToRect(bicycle.center().cast<double>()), &depth);
      ASSERT_GT(depth, 0.0);
      const ImageBox& d = f.dont_care[0];
      EXPECT_TRUE(uv.x() >= d.left && uv.x() <= d.right && uv.y() >= d.top && uv.y() <= d.bottom)
          << f.id;
    } else if (!inView(ab, views[k], half_fov + 0.3)) {
      EXPECT_TRUE(f.dont_care.empty()) << f.id;
    }
  }
  EXPECT_GE(ahead_views, 1);
  EXPECT_GE(behind_views, 1);
  EXPECT_EQ(n.objects.at("Car"), car_labels);
  EXPECT_GE(n.dont_care, 1);
}

TEST(SemanticKittiFrames, ViewLabelsAreTheObjectsInTheCamerasView) {
  const OrientedBox ahead = test::carBox(12.0f, -2.0f, 1.0f);
  const OrientedBox behind = test::carBox(-12.0f, 0.0f, 0.0f);
  pcl::PointCloud<pcl::PointXYZI> cloud;
  std::vector<SemanticKittiPointLabel> labels;
  test::cast({{ahead, 10, 1}, {behind, 10, 2}}, cloud, labels);
  const KittiCalibration calib = defaultKittiCalibration();
  const auto objects = semanticKittiObjects(cloud, labels, calib);
  const auto lines = semanticKittiViewLabels(cloud, labels, calib);
  ASSERT_EQ(objects.size(), 2u);
  ASSERT_EQ(lines.size(), 1u);  // the car behind the camera is not labelled
  EXPECT_TRUE(objects[0].in_camera_view);
  EXPECT_FALSE(objects[1].in_camera_view);
  EXPECT_EQ(formatKittiLabelLine(lines[0]), formatKittiLabelLine(objects[0].label));
  EXPECT_THROW(semanticKittiViewLabels(cloud, {}, calib), std::invalid_argument);
}

TEST(SemanticKittiFrames, AnUnknownScanIsNamed) {
  test::TempDir tmp;
  pcl::PointCloud<pcl::PointXYZI> cloud;
  std::vector<SemanticKittiPointLabel> labels;
  test::cast({{test::carBox(10.0f, 0.0f, 0.0f), 10, 1}}, cloud, labels);
  writeScan(tmp.path() / "sk", "s1", cloud, labels);
  try {
    writeSemanticKittiFrames((tmp.path() / "sk").string(), {"s2"}, (tmp.path() / "out").string(),
                             defaultKittiCalibration());
    FAIL() << "no error for a scan the folder does not hold";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("'s2'"), std::string::npos) << e.what();
  }
}
