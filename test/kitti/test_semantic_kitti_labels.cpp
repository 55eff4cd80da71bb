// SemanticKITTI `.label` files (kitti/semantic_kitti_labels.h): the lower 16 bits are the class and
// the upper 16 the instance, little-endian, one per point; sizes are checked against the file's
// real size and the scan's point count, and every error names the file.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "pcl_vote3deep/io/point_cloud_io.h"
#include "pcl_vote3deep/kitti/semantic_kitti_labels.h"
#include "common/io_test_support.h"

using namespace pcl_vote3deep;
using pcl_vote3deep::test::expectIoError;
using pcl_vote3deep::test::TempDir;
using pcl_vote3deep::test::writeText;

namespace {

std::string littleEndian(const std::vector<std::uint32_t>& values) {
  std::string bytes;
  for (const std::uint32_t v : values)
    for (int b = 0; b < 4; ++b) bytes.push_back(static_cast<char>((v >> (8 * b)) & 0xFFu));
  return bytes;
}

}  // namespace

TEST(SemanticKittiLabels, SplitsClassAndInstanceOfRandomValues) {
  TempDir dir;
  std::mt19937 rng(3);
  std::vector<std::uint32_t> values(1000);
  for (auto& v : values) v = static_cast<std::uint32_t>(rng());
  values[0] = (7u << 16) | 10u;  // instance 7 of a car
  writeText(dir.path() / "a.label", littleEndian(values));
  const auto labels = readSemanticKittiLabels((dir.path() / "a.label").string(), values.size());
  ASSERT_EQ(labels.size(), values.size());
  EXPECT_EQ(labels[0].semantic, 10);
  EXPECT_EQ(labels[0].instance, 7);
  for (std::size_t i = 0; i < values.size(); ++i) {
    EXPECT_EQ(labels[i].semantic, values[i] % 65536u) << i;
    EXPECT_EQ(labels[i].instance, values[i] / 65536u) << i;
  }
}

TEST(SemanticKittiLabels, RefusesWrongSizesNamingTheFile) {
  TempDir dir;
  const std::string odd = (dir.path() / "odd.label").string();
  writeText(odd, std::string(10, '\0'));
  expectIoError([&] { readSemanticKittiLabels(odd, 2); }, {"odd.label", "4-byte"});
  const std::string three = (dir.path() / "three.label").string();
  writeText(three, littleEndian({1, 2, 3}));
  expectIoError([&] { readSemanticKittiLabels(three, 4); },
                {"three.label", "3 labels", "4 points"});
  // A huge expected count is refused from the file's size, before anything is allocated.
  expectIoError([&] { readSemanticKittiLabels(three, std::size_t(1) << 60); }, {"three.label"});
  expectIoError([&] { readSemanticKittiLabels((dir.path() / "none.label").string(), 1); },
                {"none.label"});
  EXPECT_TRUE(readSemanticKittiLabels((dir.path() / "three.label").string(), 3).size() == 3);
}

TEST(SemanticKittiLabels, LoadsAScanWithItsLabelsAndRefusesAMismatch) {
  TempDir dir;
  std::filesystem::create_directories(dir.path() / "velodyne");
  std::filesystem::create_directories(dir.path() / "labels");
  pcl::PointCloud<pcl::PointXYZI> cloud;
  for (int i = 0; i < 5; ++i) {
    pcl::PointXYZI p;
    p.x = static_cast<float>(i) + 1.0f, p.y = 0.5f, p.z = -1.0f, p.intensity = 0.25f;
    cloud.push_back(p);
  }
  saveVelodyneBin((dir.path() / "velodyne" / "s1.bin").string(), cloud);
  saveVelodyneBin((dir.path() / "velodyne" / "s2.bin").string(), cloud);
  saveVelodyneBin((dir.path() / "velodyne" / "unlabelled.bin").string(), cloud);
  writeText(dir.path() / "labels" / "s1.label", littleEndian({10, 10 | (3u << 16), 40, 30, 0}));
  writeText(dir.path() / "labels" / "s2.label", littleEndian({10, 10}));
  EXPECT_EQ(semanticKittiScanIds(dir.path().string()), (std::vector<std::string>{"s1", "s2"}));
  pcl::PointCloud<pcl::PointXYZI> read;
  const auto labels = loadSemanticKittiScan(dir.path().string(), "s1", read);
  ASSERT_EQ(read.size(), 5u);
  ASSERT_EQ(labels.size(), 5u);
  EXPECT_EQ(labels[1].instance, 3);
  EXPECT_FLOAT_EQ(read[4].x, 5.0f);
  expectIoError([&] { loadSemanticKittiScan(dir.path().string(), "s2", read); },
                {"s2.label", "2 labels", "5 points"});
  expectIoError([&] { semanticKittiScanIds((dir.path() / "velodyne").string()); },
                {"velodyne", "SemanticKITTI"});
}

TEST(SemanticKittiLabels, MapsClassesToKittiTypes) {
  EXPECT_EQ(semanticKittiObjectType(10).value_or(""), "Car");
  EXPECT_EQ(semanticKittiObjectType(252).value_or(""), "Car");
  EXPECT_EQ(semanticKittiObjectType(30).value_or(""), "Pedestrian");
  EXPECT_EQ(semanticKittiObjectType(254).value_or(""), "Pedestrian");
  EXPECT_EQ(semanticKittiObjectType(31).value_or(""), "Cyclist");
  EXPECT_EQ(semanticKittiObjectType(20).value_or(""), "Van");
  EXPECT_FALSE(semanticKittiObjectType(11));  // a parked bicycle
  EXPECT_FALSE(semanticKittiObjectType(40));
  EXPECT_TRUE(isSemanticKittiGround(40));
  EXPECT_TRUE(isSemanticKittiGround(72));
  EXPECT_FALSE(isSemanticKittiGround(10));
}
