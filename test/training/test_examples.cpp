// Class boxes and training crops: the crop's grid is the full frame's grid (same yaw) restricted
// to the receptive field of the centre cell, so a crop scores exactly like the detector's cell;
// random negatives avoid DontCare regions.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "pcl_vote3deep/features/voxel_feature_estimation.h"
#include "pcl_vote3deep/kitti/frame_source.h"
#include "pcl_vote3deep/kitti/kitti_box.h"
#include "pcl_vote3deep/training/class_box.h"
#include "pcl_vote3deep/training/crop_extractor.h"
#include "pcl_vote3deep/training/dont_care_regions.h"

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

// DontCare regions: no negative is taken where KITTI's annotators labelled nothing.
TEST(DontCareRegions, BoxesMostlyInsideARegionAreInIt) {
  const KittiCalibration calib =
      KittiCalibration::load(std::string(VOTE3DEEP_DATA_DIR) + "/kitti_sample/calib/000000.txt");
  KittiObject dc;
  dc.type = "dontcare";  // KITTI writes "DontCare"; the type is compared case-insensitively
  KittiObject car;
  car.type = "Car";
  EXPECT_TRUE(dc.isDontCare());
  EXPECT_FALSE(car.isDontCare());
  dc.bbox = Eigen::Vector4f(100, 150, 300, 200);
  EXPECT_EQ(dontCareRegions({car, dc, car}).size(), 1u);

  const OrientedBox box =
      OrientedBox::fromCenter(Eigen::Vector3f(30, 0, -0.9f), 3.9f, 1.6f, 1.5f, 0.3f);
  const auto p = calib.projectBoxToImage(labelFromSensorBox(box, "Car", calib));
  ASSERT_TRUE(p.has_value());
  const ImageBox image{(*p)[0], (*p)[1], (*p)[2], (*p)[3]};
  const double w = image.right - image.left;
  EXPECT_FALSE(inDontCareRegion(box, calib, {}));
  // A region holding the whole box, then regions holding 60 % and 40 % of its width.
  EXPECT_TRUE(inDontCareRegion(
      box, calib, {ImageBox{image.left - 5, image.top - 5, image.right + 5, image.bottom + 5}}));
  const auto part = [&](double share) {
    return ImageBox{image.left - 5, 0, image.left + share * w, 375};
  };
  EXPECT_TRUE(inDontCareRegion(box, calib, {part(0.6)}));
  EXPECT_FALSE(inDontCareRegion(box, calib, {part(0.4)}));
  EXPECT_TRUE(inDontCareRegion(box, calib, {part(0.4)}, 0.3));
  EXPECT_FALSE(inDontCareRegion(box, calib, {ImageBox{0, 0, 50, 50}}));
  // Behind the camera a box projects nowhere: in no region.
  const OrientedBox behind =
      OrientedBox::fromCenter(Eigen::Vector3f(-30, 0, -0.9f), 3.9f, 1.6f, 1.5f, 0.3f);
  EXPECT_FALSE(inDontCareRegion(behind, calib, {ImageBox{0, 0, 1242, 375}}));
}

TEST(DontCareRegions, RandomNegativesAvoidThem) {
  const std::string dir = std::string(VOTE3DEEP_DATA_DIR) + "/kitti_sample";
  FrameSource src(dir);
  const std::string id = src.ids().front();
  pcl::PointCloud<pcl::PointXYZI>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZI>);
  src.loadCloud(id, *cloud);
  TrainingFrame frame;
  frame.calibration = KittiCalibration::load(dir + "/calib/" + id + ".txt");
  const auto view = cameraViewCloud(*cloud, frame.calibration);
  const ObjectBox car{3.9f, 1.6f, 1.5f};
  const CropExtractor ex(0.2f, KernelSize{25, 11, 11}, OrientationBins(2), car);
  const auto boxOf = [&](const TrainingExample& e) {
    return OrientedBox::fromCenter(e.centre, car.length, car.width, car.height, e.heading);
  };
  ASSERT_EQ(ex.randomNegatives(*view, frame, 0, 40, 7).size(), 40u);
  // The left half of the image is a DontCare region: every negative lies mostly outside it.
  frame.dont_care = {ImageBox{0, 0, 621, 375}};
  const auto neg = ex.randomNegatives(*view, frame, 0, 40, 7);
  EXPECT_EQ(neg.size(), 40u);
  for (const TrainingExample& e : neg)
    EXPECT_FALSE(inDontCareRegion(boxOf(e), frame.calibration, frame.dont_care));
  // The whole image: no negative at all.
  frame.dont_care = {ImageBox{0, 0, 1242, 375}};
  EXPECT_TRUE(ex.randomNegatives(*view, frame, 0, 40, 7).empty());
}
