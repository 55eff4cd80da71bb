// VoxelFeatureEstimation on the real KITTI sample frames against the brute-force reference
// (cell count, cell order and every feature within 1e-4), plus the invariants of the features.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "common/reference_features_test_support.h"
#include "pcl_vote3deep/features/voxel_feature_estimation.h"
#include "pcl_vote3deep/io/point_cloud_io.h"

namespace {

using pcl_vote3deep::CellCoord;
using pcl_vote3deep::SparseFeatureGrid;
using CloudI = pcl::PointCloud<pcl::PointXYZI>;

std::vector<std::string> sampleFrames() {
  std::vector<std::string> files;
  const std::filesystem::path dir =
      std::filesystem::path(VOTE3DEEP_DATA_DIR) / "kitti_sample" / "velodyne";
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".bin") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

void expectMatchesReference(const SparseFeatureGrid& g,
                            const std::vector<vote3deep_test::RefCell>& ref,
                            const std::string& what) {
  ASSERT_EQ(g.size(), ref.size()) << what;
  int bad = 0;
  for (std::size_t r = 0; r < ref.size() && bad < 10; ++r) {
    const CellCoord c{ref[r].coord[0], ref[r].coord[1], ref[r].coord[2]};
    if (g.coord(r) != c) {
      ADD_FAILURE() << what << ": row " << r << " has another cell";
      ++bad;
      continue;
    }
    for (int k = 0; k < 6; ++k)
      if (!(std::abs(g.row(r)[k] - ref[r].f[k]) <= 1e-4)) {
        ADD_FAILURE() << what << ": cell (" << c.x << ", " << c.y << ", " << c.z
                      << ") n=" << ref[r].n << " feature " << k << ": " << g.row(r)[k] << " vs "
                      << ref[r].f[k];
        ++bad;
      }
  }
}

TEST(VoxelFeatureRealFrames, EveryFrameMatchesBruteForce) {
  const auto files = sampleFrames();
  ASSERT_EQ(files.size(), 8u);
  for (const std::string& f : files) {
    CloudI::Ptr cloud(new CloudI);
    pcl_vote3deep::loadPointCloud(f, *cloud);
    ASSERT_GT(cloud->size(), 10000u) << f;
    pcl_vote3deep::VoxelFeatureEstimation<pcl::PointXYZI> vfe;
    vfe.setInputCloud(cloud);
    SparseFeatureGrid g;
    vfe.computeFeatureGrid(g);
    expectMatchesReference(g, vote3deep_test::referenceFeatures(*cloud, {}), f);
    EXPECT_EQ(vfe.getLastStats().used_points, cloud->size());
    EXPECT_EQ(vfe.getLastStats().occupied_cells, g.size());
    // Invariants: occupancy 1, variance >= 0, shape factors in [0, 1] summing to 1 or all 0.
    std::size_t shaped = 0;
    for (std::size_t r = 0; r < g.size(); ++r) {
      const float* v = g.row(r);
      EXPECT_EQ(v[0], 1.0f);
      EXPECT_GE(v[2], 0.0f);
      const float sum = v[3] + v[4] + v[5];
      for (int k = 3; k < 6; ++k) {
        EXPECT_GE(v[k], 0.0f);
        EXPECT_LE(v[k], 1.0f);
      }
      if (sum != 0.0f) {
        EXPECT_NEAR(sum, 1.0f, 1e-5);
        ++shaped;
      }
    }
    EXPECT_GT(shaped, g.size() / 10) << f;
  }
}

TEST(VoxelFeatureRealFrames, YawCropAndOtherCellSizesMatchBruteForce) {
  const auto files = sampleFrames();
  ASSERT_FALSE(files.empty());
  CloudI::Ptr cloud(new CloudI);
  pcl_vote3deep::loadPointCloud(files.front(), *cloud);
  struct Case {
    float cell, yaw;
    bool crop;
  };
  for (const Case& cs : {Case{0.2f, 0.7f, false}, Case{0.2f, -2.5f, true}, Case{0.3f, 0.0f, true},
                         Case{0.1f, 1.0f, false}}) {
    vote3deep_test::RefOptions o;
    o.cell = cs.cell;
    o.yaw = cs.yaw;
    o.crop = cs.crop;
    const float mn[3] = {-10.0f, -20.0f, -2.5f}, mx[3] = {40.0f, 20.0f, 1.0f};
    std::copy(mn, mn + 3, o.crop_min);
    std::copy(mx, mx + 3, o.crop_max);
    pcl_vote3deep::VoxelFeatureEstimation<pcl::PointXYZI> vfe;
    vfe.setCellSize(cs.cell);
    vfe.setYaw(cs.yaw);
    if (cs.crop)
      vfe.setCropBox(Eigen::Vector3f(mn[0], mn[1], mn[2]), Eigen::Vector3f(mx[0], mx[1], mx[2]));
    vfe.setInputCloud(cloud);
    SparseFeatureGrid g;
    vfe.computeFeatureGrid(g);
    expectMatchesReference(g, vote3deep_test::referenceFeatures(*cloud, o),
                           "cell " + std::to_string(cs.cell) + " yaw " + std::to_string(cs.yaw));
    if (cs.crop) {
      EXPECT_GT(vfe.getLastStats().cropped_points, 0u);
    }
  }
}

}  // namespace
