#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "common/io_test_support.h"
#include "pcl_vote3deep/kitti/kitti_calibration.h"

using namespace pcl_vote3deep;
using pcl_vote3deep::test::TempDir;

namespace {
std::string calibFile(const std::string& id) { return test::sampleDir() + "/calib/" + id + ".txt"; }
std::string labelFile(const std::string& id) {
  return test::sampleDir() + "/label_2/" + id + ".txt";
}
const char* kIds[] = {"000000", "000001", "000002", "000003",
                      "000004", "000005", "002155", "007347"};
}  // namespace

TEST(KittiCalibration, LoadsSampleValues) {
  const KittiCalibration c = KittiCalibration::load(calibFile("000000"));
  EXPECT_DOUBLE_EQ(c.P[2](0, 0), 707.0493);
  EXPECT_DOUBLE_EQ(c.P[2](0, 3), 45.75831);
  EXPECT_DOUBLE_EQ(c.R0_rect(0, 1), 1.009263e-02);
  EXPECT_DOUBLE_EQ(c.Tr_velo_to_cam(2, 3), -0.3321029);
  EXPECT_DOUBLE_EQ(c.Tr_imu_to_velo(0, 3), -0.8086759);
}

TEST(KittiCalibration, SaveLoadRoundTrip) {
  TempDir t;
  for (const char* id : kIds) {
    const KittiCalibration a = KittiCalibration::load(calibFile(id));
    a.save(t.file("c.txt"));
    const KittiCalibration b = KittiCalibration::load(t.file("c.txt"));
    for (int i = 0; i < 4; ++i) EXPECT_TRUE(a.P[i].isApprox(b.P[i], 1e-12));
    EXPECT_TRUE(a.R0_rect.isApprox(b.R0_rect, 1e-12));
    EXPECT_TRUE(a.Tr_velo_to_cam.isApprox(b.Tr_velo_to_cam, 1e-12));
    EXPECT_TRUE(a.Tr_imu_to_velo.isApprox(b.Tr_imu_to_velo, 1e-12));
  }
}

TEST(KittiCalibration, VelodyneRectTransformsAreInverse) {
  const KittiCalibration c = KittiCalibration::load(calibFile("000003"));
  for (const Eigen::Vector3d& p :
       {Eigen::Vector3d(10, 2, -1), Eigen::Vector3d(-30, 15, 0.5), Eigen::Vector3d(0, 0, 0)}) {
    EXPECT_TRUE(c.rectToVelodyne(c.velodyneToRect(p)).isApprox(p, 1e-9) || p.norm() == 0);
    EXPECT_LT((c.rectToVelodyne(c.velodyneToRect(p)) - p).norm(), 1e-9);
  }
  // A point 10 m ahead of the lidar is ~10 m ahead of the camera (z forward), about 1 m lower
  // (the camera sits lower than the lidar, y points down).
  const Eigen::Vector3d q = c.velodyneToRect(Eigen::Vector3d(10, 0, 0));
  EXPECT_NEAR(q.z(), 10 - 0.27, 0.1);
  EXPECT_NEAR(q.x(), 0.0, 0.1);
  EXPECT_NEAR(q.y(), 0.0, 0.2);
}

TEST(KittiCalibration, BoxCornersMatchDimensionsInBothFrames) {
  const KittiCalibration c = KittiCalibration::load(calibFile("000001"));
  const auto objects = readKittiLabels(labelFile("000001"));
  for (const KittiObject& o : objects) {
    if (o.type == "DontCare") continue;
    const auto r = KittiCalibration::boxCornersRect(o);
    const auto v = c.boxCornersVelodyne(o);
    EXPECT_NEAR((r.col(0) - r.col(1)).norm(), o.length, 1e-5);
    EXPECT_NEAR((r.col(1) - r.col(2)).norm(), o.width, 1e-5);
    EXPECT_NEAR((r.col(0) - r.col(4)).norm(), o.height, 1e-5);
    EXPECT_NEAR((v.col(0) - v.col(1)).norm(), o.length, 1e-4);
    EXPECT_NEAR((v.col(0) - v.col(4)).norm(), o.height, 1e-4);
    // Bottom face centre = location; top face is up (+z in velodyne).
    EXPECT_LT((r.leftCols<4>().rowwise().mean() - o.location.cast<double>()).norm(), 1e-5);
    EXPECT_GT(v(2, 4), v(2, 0));
    // Heading: corner 0 - corner 1 points along rotation_y (camera x rotated about y).
    const Eigen::Vector3d heading = (r.col(0) - r.col(1)) / o.length;
    EXPECT_NEAR(heading.x(), std::cos(o.rotation_y), 1e-5);
    EXPECT_NEAR(heading.z(), -std::sin(o.rotation_y), 1e-5);
  }
}

// For the non-truncated objects of the real frames, projecting the 3D label box gives the
// label's own 2D box within a few pixels (the annotators drew the 2D boxes on the image).
TEST(KittiCalibration, ProjectedLabelBoxesMatchAnnotated2DBoxes) {
  int checked = 0;
  double worst = 0;
  for (const char* id : kIds) {
    const KittiCalibration c = KittiCalibration::load(calibFile(id));
    for (const KittiObject& o : readKittiLabels(labelFile(id))) {
      if (o.type == "DontCare" || o.truncation > 0.0f) continue;
      const auto box = c.projectBoxToImage(o);
      ASSERT_TRUE(box.has_value()) << id << " " << o.type;
      for (int k = 0; k < 4; ++k) {
        const double err = std::abs((*box)[k] - o.bbox[k]);
        worst = std::max(worst, err);
        // Cars within 6 px; the 3D boxes of pedestrians and cyclists enclose the swing of the
        // limbs and are measured up to ~10 px wider than the annotated 2D box.
        const double tol = o.type == "Car" || o.type == "Van" || o.type == "Truck" ? 6.0 : 11.0;
        EXPECT_LT(err, tol) << id << " " << o.type << " coordinate " << k;
      }
      ++checked;
    }
  }
  EXPECT_GE(checked, 20);
  RecordProperty("worst_pixel_error", std::to_string(worst));
}

TEST(KittiCalibration, ProjectionClipsAndRejectsBoxesBehindCamera) {
  const KittiCalibration c = KittiCalibration::load(calibFile("000000"));
  KittiObject o;
  o.height = 1.5f;
  o.width = 1.6f;
  o.length = 4.0f;
  o.location = {0, 1.7f, -10};  // behind the camera
  EXPECT_FALSE(c.projectBoxToImage(o).has_value());
  o.location = {-5, 1.7f, 6};  // left, partly outside the image
  const auto clipped = c.projectBoxToImage(o);
  const auto raw = c.projectBoxToImageUnclipped(o);
  ASSERT_TRUE(clipped && raw);
  EXPECT_LT((*raw)[0], 0.0);
  EXPECT_DOUBLE_EQ((*clipped)[0], 0.0);
  EXPECT_LE((*clipped)[3], kKittiImageHeight - 1);
}

TEST(KittiCalibration, BadFilesNameFileLineAndKey) {
  TempDir t;
  const KittiCalibration good = KittiCalibration::load(calibFile("000000"));
  good.save(t.file("good.txt"));
  std::ifstream in(t.file("good.txt"));
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  ASSERT_EQ(lines.size(), 7u);

  auto without = [&](std::size_t skip) {
    std::string s;
    for (std::size_t i = 0; i < lines.size(); ++i)
      if (i != skip) s += lines[i] + "\n";
    return s;
  };
  test::writeText(t.file("nop2.txt"), without(2));
  test::expectIoError([&] { KittiCalibration::load(t.file("nop2.txt")); },
                      {"nop2.txt", "missing key P2"});
  test::writeText(t.file("nor0.txt"), without(4));
  test::expectIoError([&] { KittiCalibration::load(t.file("nor0.txt")); }, {"nor0.txt", "R0_rect"});
  test::writeText(t.file("notr.txt"), without(5));
  test::expectIoError([&] { KittiCalibration::load(t.file("notr.txt")); },
                      {"notr.txt", "Tr_velo_to_cam"});

  std::string shortp1 = lines[1].substr(0, lines[1].rfind(' '));
  std::string s;
  for (std::size_t i = 0; i < lines.size(); ++i) s += (i == 1 ? shortp1 : lines[i]) + "\n";
  test::writeText(t.file("short.txt"), s);
  test::expectIoError([&] { KittiCalibration::load(t.file("short.txt")); },
                      {"short.txt:2", "P1 has 11 numbers, expected 12"});
  test::writeText(t.file("word.txt"), "P0: 1 2 x\n");
  test::expectIoError([&] { KittiCalibration::load(t.file("word.txt")); }, {"word.txt:1", "'x'"});
  test::writeText(t.file("nocolon.txt"), "P0 1 2 3\n");
  test::expectIoError([&] { KittiCalibration::load(t.file("nocolon.txt")); },
                      {"nocolon.txt:1", "KEY:"});
  test::expectIoError([&] { KittiCalibration::load(t.file("missing.txt")); },
                      {"missing.txt", "cannot be opened"});
}
