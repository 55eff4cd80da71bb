#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>

#include <cmath>
#include <limits>

#include "common/io_test_support.h"
#include "pcl_vote3deep/io/point_cloud_io.h"

using namespace pcl_vote3deep;
using pcl_vote3deep::test::TempDir;

namespace {
pcl::PointCloud<pcl::PointXYZI> makeCloud(int n) {
  pcl::PointCloud<pcl::PointXYZI> c;
  for (int i = 0; i < n; ++i) {
    pcl::PointXYZI p;
    p.x = 0.5f * i;
    p.y = -1.25f * i;
    p.z = 0.01f * i - 1.7f;
    p.intensity = static_cast<float>(i % 100) / 100.0f;
    c.push_back(p);
  }
  return c;
}
void expectSame(const pcl::PointCloud<pcl::PointXYZI>& a,
                const pcl::PointCloud<pcl::PointXYZI>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_FLOAT_EQ(a[i].x, b[i].x);
    EXPECT_FLOAT_EQ(a[i].y, b[i].y);
    EXPECT_FLOAT_EQ(a[i].z, b[i].z);
    EXPECT_FLOAT_EQ(a[i].intensity, b[i].intensity);
  }
}
}  // namespace

TEST(PointCloudIo, BinRoundTrip) {
  TempDir t;
  const auto cloud = makeCloud(1000);
  saveVelodyneBin(t.file("a.bin"), cloud);
  pcl::PointCloud<pcl::PointXYZI> back;
  const CloudLoadStats s = loadVelodyneBin(t.file("a.bin"), back);
  EXPECT_EQ(s.points_read, 1000u);
  EXPECT_EQ(s.points_dropped, 0u);
  EXPECT_TRUE(back.is_dense);
  expectSame(cloud, back);
}

TEST(PointCloudIo, PcdAndPlyRoundTripThroughGenericLoader) {
  TempDir t;
  const auto cloud = makeCloud(257);
  for (const char* name : {"c.pcd", "c.PLY", "c.bin"}) {
    savePointCloud(t.file(name), cloud);
    pcl::PointCloud<pcl::PointXYZI> back;
    const CloudLoadStats s = loadPointCloud(t.file(name), back);
    EXPECT_EQ(s.points_read, 257u) << name;
    expectSame(cloud, back);
  }
}

TEST(PointCloudIo, RealSampleFrameLoads) {
  pcl::PointCloud<pcl::PointXYZI> cloud;
  const CloudLoadStats s = loadPointCloud(test::sampleDir() + "/velodyne/000000.bin", cloud);
  EXPECT_GT(s.points_read, 100000u);
  EXPECT_EQ(cloud.size() + s.points_dropped, s.points_read);
  for (const auto& p : cloud)
    ASSERT_TRUE(std::isfinite(p.x) && p.intensity >= 0 && p.intensity <= 1);
}

TEST(PointCloudIo, NonFinitePointsAreDroppedAndCounted) {
  TempDir t;
  auto cloud = makeCloud(10);
  cloud[3].x = std::numeric_limits<float>::quiet_NaN();
  cloud[7].intensity = std::numeric_limits<float>::infinity();
  saveVelodyneBin(t.file("nan.bin"), cloud);
  pcl::PointCloud<pcl::PointXYZI> back;
  const CloudLoadStats s = loadPointCloud(t.file("nan.bin"), back);
  EXPECT_EQ(s.points_read, 10u);
  EXPECT_EQ(s.points_dropped, 2u);
  EXPECT_EQ(back.size(), 8u);
  EXPECT_TRUE(back.is_dense);
  EXPECT_FLOAT_EQ(back[3].x, cloud[4].x);

  cloud.is_dense = false;
  pcl::io::savePCDFileASCII(t.file("nan.pcd"), cloud);
  const CloudLoadStats s2 = loadPointCloud(t.file("nan.pcd"), back);
  EXPECT_EQ(s2.points_dropped, 2u);
  EXPECT_EQ(back.size(), 8u);
}

TEST(PointCloudIo, PcdWithoutIntensityLoadsWithZeroIntensity) {
  TempDir t;
  pcl::PointCloud<pcl::PointXYZ> xyz;
  xyz.push_back(pcl::PointXYZ(1, 2, 3));
  xyz.push_back(pcl::PointXYZ(4, 5, 6));
  pcl::io::savePCDFileBinary(t.file("xyz.pcd"), xyz);
  pcl::PointCloud<pcl::PointXYZI> back;
  loadPointCloud(t.file("xyz.pcd"), back);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_FLOAT_EQ(back[1].y, 5.0f);
  EXPECT_FLOAT_EQ(back[1].intensity, 0.0f);
}

TEST(PointCloudIo, BadInputsRaiseClearErrors) {
  TempDir t;
  pcl::PointCloud<pcl::PointXYZI> c;
  test::expectIoError([&] { loadPointCloud(t.file("missing.bin"), c); },
                      {"missing.bin", "does not exist"});
  test::writeText(t.file("odd.bin"), std::string(17, '\0'));
  test::expectIoError([&] { loadPointCloud(t.file("odd.bin"), c); }, {"odd.bin", "multiple of 16"});
  test::writeText(t.file("x.xyz"), "1 2 3\n");
  test::expectIoError([&] { loadPointCloud(t.file("x.xyz"), c); }, {"x.xyz", "extension"});
  test::writeText(t.file("junk.pcd"), "this is not a pcd file\n");
  test::expectIoError([&] { loadPointCloud(t.file("junk.pcd"), c); }, {"junk.pcd"});
  test::writeText(t.file("junk.ply"), "ply\nformat nonsense\n");
  test::expectIoError([&] { loadPointCloud(t.file("junk.ply"), c); }, {"junk.ply"});
  test::expectIoError([&] { loadPointCloud(t.path().string(), c); }, {"extension"});
  std::filesystem::create_directory(t.file("dir.bin"));
  test::expectIoError([&] { loadPointCloud(t.file("dir.bin"), c); }, {"dir.bin", "directory"});
  test::expectIoError([&] { saveVelodyneBin(t.file("no/such/dir/a.bin"), c); },
                      {"a.bin", "writing"});
}

TEST(PointCloudIo, EmptyBinIsAValidEmptyCloud) {
  TempDir t;
  test::writeText(t.file("empty.bin"), "");
  pcl::PointCloud<pcl::PointXYZI> c;
  EXPECT_EQ(loadPointCloud(t.file("empty.bin"), c).points_read, 0u);
  EXPECT_TRUE(c.empty());
}

TEST(PointCloudIo, MalformedPcdAndPlyHeadersAreErrorsNotCrashes) {
  TempDir t;
  pcl::PointCloud<pcl::PointXYZI> c;
  const std::string hdr =
      "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
      "WIDTH 100\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 100\nDATA binary\n";
  test::writeText(t.file("trunc.pcd"), hdr + std::string(40, '\0'));
  test::expectIoError([&] { loadPointCloud(t.file("trunc.pcd"), c); }, {"trunc.pcd", "truncated"});
  test::writeText(t.file("nosize.pcd"),
                  "FIELDS x y z\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n");
  test::expectIoError([&] { loadPointCloud(t.file("nosize.pcd"), c); },
                      {"nosize.pcd", "FIELDS/SIZE"});
  test::writeText(t.file("nodata.pcd"), "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\n");
  test::expectIoError([&] { loadPointCloud(t.file("nodata.pcd"), c); }, {"nodata.pcd", "DATA"});
  test::writeText(t.file("noxyz.pcd"),
                  "FIELDS a b c\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n");
  test::expectIoError([&] { loadPointCloud(t.file("noxyz.pcd"), c); }, {"noxyz.pcd", "x, y, z"});
  test::writeText(t.file("noend.ply"), "ply\nformat ascii 1.0\nelement vertex 1\n");
  test::expectIoError([&] { loadPointCloud(t.file("noend.ply"), c); }, {"noend.ply", "end_header"});
}
