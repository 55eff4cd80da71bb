// Unit tests of VoxelFeatureEstimation against hand-computed values and the brute-force
// reference (reference_features.h).
#include <gtest/gtest.h>
#include <pcl/common/transforms.h>

#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <tuple>

#include "common/reference_features_test_support.h"
#include "pcl_vote3deep/features/voxel_feature_estimation.h"

namespace {

using pcl_vote3deep::CellCoord;
using pcl_vote3deep::SparseFeatureGrid;
using pcl_vote3deep::VoxelFeatureEstimation;
using CloudI = pcl::PointCloud<pcl::PointXYZI>;

pcl::PointXYZI pt(float x, float y, float z, float i = 0.0f) {
  pcl::PointXYZI p;
  p.x = x;
  p.y = y;
  p.z = z;
  p.intensity = i;
  return p;
}

CloudI::Ptr cloudOf(std::initializer_list<pcl::PointXYZI> pts) {
  CloudI::Ptr c(new CloudI);
  for (const auto& p : pts) c->push_back(p);
  return c;
}

SparseFeatureGrid gridOf(const CloudI::ConstPtr& cloud, float cell = 0.2f) {
  VoxelFeatureEstimation<pcl::PointXYZI> vfe;
  vfe.setCellSize(cell);
  vfe.setInputCloud(cloud);
  SparseFeatureGrid g;
  vfe.computeFeatureGrid(g);
  return g;
}

const float* cellRow(const SparseFeatureGrid& g, CellCoord c) {
  const std::int64_t r = g.find(c);
  EXPECT_GE(r, 0) << "cell " << c.x << " " << c.y << " " << c.z << " missing";
  return r >= 0 ? g.row(static_cast<std::size_t>(r)) : nullptr;
}

/// Random points uniformly inside cell (i, j, k) of size s (kept away from the faces).
void addUniformInCell(CloudI& cloud, std::mt19937& rng, int n, int i, int j, int k, float s) {
  std::uniform_real_distribution<float> u(0.01f, 0.99f);
  for (int t = 0; t < n; ++t)
    cloud.push_back(pt((i + u(rng)) * s, (j + u(rng)) * s, (k + u(rng)) * s, u(rng)));
}

TEST(VoxelFeatureEstimation, DefaultsAndGetters) {
  VoxelFeatureEstimation<pcl::PointXYZI> vfe;
  EXPECT_FLOAT_EQ(vfe.getCellSize(), 0.2f);
  EXPECT_FLOAT_EQ(vfe.getYaw(), 0.0f);
  EXPECT_FALSE(vfe.getCropEnabled());
  vfe.setCellSize(0.5f);
  vfe.setYaw(0.25f);
  vfe.setCropBox(Eigen::Vector3f(-1, -2, -3), Eigen::Vector3f(1, 2, 3));
  EXPECT_FLOAT_EQ(vfe.getCellSize(), 0.5f);
  EXPECT_FLOAT_EQ(vfe.getYaw(), 0.25f);
  EXPECT_TRUE(vfe.getCropEnabled());
  Eigen::Vector3f mn, mx;
  vfe.getCropBox(mn, mx);
  EXPECT_EQ(mn, Eigen::Vector3f(-1, -2, -3));
  EXPECT_EQ(mx, Eigen::Vector3f(1, 2, 3));
  vfe.setCropEnabled(false);
  EXPECT_FALSE(vfe.getCropEnabled());
}

TEST(VoxelFeatureEstimation, InvalidParametersThrow) {
  VoxelFeatureEstimation<pcl::PointXYZI> vfe;
  EXPECT_THROW(vfe.setCellSize(0.0f), std::invalid_argument);
  EXPECT_THROW(vfe.setCellSize(-0.2f), std::invalid_argument);
  EXPECT_THROW(vfe.setCellSize(std::numeric_limits<float>::quiet_NaN()), std::invalid_argument);
  EXPECT_THROW(vfe.setCellSize(std::numeric_limits<float>::infinity()), std::invalid_argument);
  EXPECT_THROW(vfe.setCropBox(Eigen::Vector3f(0, 0, 1), Eigen::Vector3f(1, 1, 0)),
               std::invalid_argument);
  EXPECT_THROW(vfe.setYaw(std::numeric_limits<float>::infinity()), std::invalid_argument);
  try {
    vfe.setCellSize(-1.0f);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("VoxelFeatureEstimation"), std::string::npos);
  }
  EXPECT_FLOAT_EQ(vfe.getCellSize(), 0.2f);  // unchanged
}

TEST(VoxelFeatureEstimation, NoInputGivesEmptyResults) {
  VoxelFeatureEstimation<pcl::PointXYZI> vfe;
  SparseFeatureGrid g(3);
  vfe.computeFeatureGrid(g);
  EXPECT_TRUE(g.empty());
  EXPECT_EQ(g.channels(), 6);
  CloudI out;
  vfe.filter(out);
  EXPECT_TRUE(out.empty());
}

TEST(VoxelFeatureEstimation, EmptyCloud) {
  CloudI::Ptr c(new CloudI);
  SparseFeatureGrid g = gridOf(c);
  EXPECT_TRUE(g.empty());
  EXPECT_EQ(g.channels(), 6);
}

TEST(VoxelFeatureEstimation, GridCarriesCellSizeAndYaw) {
  VoxelFeatureEstimation<pcl::PointXYZI> vfe;
  vfe.setCellSize(0.3f);
  vfe.setYaw(-0.4f);
  vfe.setInputCloud(cloudOf({pt(1, 1, 1)}));
  SparseFeatureGrid g;
  vfe.computeFeatureGrid(g);
  EXPECT_FLOAT_EQ(g.cellSize(), 0.3f);
  EXPECT_FLOAT_EQ(g.yaw(), -0.4f);
  EXPECT_EQ(g.channels(), pcl_vote3deep::kNumVoxelFeatures);
}

TEST(VoxelFeatureEstimation, PointsOnALineAreLinear) {
  // 10 points on a slanted line inside cell (0, 0, 0).
  CloudI::Ptr c(new CloudI);
  for (int t = 0; t < 10; ++t) {
    const float u = 0.01f + 0.018f * t;
    c->push_back(pt(u, 0.5f * u + 0.02f, 0.3f * u + 0.05f, 0.5f));
  }
  SparseFeatureGrid g = gridOf(c);
  ASSERT_EQ(g.size(), 1u);
  const float* f = cellRow(g, {0, 0, 0});
  EXPECT_FLOAT_EQ(f[0], 1.0f);
  EXPECT_NEAR(f[3], 1.0f, 1e-5);
  EXPECT_NEAR(f[4], 0.0f, 1e-5);
  EXPECT_NEAR(f[5], 0.0f, 1e-5);
}

TEST(VoxelFeatureEstimation, SquareIsPlanarAndRectangleIsHandComputed) {
  // Square of side 0.1 in z = 0.1: covariance diag(0.0025, 0.0025, 0) -> l1 = l2, l3 = 0.
  SparseFeatureGrid g = gridOf(cloudOf({pt(0.05f, 0.05f, 0.1f), pt(0.15f, 0.05f, 0.1f),
                                        pt(0.05f, 0.15f, 0.1f), pt(0.15f, 0.15f, 0.1f)}));
  const float* f = cellRow(g, {0, 0, 0});
  EXPECT_NEAR(f[3], 0.0f, 1e-5);
  EXPECT_NEAR(f[4], 1.0f, 1e-5);
  EXPECT_NEAR(f[5], 0.0f, 1e-5);
  // Rectangle 0.16 x 0.08 -> covariance diag(0.08^2, 0.04^2, 0): linear 0.75, planar 0.25.
  g = gridOf(cloudOf({pt(0.02f, 0.06f, 0.1f), pt(0.18f, 0.06f, 0.1f), pt(0.02f, 0.14f, 0.1f),
                      pt(0.18f, 0.14f, 0.1f)}));
  f = cellRow(g, {0, 0, 0});
  EXPECT_NEAR(f[3], 0.75f, 1e-5);
  EXPECT_NEAR(f[4], 0.25f, 1e-5);
  EXPECT_NEAR(f[5], 0.0f, 1e-5);
  // The same rectangle tilted out of the axes (in the plane x = z) keeps its eigenvalues.
  g = gridOf(cloudOf({pt(0.02f, 0.06f, 0.02f), pt(0.18f, 0.06f, 0.18f), pt(0.02f, 0.14f, 0.02f),
                      pt(0.18f, 0.14f, 0.18f)}));
  f = cellRow(g, {0, 0, 0});
  // Long side has length 0.16 * sqrt(2): l1 = 2 * 0.08^2, l2 = 0.04^2.
  const double l1 = 2 * 0.08 * 0.08, l2 = 0.04 * 0.04;
  EXPECT_NEAR(f[3], (l1 - l2) / l1, 1e-5);
  EXPECT_NEAR(f[4], l2 / l1, 1e-5);
  EXPECT_NEAR(f[5], 0.0f, 1e-5);
}

TEST(VoxelFeatureEstimation, CubeCornersAndUniformBlobAreScattered) {
  // The 8 corners of a cube: covariance d^2 I -> scatter 1.
  CloudI::Ptr c(new CloudI);
  for (int t = 0; t < 8; ++t)
    c->push_back(pt(t & 1 ? 0.15f : 0.05f, t & 2 ? 0.15f : 0.05f, t & 4 ? 0.15f : 0.05f));
  SparseFeatureGrid g = gridOf(c);
  const float* f = cellRow(g, {0, 0, 0});
  EXPECT_NEAR(f[3], 0.0f, 1e-5);
  EXPECT_NEAR(f[4], 0.0f, 1e-5);
  EXPECT_NEAR(f[5], 1.0f, 1e-5);
  // 2000 uniform points in one cell: nearly isotropic.
  CloudI::Ptr blob(new CloudI);
  std::mt19937 rng(7);
  addUniformInCell(*blob, rng, 2000, 3, -2, 1, 0.2f);
  g = gridOf(blob);
  ASSERT_EQ(g.size(), 1u);
  f = cellRow(g, {3, -2, 1});
  EXPECT_GT(f[5], 0.85f);
  EXPECT_LT(f[3], 0.1f);
  EXPECT_NEAR(f[3] + f[4] + f[5], 1.0f, 1e-5);
}

TEST(VoxelFeatureEstimation, ReflectanceMeanAndPopulationVariance) {
  // Constant reflectance.
  SparseFeatureGrid g = gridOf(cloudOf({pt(0.01f, 0.01f, 0.01f, 0.4f), pt(0.1f, 0.02f, 0.03f, 0.4f),
                                        pt(0.05f, 0.12f, 0.07f, 0.4f)}));
  const float* f = cellRow(g, {0, 0, 0});
  EXPECT_NEAR(f[1], 0.4f, 1e-6);
  EXPECT_NEAR(f[2], 0.0f, 1e-7);
  // 0.1, 0.2, 0.3, 0.6: mean 0.3, population variance (0.04 + 0.01 + 0 + 0.09) / 4 = 0.035.
  g = gridOf(cloudOf({pt(0.01f, 0.01f, 0.01f, 0.1f), pt(0.1f, 0.02f, 0.03f, 0.2f),
                      pt(0.05f, 0.12f, 0.07f, 0.3f), pt(0.15f, 0.15f, 0.15f, 0.6f)}));
  f = cellRow(g, {0, 0, 0});
  EXPECT_NEAR(f[1], 0.3f, 1e-6);
  EXPECT_NEAR(f[2], 0.035f, 1e-6);
  // KITTI-style 0..255 reflectance far from the origin: no cancellation.
  g = gridOf(cloudOf({pt(80.01f, -60.01f, 1.01f, 250.0f), pt(80.1f, -60.1f, 1.1f, 252.0f)}));
  f = cellRow(g, {400, -301, 5});
  EXPECT_NEAR(f[1], 251.0f, 1e-4);
  EXPECT_NEAR(f[2], 1.0f, 1e-4);
}

TEST(VoxelFeatureEstimation, OneAndTwoPointCellsAndCoincidentPoints) {
  SparseFeatureGrid g = gridOf(cloudOf({
      pt(0.1f, 0.1f, 0.1f, 0.7f),                                // cell (0,0,0): 1 point
      pt(0.3f, 0.1f, 0.1f, 0.2f), pt(0.35f, 0.15f, 0.1f, 0.6f),  // cell (1,0,0): 2 points
      pt(0.5f, 0.1f, 0.1f, 0.1f), pt(0.5f, 0.1f, 0.1f, 0.1f),
      pt(0.5f, 0.1f, 0.1f, 0.4f),  // cell (2,0,0): 3 coincident points -> l1 = 0
  }));
  ASSERT_EQ(g.size(), 3u);
  const float* f = cellRow(g, {0, 0, 0});
  const float one[6] = {1.0f, 0.7f, 0.0f, 0.0f, 0.0f, 0.0f};
  for (int k = 0; k < 6; ++k) EXPECT_FLOAT_EQ(f[k], one[k]) << k;
  f = cellRow(g, {1, 0, 0});
  EXPECT_FLOAT_EQ(f[0], 1.0f);
  EXPECT_NEAR(f[1], 0.4f, 1e-6);
  EXPECT_NEAR(f[2], 0.04f, 1e-6);  // ((0.6 - 0.2) / 2)^2
  EXPECT_EQ(f[3], 0.0f);           // shape factors defined as 0 for n < 3
  EXPECT_EQ(f[4], 0.0f);
  EXPECT_EQ(f[5], 0.0f);
  f = cellRow(g, {2, 0, 0});
  EXPECT_NEAR(f[1], 0.2f, 1e-6);
  EXPECT_NEAR(f[2], 0.02f, 1e-6);  // values 0.1 0.1 0.4: mean 0.2, var (0.01+0.01+0.04)/3
  EXPECT_EQ(f[3], 0.0f);           // l1 = 0: defined as 0
  EXPECT_EQ(f[4], 0.0f);
  EXPECT_EQ(f[5], 0.0f);
}

TEST(VoxelFeatureEstimation, CellAssignmentAtBoundariesAndNegativeCoordinates) {
  // Cell size 0.5 is exact in binary, so the boundaries are exact.
  SparseFeatureGrid g = gridOf(
      cloudOf({pt(0.0f, 0.0f, 0.0f), pt(0.5f, 0.25f, 0.25f), pt(0.4999f, 1.0f, 0.25f),
               pt(-0.0001f, 0.25f, 0.25f), pt(-0.5f, 0.25f, -0.5f), pt(-0.5001f, 0.25f, -0.75f)}),
      0.5f);
  const std::set<std::tuple<int, int, int>> expect = {{0, 0, 0},  {1, 0, 0},   {0, 2, 0},
                                                      {-1, 0, 0}, {-1, 0, -1}, {-2, 0, -2}};
  std::set<std::tuple<int, int, int>> got;
  for (const CellCoord& c : g.coords()) got.insert({c.x, c.y, c.z});
  EXPECT_EQ(got, expect);
  // 0.2 m cells: x = 0.2f and 0.6f (each slightly above the true multiple) and negatives.
  g = gridOf(cloudOf({pt(0.2f, -0.2f, -1.0f), pt(0.6f, -0.05f, 0.19999f)}));
  EXPECT_TRUE(g.contains({1, -1, -5}));
  EXPECT_TRUE(g.contains({3, -1, 0}));
  EXPECT_EQ(g.size(), 2u);
}

TEST(VoxelFeatureEstimation, CellIndexMatchesFloorOfQuotientOnMultiples) {
  // Random values and exact float multiples k * s, near and on boundaries, several sizes
  // (0.23, 0.45, 0.69 are sizes where s * (1 / s) < 1 in double): every point must land in
  // floor(double(v) / double(s)).
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-60.0f, 60.0f);
  std::uniform_int_distribution<int> ki(-400, 400);
  for (float s : {0.2f, 0.1f, 0.25f, 0.3f, 0.15f, 0.23f, 0.45f, 0.69f}) {
    CloudI::Ptr c(new CloudI);
    for (int t = 0; t < 3000; ++t) {
      float v[3];
      for (float& x : v) {
        const int mode = t % 3;
        x = mode == 0 ? u(rng) : static_cast<float>(ki(rng)) * s;
        if (mode == 2) x = std::nextafter(x, (t & 1) ? 1e9f : -1e9f);
      }
      c->push_back(pt(v[0], v[1], v[2]));
    }
    // Power-of-two multiples of s are exact in float, so v / s is exactly an integer there:
    // the case where floor(v * (1 / s)) can be one too small.
    for (int m = 0; m <= 10; ++m)
      for (float sign : {1.0f, -1.0f}) {
        const float v = sign * std::ldexp(s, m);
        c->push_back(pt(v, v, v));
      }
    SparseFeatureGrid g = gridOf(c, s);
    std::set<std::tuple<int, int, int>> expect;
    for (const auto& p : c->points)
      expect.insert({static_cast<int>(std::floor(double(p.x) / double(s))),
                     static_cast<int>(std::floor(double(p.y) / double(s))),
                     static_cast<int>(std::floor(double(p.z) / double(s)))});
    std::set<std::tuple<int, int, int>> got;
    for (const CellCoord& cc : g.coords()) got.insert({cc.x, cc.y, cc.z});
    EXPECT_EQ(got, expect) << "cell size " << s;
  }
}

TEST(VoxelFeatureEstimation, CellsAreSortedLexicographically) {
  CloudI::Ptr c(new CloudI);
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-5.0f, 5.0f);
  for (int t = 0; t < 2000; ++t) c->push_back(pt(u(rng), u(rng), u(rng)));
  SparseFeatureGrid g = gridOf(c);
  for (std::size_t r = 1; r < g.size(); ++r) {
    const CellCoord& a = g.coord(r - 1);
    const CellCoord& b = g.coord(r);
    EXPECT_LT(std::make_tuple(a.x, a.y, a.z), std::make_tuple(b.x, b.y, b.z));
  }
}

TEST(VoxelFeatureEstimation, FarFromOriginEqualsNearOrigin) {
  // The same cell content shifted by exactly 1000 m (4000 cells of 0.25 m): centring per cell
  // must keep the features (no cancellation).
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> q(1, 15);
  CloudI::Ptr near(new CloudI), far(new CloudI);
  for (int t = 0; t < 50; ++t) {
    const float x = q(rng) / 64.0f, y = q(rng) / 64.0f, z = q(rng) / 256.0f;
    const float i = q(rng) * 16.0f;
    near->push_back(pt(x, y, z, i));
    far->push_back(pt(1000.0f + x, -1000.0f + y, 1000.0f + z, i));
  }
  SparseFeatureGrid gn = gridOf(near, 0.25f), gf = gridOf(far, 0.25f);
  ASSERT_EQ(gn.size(), 1u);
  ASSERT_EQ(gf.size(), 1u);
  EXPECT_EQ(gf.coord(0), (CellCoord{4000, -4000, 4000}));
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(gn.row(0)[k], gf.row(0)[k], 1e-5) << k;
}

TEST(VoxelFeatureEstimation, SetIndicesRestrictsTheInput) {
  CloudI::Ptr c = cloudOf({pt(0.1f, 0.1f, 0.1f, 1.0f), pt(0.15f, 0.1f, 0.1f, 3.0f),
                           pt(1.1f, 0.1f, 0.1f, 5.0f), pt(2.1f, 0.1f, 0.1f, 7.0f)});
  VoxelFeatureEstimation<pcl::PointXYZI> vfe;
  vfe.setInputCloud(c);
  pcl::IndicesPtr idx(new pcl::Indices{1, 3});
  vfe.setIndices(idx);
  SparseFeatureGrid g;
  vfe.computeFeatureGrid(g);
  ASSERT_EQ(g.size(), 2u);
  EXPECT_FLOAT_EQ(cellRow(g, {0, 0, 0})[1], 3.0f);  // only point 1 of that cell
  EXPECT_FLOAT_EQ(cellRow(g, {10, 0, 0})[1], 7.0f);
  EXPECT_FALSE(g.contains({5, 0, 0}));
  EXPECT_EQ(vfe.getLastStats().input_points, 2u);
  CloudI out;
  vfe.filter(out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_FLOAT_EQ(out[0].x, 0.15f);
  EXPECT_FLOAT_EQ(out[0].intensity, 3.0f);
}

TEST(VoxelFeatureEstimation, YawEqualsRotatingTheCloudFirst) {
  CloudI::Ptr c(new CloudI);
  std::mt19937 rng(21);
  std::uniform_real_distribution<float> u(-20.0f, 20.0f), h(-2.0f, 1.0f), r(0.0f, 1.0f);
  for (int t = 0; t < 5000; ++t) c->push_back(pt(u(rng), u(rng), h(rng), r(rng)));
  for (float yaw : {0.3f, -1.2f, 3.0f}) {
    CloudI::Ptr rotated(new CloudI);
    const Eigen::Affine3f tf(Eigen::AngleAxisf(yaw, Eigen::Vector3f::UnitZ()));
    pcl::transformPointCloud(*c, *rotated, tf);
    VoxelFeatureEstimation<pcl::PointXYZI> vfe;
    vfe.setYaw(yaw);
    vfe.setInputCloud(c);
    SparseFeatureGrid a;
    vfe.computeFeatureGrid(a);
    SparseFeatureGrid b = gridOf(rotated);
    ASSERT_EQ(a.size(), b.size()) << yaw;
    for (std::size_t row = 0; row < a.size(); ++row) {
      ASSERT_EQ(a.coord(row), b.coord(row));
      for (int k = 0; k < 6; ++k) EXPECT_NEAR(a.row(row)[k], b.row(row)[k], 1e-4);
    }
  }
}

TEST(VoxelFeatureEstimation, YawSignIsCounterClockwise) {
  // (1.1, 0.05, 0.05) turned by +90 degrees lands at (-0.05, 1.1, 0.05): cell (-1, 5, 0).
  VoxelFeatureEstimation<pcl::PointXYZI> vfe;
  vfe.setYaw(static_cast<float>(M_PI / 2));
  vfe.setInputCloud(cloudOf({pt(1.1f, 0.05f, 0.05f)}));
  SparseFeatureGrid g;
  vfe.computeFeatureGrid(g);
  ASSERT_EQ(g.size(), 1u);
  EXPECT_EQ(g.coord(0), (CellCoord{-1, 5, 0}));
}

TEST(VoxelFeatureEstimation, CropBoxIsRespectedInTheSensorFrame) {
  CloudI::Ptr c = cloudOf({pt(2.0f, 0.0f, 0.0f), pt(1.0f, -1.0f, -1.0f) /* on a corner */,
                           pt(3.0f, 1.0f, 1.0f) /* on the other corner */, pt(3.01f, 0.0f, 0.0f),
                           pt(0.99f, 0.0f, 0.0f), pt(2.0f, 1.5f, 0.0f), pt(2.0f, 0.0f, -1.01f)});
  VoxelFeatureEstimation<pcl::PointXYZI> vfe;
  vfe.setCropBox(Eigen::Vector3f(1, -1, -1), Eigen::Vector3f(3, 1, 1));
  vfe.setYaw(static_cast<float>(M_PI / 2));  // crop happens before the rotation
  vfe.setInputCloud(c);
  SparseFeatureGrid g;
  vfe.computeFeatureGrid(g);
  EXPECT_EQ(vfe.getLastStats().cropped_points, 4u);
  EXPECT_EQ(vfe.getLastStats().used_points, 3u);
  ASSERT_EQ(g.size(), 3u);
  // (2, 0, 0) -> (~0, 2, 0) after the rotation: cell (-1 or 0, 9 or 10, 0) (float rounding).
  bool found = false;
  for (const CellCoord& cc : g.coords())
    found |= ((cc.y == 9 || cc.y == 10) && cc.z == 0 && (cc.x == -1 || cc.x == 0));
  EXPECT_TRUE(found);
  // Disabling the crop keeps everything.
  vfe.setCropEnabled(false);
  vfe.computeFeatureGrid(g);
  EXPECT_EQ(vfe.getLastStats().used_points, 7u);
}

TEST(VoxelFeatureEstimation, FilterYieldsCellCentroids) {
  CloudI::Ptr c = cloudOf({pt(0.02f, 0.04f, 0.06f, 1.0f), pt(0.08f, 0.1f, 0.12f, 3.0f),
                           pt(-0.1f, 0.1f, 0.1f, 4.0f), pt(1.0f, 1.0f, 1.0f, 6.0f)});
  VoxelFeatureEstimation<pcl::PointXYZI> vfe;
  vfe.setInputCloud(c);
  CloudI out;
  vfe.filter(out);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out.width, 3u);
  EXPECT_EQ(out.height, 1u);
  EXPECT_TRUE(out.is_dense);
  // Lexicographic cell order: (-1,0,0), (0,0,0), (5,5,5).
  EXPECT_FLOAT_EQ(out[0].x, -0.1f);
  EXPECT_FLOAT_EQ(out[0].intensity, 4.0f);
  EXPECT_FLOAT_EQ(out[1].x, 0.05f);
  EXPECT_FLOAT_EQ(out[1].y, 0.07f);
  EXPECT_FLOAT_EQ(out[1].z, 0.09f);
  EXPECT_FLOAT_EQ(out[1].intensity, 2.0f);
  EXPECT_FLOAT_EQ(out[2].x, 1.0f);
  // In-place filtering works like every pcl::Filter.
  vfe.filter(*c);
  EXPECT_EQ(c->size(), 3u);
}

TEST(VoxelFeatureEstimation, FilterMatchesReferenceCentroidsAndVoxelGridCellCount) {
  CloudI::Ptr c(new CloudI);
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> u(-10.0f, 10.0f);
  for (int t = 0; t < 20000; ++t) c->push_back(pt(u(rng), u(rng), u(rng) * 0.2f, 1.0f));
  VoxelFeatureEstimation<pcl::PointXYZI> vfe;
  vfe.setInputCloud(c);
  CloudI out;
  vfe.filter(out);
  const auto ref = vote3deep_test::referenceFeatures(*c, vote3deep_test::RefOptions());
  ASSERT_EQ(out.size(), ref.size());
  for (std::size_t r = 0; r < ref.size(); ++r) {
    EXPECT_NEAR(out[r].x, ref[r].centroid[0], 1e-5);
    EXPECT_NEAR(out[r].y, ref[r].centroid[1], 1e-5);
    EXPECT_NEAR(out[r].z, ref[r].centroid[2], 1e-5);
  }
}

TEST(VoxelFeatureEstimation, NonFinitePointsAreSkipped) {
  CloudI::Ptr c = cloudOf({pt(0.1f, 0.1f, 0.1f), pt(std::numeric_limits<float>::quiet_NaN(), 0, 0),
                           pt(0, std::numeric_limits<float>::infinity(), 0)});
  c->is_dense = false;
  VoxelFeatureEstimation<pcl::PointXYZI> vfe;
  vfe.setInputCloud(c);
  SparseFeatureGrid g;
  vfe.computeFeatureGrid(g);
  EXPECT_EQ(g.size(), 1u);
  EXPECT_EQ(vfe.getLastStats().nonfinite_points, 2u);
  // A cloud that wrongly claims to be dense still never produces a bad cell.
  c->is_dense = true;
  vfe.computeFeatureGrid(g);
  EXPECT_EQ(g.size(), 1u);
  EXPECT_EQ(vfe.getLastStats().out_of_range_points, 2u);
}

TEST(VoxelFeatureEstimation, OutOfRangeCoordinatesAreDropped) {
  VoxelFeatureEstimation<pcl::PointXYZI> vfe;
  vfe.setCellSize(0.001f);  // 1e6 m / 1 mm is beyond 2^20 cells
  vfe.setInputCloud(cloudOf({pt(0.0005f, 0, 0), pt(1.0e4f, 0, 0), pt(-1.0e4f, 0, 0)}));
  SparseFeatureGrid g;
  vfe.computeFeatureGrid(g);
  EXPECT_EQ(g.size(), 1u);
  EXPECT_EQ(vfe.getLastStats().out_of_range_points, 2u);
}

TEST(VoxelFeatureEstimation, PointXYZGivesZeroReflectanceAndSameShape) {
  CloudI::Ptr ci(new CloudI);
  std::mt19937 rng(13);
  for (int t = 0; t < 10; ++t) addUniformInCell(*ci, rng, 1 + t % 6, t, -t, t % 3, 0.2f);
  pcl::PointCloud<pcl::PointXYZ>::Ptr cx(new pcl::PointCloud<pcl::PointXYZ>);
  for (const auto& p : ci->points) cx->push_back(pcl::PointXYZ(p.x, p.y, p.z));
  VoxelFeatureEstimation<pcl::PointXYZ> vx;
  vx.setInputCloud(cx);
  SparseFeatureGrid gx;
  vx.computeFeatureGrid(gx);
  SparseFeatureGrid gi = gridOf(ci);
  ASSERT_EQ(gx.size(), gi.size());
  bool some_intensity = false;
  for (std::size_t r = 0; r < gx.size(); ++r) {
    EXPECT_EQ(gx.coord(r), gi.coord(r));
    EXPECT_EQ(gx.row(r)[1], 0.0f);
    EXPECT_EQ(gx.row(r)[2], 0.0f);
    some_intensity |= gi.row(r)[1] != 0.0f;
    for (int k : {0, 3, 4, 5}) EXPECT_FLOAT_EQ(gx.row(r)[k], gi.row(r)[k]);
  }
  EXPECT_TRUE(some_intensity);
  pcl::PointCloud<pcl::PointXYZ> out;
  vx.filter(out);
  EXPECT_EQ(out.size(), gx.size());
}

void expectGridMatchesReference(const SparseFeatureGrid& g,
                                const std::vector<vote3deep_test::RefCell>& ref) {
  ASSERT_EQ(g.size(), ref.size());
  for (std::size_t r = 0; r < ref.size(); ++r) {
    ASSERT_EQ(g.coord(r), (CellCoord{ref[r].coord[0], ref[r].coord[1], ref[r].coord[2]}));
    for (int k = 0; k < 6; ++k) EXPECT_NEAR(g.row(r)[k], ref[r].f[k], 1e-4) << r << " " << k;
  }
}

TEST(VoxelFeatureEstimation, WideExtentsUseMoreRadixPassesAndTheFallbackSort) {
  std::mt19937 rng(29);
  // 0.05 m cells over +-200 m: 13 bits per axis, 3 radix passes.  Then 1 mm cells over the
  // whole +-2^20 cell range: 63 key bits leave no room for the point index -> comparison sort.
  for (float s : {0.05f, 0.001f}) {
    const float ext = s == 0.05f ? 200.0f : 1048.0f;
    std::uniform_real_distribution<float> u(-ext, ext), refl(0.0f, 1.0f);
    CloudI::Ptr c(new CloudI);
    for (int t = 0; t < 3000; ++t) {
      const pcl::PointXYZI p = pt(u(rng), u(rng), u(rng), refl(rng));
      c->push_back(p);
      if (t % 3 == 0) c->push_back(pt(p.x + 0.3f * s, p.y, p.z + 0.2f * s, 1.0f));
    }
    for (float sx : {-ext, ext})
      for (float sz : {-ext, ext}) c->push_back(pt(sx, -sx, sz));
    vote3deep_test::RefOptions o;
    o.cell = s;
    SparseFeatureGrid g = gridOf(c, s);
    expectGridMatchesReference(g, vote3deep_test::referenceFeatures(*c, o));
  }
}

TEST(VoxelFeatureEstimation, RandomCloudsMatchTheReference) {
  std::mt19937 rng(17);
  for (int trial = 0; trial < 5; ++trial) {
    CloudI::Ptr c(new CloudI);
    // Clusters of 1..12 points in random cells plus background noise: every cell size class.
    std::uniform_int_distribution<int> cell(-30, 30), cnt(1, 12);
    for (int k = 0; k < 300; ++k)
      addUniformInCell(*c, rng, cnt(rng), cell(rng), cell(rng), cell(rng) / 6, 0.2f);
    vote3deep_test::RefOptions o;
    o.yaw = trial == 0 ? 0.0f : 0.37f * trial;
    VoxelFeatureEstimation<pcl::PointXYZI> vfe;
    vfe.setYaw(o.yaw);
    vfe.setInputCloud(c);
    SparseFeatureGrid g;
    vfe.computeFeatureGrid(g);
    const auto ref = vote3deep_test::referenceFeatures(*c, o);
    ASSERT_EQ(g.size(), ref.size());
    for (std::size_t r = 0; r < ref.size(); ++r) {
      ASSERT_EQ(g.coord(r), (CellCoord{ref[r].coord[0], ref[r].coord[1], ref[r].coord[2]}));
      for (int k = 0; k < 6; ++k) EXPECT_NEAR(g.row(r)[k], ref[r].f[k], 1e-4) << r << " " << k;
    }
  }
}

TEST(VoxelFeatureEstimation, FeatureCloudMatchesGrid) {
  CloudI::Ptr c(new CloudI);
  std::mt19937 rng(19);
  for (int t = 0; t < 40; ++t) addUniformInCell(*c, rng, 1 + t % 5, t % 7 - 3, t / 7 - 3, 0, 0.2f);
  VoxelFeatureEstimation<pcl::PointXYZI> vfe;
  vfe.setInputCloud(c);
  SparseFeatureGrid g;
  vfe.computeFeatureGrid(g);
  pcl::PointCloud<pcl_vote3deep::VoxelFeature> centres, centroids;
  vfe.computeFeatureCloud(centres);
  vfe.computeFeatureCloud(centroids, pcl_vote3deep::VoxelFeatureLocation::Centroid);
  CloudI filtered;
  vfe.filter(filtered);
  ASSERT_EQ(centres.size(), g.size());
  ASSERT_EQ(centroids.size(), g.size());
  for (std::size_t r = 0; r < g.size(); ++r) {
    const auto& v = centres[r];
    EXPECT_FLOAT_EQ(v.x, (g.coord(r).x + 0.5f) * 0.2f);
    EXPECT_FLOAT_EQ(v.y, (g.coord(r).y + 0.5f) * 0.2f);
    EXPECT_FLOAT_EQ(v.z, (g.coord(r).z + 0.5f) * 0.2f);
    const float f[6] = {v.occupancy, v.intensity_mean, v.intensity_variance,
                        v.c_linear,  v.c_planar,       v.c_scatter};
    for (int k = 0; k < 6; ++k) EXPECT_EQ(f[k], g.row(r)[k]);
    EXPECT_FLOAT_EQ(centroids[r].x, filtered[r].x);
    EXPECT_FLOAT_EQ(centroids[r].y, filtered[r].y);
    EXPECT_FLOAT_EQ(centroids[r].z, filtered[r].z);
    EXPECT_EQ(centroids[r].c_scatter, v.c_scatter);
  }
}

TEST(VoxelFeatureEstimation, ReusedEstimatorGivesIdenticalResults) {
  CloudI::Ptr a(new CloudI), b(new CloudI);
  std::mt19937 rng(23);
  for (int t = 0; t < 30; ++t) addUniformInCell(*a, rng, 4, t, 0, 0, 0.2f);
  for (int t = 0; t < 5; ++t) addUniformInCell(*b, rng, 3, 0, t, 0, 0.2f);
  VoxelFeatureEstimation<pcl::PointXYZI> vfe;
  SparseFeatureGrid g1, g2, g3;
  vfe.setInputCloud(a);
  vfe.computeFeatureGrid(g1);
  vfe.setInputCloud(b);
  vfe.computeFeatureGrid(g2);
  vfe.setInputCloud(a);
  vfe.computeFeatureGrid(g3);
  EXPECT_EQ(g2.size(), 5u);
  ASSERT_EQ(g1.size(), g3.size());
  for (std::size_t r = 0; r < g1.size(); ++r)
    for (int k = 0; k < 6; ++k) EXPECT_EQ(g1.row(r)[k], g3.row(r)[k]);
}

}  // namespace
