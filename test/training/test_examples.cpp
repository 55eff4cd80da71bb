// Class boxes and training crops: the crop's grid is the full frame's grid (same yaw) restricted
// to the receptive field of the centre cell, so a crop scores exactly like the detector's cell.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "pcl_vote3deep/features/voxel_feature_estimation.h"
#include "pcl_vote3deep/io/frame_source.h"
#include "pcl_vote3deep/training/class_box.h"
#include "pcl_vote3deep/training/crop_extractor.h"

using namespace pcl_vote3deep;

TEST(ClassBox, NearestRankPercentileMatchesSorting) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> u(1.0f, 5.0f);
  for (int n : {1, 7, 20, 101}) {
    std::vector<OrientedBox> boxes(static_cast<std::size_t>(n));
    std::vector<float> l, w, h;
    for (auto& b : boxes) {
      b.length = u(rng);
      b.width = u(rng);
      b.height = u(rng);
      l.push_back(b.length);
      w.push_back(b.width);
      h.push_back(b.height);
    }
    std::sort(l.begin(), l.end());
    std::sort(w.begin(), w.end());
    std::sort(h.begin(), h.end());
    const std::size_t rank = static_cast<std::size_t>(std::ceil(0.95 * n));
    const ObjectBox b = percentileClassBox(boxes, 95.0);
    EXPECT_EQ(b.length, l[rank - 1]);
    EXPECT_EQ(b.width, w[rank - 1]);
    EXPECT_EQ(b.height, h[rank - 1]);
  }
  EXPECT_THROW(percentileClassBox({}, 95.0), std::invalid_argument);
}

TEST(CropExtractor, CropGridIsTheFrameGridInTheWindow) {
  FrameSource src(std::string(VOTE3DEEP_DATA_DIR) + "/kitti_sample");
  pcl::PointCloud<pcl::PointXYZI>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZI>);
  src.loadCloud(src.ids().front(), *cloud);
  const KernelSize rf{25, 11, 11};
  const OrientationBins bins(4);
  CropExtractor ex(0.2f, rf, bins, ObjectBox{4.5f, 1.9f, 1.7f});
  std::mt19937 rng(3);
  std::uniform_int_distribution<std::size_t> pick(0, cloud->size() - 1);
  for (int t = 0; t < 6; ++t) {
    const auto& p = (*cloud)[pick(rng)];
    const int k = t % bins.count();
    const TrainingExample e =
        ex.cut(*cloud, Eigen::Vector3f(p.x, p.y, p.z), static_cast<float>(bins.heading(k)), -1,
               ExampleSource::kRandomNegative, 0);
    CellCoord centre;
    const SparseFeatureGrid crop = ex.features(e, 0, centre);
    // Reference: the whole cloud at the bin's yaw, cells in the window of the centre cell.
    VoxelFeatureEstimation<pcl::PointXYZI> vfe;
    vfe.setInputCloud(cloud);
    vfe.setYaw(static_cast<float>(bins.gridYaw(k)));
    SparseFeatureGrid full;
    vfe.computeFeatureGrid(full);
    EXPECT_EQ(full.cellOf(e.centre), centre);
    std::size_t expected = 0;
    for (std::size_t r = 0; r < full.size(); ++r) {
      const CellCoord& c = full.coord(r);
      if (std::abs(c.x - centre.x) > rf.x / 2 || std::abs(c.y - centre.y) > rf.y / 2 ||
          std::abs(c.z - centre.z) > rf.z / 2)
        continue;
      ++expected;
      const auto row = crop.find(c);
      ASSERT_GE(row, 0) << "cell missing from the crop";
      for (int ch = 0; ch < 6; ++ch)
        EXPECT_NEAR(crop.row(static_cast<std::size_t>(row))[ch], full.row(r)[ch], 1e-5f);
    }
    EXPECT_EQ(crop.size(), expected);
    EXPECT_GT(expected, 0u);
  }
}

TEST(CropExtractor, PositivesAugmentWithinACellAndABin) {
  const OrientationBins bins(4);
  CropExtractor ex(0.2f, KernelSize{25, 11, 11}, bins, ObjectBox{4.5f, 1.9f, 1.7f});
  pcl::PointCloud<pcl::PointXYZI> cloud;
  for (int i = 0; i < 200; ++i) cloud.push_back(pcl::PointXYZI(0.02f * i - 2.0f, 0.3f, 0.1f, 0.5f));
  TrainingExample e =
      ex.cut(cloud, Eigen::Vector3f(0.05f, 0.05f, 0.05f), 0.3f, 1, ExampleSource::kPositive, 0);
  EXPECT_EQ(e.points.size(), 4u * cloud.size());
  std::set<std::pair<int, int>> distinct;
  for (std::uint64_t s = 0; s < 40; ++s) {
    CellCoord c;
    const SparseFeatureGrid g = ex.features(e, s, c);
    EXPECT_LE(std::fabs(g.yaw() + 0.3f), 0.5f * bins.width() + 1e-6);
    // The jittered centre stays within half a cell of the original, hence in a neighbouring cell.
    const CellCoord c0 = g.cellOf(e.centre);
    EXPECT_LE(std::abs(c.x - c0.x), 1);
    EXPECT_LE(std::abs(c.y - c0.y), 1);
    EXPECT_LE(std::abs(c.z - c0.z), 1);
    distinct.insert({static_cast<int>(g.yaw() * 1e4f), c.x});
  }
  EXPECT_GT(distinct.size(), 30u);  // fresh augmentation per seed
}
