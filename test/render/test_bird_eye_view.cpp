// BirdEyeView: pixel mapping, point and box drawing, side-by-side layout, PNG round trip.
#include <gtest/gtest.h>

#include <cstdio>

#include "pcl_vote3deep/kitti/frame_source.h"
#include "pcl_vote3deep/render/bird_eye_view.h"

using namespace pcl_vote3deep;

namespace {

bool same(Rgb a, Rgb b) { return a.r == b.r && a.g == b.g && a.b == b.b; }

BirdEyeViewOptions plainOptions() {
  BirdEyeViewOptions o;
  o.x_min = 0;
  o.x_max = 20;
  o.y_min = -10;
  o.y_max = 10;
  o.resolution = 0.1;
  o.range_ring_step = 0;
  o.point_alpha = 1.0f;
  return o;
}

}  // namespace

TEST(BirdEyeView, MapsForwardUpAndLeftLeft) {
  const BirdEyeView bev(plainOptions());
  EXPECT_EQ(bev.imageWidth(), 200);
  EXPECT_EQ(bev.imageHeight(), 200);
  double c, r;
  bev.toPixel(20, 10, c, r);  // far left corner
  EXPECT_NEAR(c, 0, 1e-9);
  EXPECT_NEAR(r, 0, 1e-9);
  bev.toPixel(0, -10, c, r);  // near right corner
  EXPECT_NEAR(c, 200, 1e-9);
  EXPECT_NEAR(r, 200, 1e-9);
  bev.toPixel(10, 2.5, c, r);
  EXPECT_NEAR(c, 75, 1e-9);
  EXPECT_NEAR(r, 100, 1e-9);
}

TEST(BirdEyeView, DrawsPointsWithTheHeightColour) {
  BirdEyeViewOptions o = plainOptions();
  const BirdEyeView bev(o);
  pcl::PointCloud<pcl::PointXYZI> cloud;
  pcl::PointXYZI p;
  p.x = 10.05f;
  p.y = 2.45f;
  p.z = static_cast<float>(o.z_max) + 0.5f;  // above the colour range: clamped to white
  cloud.push_back(p);
  p.x = 15.05f;
  p.y = -5.05f;
  p.z = static_cast<float>(o.z_min) - 0.5f;
  cloud.push_back(p);
  const RgbImage im = bev.render(cloud);
  EXPECT_TRUE(same(im.pixel(75, 99), BirdEyeView::colourMap(1.0)));
  EXPECT_TRUE(same(im.pixel(150, 49), BirdEyeView::colourMap(0.0)));
  int lit = 0;
  for (int y = 0; y < 150; ++y)  // away from the drawn recording car
    for (int x = 0; x < im.width(); ++x)
      if (!same(im.pixel(x, y), o.background)) ++lit;
  EXPECT_EQ(lit, 2);
}

TEST(BirdEyeView, DrawsLabelBoxesAtTheirFootprint) {
  const BirdEyeView bev(plainOptions());
  // A real calibration: the box is built in the rect camera frame and drawn in velodyne's.
  const KittiCalibration calib =
      KittiCalibration::load(std::string(VOTE3DEEP_DATA_DIR) + "/kitti_sample/calib/000000.txt");
  KittiObject car;
  car.type = "Car";
  car.height = 1.5f;
  car.width = 1.8f;
  car.length = 4.0f;
  car.rotation_y = 0.0f;  // heading along the camera x axis = velodyne -y
  car.location = calib.velodyneToRect(Eigen::Vector3d(10, 0, -1.73)).cast<float>();
  pcl::PointCloud<pcl::PointXYZI> empty;
  const RgbImage im = bev.render(empty, {car}, &calib);
  const Eigen::Matrix<double, 3, 8> corners = calib.boxCornersVelodyne(car);
  const Rgb green = BirdEyeView::labelColour("Car");
  for (int k = 0; k < 4; ++k) {
    double c, r;
    bev.toPixel(corners(0, k), corners(1, k), c, r);
    bool found = false;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if (same(im.pixel(static_cast<int>(c) + dx, static_cast<int>(r) + dy), green)) found = true;
    EXPECT_TRUE(found) << "corner " << k;
  }
  // The footprint is ~4 m along velodyne y (across the image) and ~1.8 m along x.
  EXPECT_NEAR(std::abs(corners(1, 0) - corners(1, 1)), 4.0, 0.05);
  // The box interior stays empty.
  double c, r;
  bev.toPixel(10.0, 1.0, c, r);
  EXPECT_TRUE(same(im.pixel(static_cast<int>(c), static_cast<int>(r)), Rgb{0, 0, 0}));
  // DontCare lines (no 3D box) are skipped.
  KittiObject dc;
  dc.type = "DontCare";
  dc.location = Eigen::Vector3f(-1000, -1000, -1000);
  EXPECT_NO_THROW(bev.render(empty, {dc}, &calib));
}

TEST(BirdEyeView, SideBySideLayoutAndPngRoundTrip) {
  RgbImage a(30, 20, {10, 20, 30}), b(40, 25, {200, 100, 50});
  const RgbImage both = concatenateHorizontally({a, b}, 5, {255, 255, 255});
  EXPECT_EQ(both.width(), 75);
  EXPECT_EQ(both.height(), 25);
  EXPECT_TRUE(same(both.pixel(0, 0), Rgb{10, 20, 30}));
  EXPECT_TRUE(same(both.pixel(32, 0), Rgb{255, 255, 255}));
  EXPECT_TRUE(same(both.pixel(35, 24), Rgb{200, 100, 50}));
  EXPECT_TRUE(same(both.pixel(10, 22), Rgb{255, 255, 255}));  // below the shorter image

  // A real frame rendered to PNG and read back.
  FrameSource src(std::string(VOTE3DEEP_DATA_DIR) + "/kitti_sample");
  pcl::PointCloud<pcl::PointXYZI> cloud;
  src.loadCloud("000003", cloud);
  const BirdEyeView bev;
  const KittiCalibration calib = src.loadCalibration("000003").value();
  const RgbImage im = bev.render(cloud, src.loadLabels("000003").value(), &calib, "000003");
  const std::string path = std::string(VOTE3DEEP_BINARY_DIR) + "/test_bev_000003.png";
  im.savePng(path);
  const RgbImage back = RgbImage::loadPng(path);
  ASSERT_EQ(back.width(), im.width());
  ASSERT_EQ(back.height(), im.height());
  EXPECT_EQ(back.data(), im.data());
  std::remove(path.c_str());
}

namespace {

int countColour(const RgbImage& im, Rgb c, int x0, int y0, int x1, int y1) {
  int n = 0;
  for (int y = std::max(0, y0); y < std::min(im.height(), y1); ++y)
    for (int x = std::max(0, x0); x < std::min(im.width(), x1); ++x) n += same(im.pixel(x, y), c);
  return n;
}

BevBox carAt(double x, double y, bool ground_truth) {
  return BevBox{
      OrientedBox::fromCenter(Eigen::Vector3f(static_cast<float>(x), static_cast<float>(y), -1.0f),
                              4.0f, 1.8f, 1.5f, 0.3f),
      "Car", ground_truth};
}

}  // namespace

TEST(BirdEyeView, GroundTruthThinDetectionsThickSensorNotWhite) {
  BirdEyeViewOptions o = plainOptions();
  o.draw_legend = false;
  o.draw_scale = false;
  const BirdEyeView bev(o);
  pcl::PointCloud<pcl::PointXYZI> empty;
  const Rgb green = BirdEyeView::labelColour("Car");
  const int thin = countColour(bev.render(empty, {carAt(10, 0, true)}), green, 0, 0, 200, 200);
  const int thick = countColour(bev.render(empty, {carAt(10, 0, false)}), green, 0, 0, 200, 200);
  EXPECT_GT(thin, 20);
  EXPECT_GT(thick, thin + thin / 2);
  // The ego marker has its own colour: not white, not a class colour.
  for (const char* cls : {"Car", "Pedestrian", "Cyclist", "Van", "Misc"})
    EXPECT_FALSE(same(o.sensor_colour, BirdEyeView::labelColour(cls))) << cls;
  EXPECT_FALSE(same(o.sensor_colour, Rgb{255, 255, 255}));
  const RgbImage im = bev.render(empty);
  double c, r;
  bev.toPixel(0, 0, c, r);
  EXPECT_TRUE(same(im.pixel(static_cast<int>(c), static_cast<int>(r) - 1), o.sensor_colour));
}

TEST(BirdEyeView, LegendListsClassesOutlinesAndSensorAndAScaleIsDrawn) {
  BirdEyeViewOptions o = plainOptions();
  o.x_min = -20;
  o.x_max = 60;
  o.y_min = -40;
  o.y_max = 40;
  o.range_ring_step = 10;
  const BirdEyeView bev(o);
  // A Car detection and a Pedestrian ground-truth box far from the corners.
  BevBox ped = carAt(30, 0, true);
  ped.class_name = "Pedestrian";
  const std::vector<BevBox> boxes = {carAt(30, 10, false), ped};
  const std::vector<LegendEntry> key = bev.legend(boxes);
  ASSERT_EQ(key.size(), 5u);  // Car, Pedestrian, ground truth, detection, sensor
  EXPECT_EQ(key[0].text, "Car");
  EXPECT_EQ(key[1].text, "Pedestrian");
  EXPECT_EQ(key[2].style, LegendEntry::Style::kThinLine);
  EXPECT_EQ(key[3].style, LegendEntry::Style::kThickLine);
  EXPECT_EQ(key[4].text, "sensor (ego car)");
  EXPECT_EQ(bev.legend({}).size(), 1u);  // only the sensor

  pcl::PointCloud<pcl::PointXYZI> empty;
  const RgbImage im = bev.render(empty, boxes);
  const int w = im.width(), h = im.height();
  // The legend: class swatches in the bottom-left corner.
  EXPECT_GT(countColour(im, BirdEyeView::labelColour("Car"), 0, h - 130, 60, h), 20);
  EXPECT_GT(countColour(im, BirdEyeView::labelColour("Pedestrian"), 0, h - 130, 60, h), 20);
  EXPECT_GT(countColour(im, o.sensor_colour, 0, h - 130, 60, h), 10);
  // The scale: 800 px are 80 m, so the bar is 10 m = 100 px long, at the bottom right.
  EXPECT_GE(countColour(im, Rgb{235, 235, 235}, w - 130, h - 20, w, h - 8), 100);
  // Without them, those corners stay background.
  o.draw_legend = o.draw_scale = false;
  const RgbImage bare = BirdEyeView(o).render(empty, boxes);
  EXPECT_EQ(countColour(bare, BirdEyeView::labelColour("Car"), 0, h - 130, 60, h), 0);
  EXPECT_EQ(countColour(bare, Rgb{235, 235, 235}, w - 130, h - 20, w, h - 8), 0);
}
