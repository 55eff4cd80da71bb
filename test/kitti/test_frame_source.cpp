#include <gtest/gtest.h>

#include <filesystem>

#include "common/io_test_support.h"
#include "pcl_vote3deep/kitti/frame_source.h"

using namespace pcl_vote3deep;
using pcl_vote3deep::test::TempDir;

TEST(FrameSource, ReadsKittiLayout) {
  FrameSource src(test::sampleDir());
  EXPECT_TRUE(src.isKittiLayout());
  ASSERT_EQ(src.ids().size(), 8u);
  EXPECT_EQ(src.ids().front(), "000000");
  EXPECT_EQ(src.ids().back(), "007347");
  pcl::PointCloud<pcl::PointXYZI> cloud;
  EXPECT_GT(src.loadCloud("002155", cloud).points_read, 10000u);
  const auto labels = src.loadLabels("000001");
  ASSERT_TRUE(labels.has_value());
  EXPECT_FALSE(labels->empty());
  EXPECT_TRUE(src.loadCalibration("000001").has_value());
}

TEST(FrameSource, ReadsPlainPcdFolderTheSameWay) {
  TempDir t;
  pcl::PointCloud<pcl::PointXYZI> cloud;
  loadPointCloud(test::sampleDir() + "/velodyne/000004.bin", cloud);
  savePointCloud(t.file("b.pcd"), cloud);
  savePointCloud(t.file("a.ply"), cloud);
  test::writeText(t.file("notes.txt"), "ignored");
  FrameSource src(t.path().string());
  EXPECT_FALSE(src.isKittiLayout());
  ASSERT_EQ(src.ids().size(), 2u);
  EXPECT_EQ(src.ids()[0], "a");
  pcl::PointCloud<pcl::PointXYZI> back;
  EXPECT_EQ(src.loadCloud("b", back).points_read, cloud.size());
  EXPECT_FALSE(src.loadLabels("b").has_value());
  EXPECT_FALSE(src.loadCalibration("b").has_value());
}

TEST(FrameSource, SplitsAndErrors) {
  TempDir t;
  std::filesystem::create_directories(t.path() / "velodyne");
  std::filesystem::create_directories(t.path() / "ImageSets");
  pcl::PointCloud<pcl::PointXYZI> cloud;
  cloud.push_back(pcl::PointXYZI(1.0f));
  saveVelodyneBin(t.file("velodyne/000001.bin"), cloud);
  saveVelodyneBin(t.file("velodyne/000002.bin"), cloud);
  test::writeText(t.file("ImageSets/val.txt"), "000002\n");
  test::writeText(t.file("ImageSets/bad.txt"), "000002\n000009\n");
  FrameSource src(t.path().string());
  EXPECT_EQ(src.splitIds("val"), std::vector<std::string>{"000002"});
  test::expectIoError([&] { src.splitIds("bad"); }, {"bad.txt:2", "000009"});
  test::expectIoError([&] { src.splitIds("nosuch"); }, {"nosuch"});
  test::expectIoError([&] { src.cloudPath("424242"); }, {"424242"});
  // A label file that exists but is broken is an error, not "no labels".
  std::filesystem::create_directories(t.path() / "label_2");
  test::writeText(t.file("label_2/000001.txt"), "Car 1 2\n");
  test::expectIoError([&] { src.loadLabels("000001"); }, {"000001.txt:1"});
  test::expectIoError([&] { FrameSource(t.file("nosuchdir")); }, {"nosuchdir", "not a directory"});
  TempDir empty;
  test::expectIoError([&] { FrameSource(empty.path().string()); }, {"no point clouds"});
}
