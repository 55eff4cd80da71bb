// CameraFrustumFilter: the points a KITTI camera sees, checked point by point against the
// calibration's own projection on a real frame; a pcl::FilterIndices in every respect (indices
// in, negative, removed indices, cloud output); invalid settings refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "common/io_test_support.h"
#include "pcl_vote3deep/io/point_cloud_io.h"
#include "pcl_vote3deep/kitti/camera_frustum_filter.h"
#include "pcl_vote3deep/kitti/kitti_calibration.h"

using namespace pcl_vote3deep;

namespace {
using Cloud = pcl::PointCloud<pcl::PointXYZI>;

Cloud::Ptr sampleCloud() {
  auto cloud = std::make_shared<Cloud>();
  loadPointCloud(test::sampleDir() + "/velodyne/000000.bin", *cloud);
  return cloud;
}
KittiCalibration sampleCalib() {
  return KittiCalibration::load(test::sampleDir() + "/calib/000000.txt");
}
/// In view by the calibration's own functions (velodyneToRect, projectRectToImage).
bool seen(const KittiCalibration& c, const pcl::PointXYZI& p, int w, int h) {
  const Eigen::Vector3d r = c.velodyneToRect(Eigen::Vector3d(p.x, p.y, p.z));
  if (r.z() < 0.1) return false;
  const Eigen::Vector2d uv = c.projectRectToImage(r);
  return uv.x() >= 0 && uv.x() < w && uv.y() >= 0 && uv.y() < h;
}
}  // namespace

TEST(CameraFrustumFilter, KeepsExactlyThePointsThatProjectIntoTheImage) {
  const auto cloud = sampleCloud();
  const KittiCalibration calib = sampleCalib();
  CameraFrustumFilter<pcl::PointXYZI> view;
  view.setCalibration(calib);
  view.setInputCloud(cloud);
  pcl::Indices kept;
  view.filter(kept);
  ASSERT_GT(kept.size(), 10000u);
  ASSERT_LT(kept.size(), cloud->size() / 2);  // the camera sees the front quarter or so
  std::size_t k = 0, disagree = 0;
  for (std::size_t i = 0; i < cloud->size(); ++i) {
    const bool in = k < kept.size() && kept[k] == static_cast<pcl::index_t>(i);
    if (in) ++k;
    // The two computations group the same products differently: only points within rounding of
    // an image edge may differ.
    disagree += in != seen(calib, (*cloud)[i], kKittiImageWidth, kKittiImageHeight);
  }
  EXPECT_EQ(k, kept.size()) << "indices not in ascending input order";
  EXPECT_LE(disagree, 2u);
  // A smaller image sees fewer points, all of them among the full image's.
  view.setImageSize(600, 375);
  pcl::Indices left;
  view.filter(left);
  EXPECT_GT(left.size(), 1000u);
  EXPECT_LT(left.size(), kept.size());
  EXPECT_TRUE(std::includes(kept.begin(), kept.end(), left.begin(), left.end()));
}

TEST(CameraFrustumFilter, BehavesAsAFilterIndices) {
  auto cloud = sampleCloud();
  pcl::PointXYZI bad;
  bad.x = std::numeric_limits<float>::quiet_NaN(), bad.y = 0, bad.z = 0, bad.intensity = 0;
  cloud->push_back(bad);
  cloud->is_dense = false;
  CameraFrustumFilter<pcl::PointXYZI> view(true);
  view.setCalibration(sampleCalib());
  view.setInputCloud(cloud);
  pcl::Indices in;
  view.filter(in);
  const auto removed = view.getRemovedIndices();
  EXPECT_EQ(in.size() + removed->size(), cloud->size());
  EXPECT_EQ(removed->back(), static_cast<pcl::index_t>(cloud->size() - 1));  // the NaN point
  // Negative: the complement, without the non-finite point.
  view.setNegative(true);
  pcl::Indices out;
  view.filter(out);
  EXPECT_EQ(in.size() + out.size(), cloud->size() - 1);
  // Indices in: only those are considered.
  view.setNegative(false);
  auto half = std::make_shared<pcl::Indices>();
  for (std::size_t i = 0; i < cloud->size(); i += 2) half->push_back(static_cast<pcl::index_t>(i));
  view.setIndices(half);
  pcl::Indices some;
  view.filter(some);
  for (const auto i : some) EXPECT_EQ(i % 2, 0);
  EXPECT_NEAR(static_cast<double>(some.size()), in.size() / 2.0, in.size() * 0.05);
  // A cloud out, like every pcl::Filter.
  Cloud seen_points;
  view.filter(seen_points);
  EXPECT_EQ(seen_points.size(), some.size());
}

TEST(CameraFrustumFilter, RefusesInvalidSettings) {
  CameraFrustumFilter<pcl::PointXYZ> view;
  EXPECT_THROW(view.setImageSize(0, 375), std::invalid_argument);
  EXPECT_THROW(view.setImageSize(1242, -1), std::invalid_argument);
  EXPECT_THROW(view.setCamera(4), std::invalid_argument);
  EXPECT_EQ(view.getImageWidth(), kKittiImageWidth);
  EXPECT_EQ(view.getCamera(), 2);
}
