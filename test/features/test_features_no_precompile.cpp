// VoxelFeatureEstimation on point types the library does not instantiate, through
// PCL_NO_PRECOMPILE (the header then includes the implementation), like PCL's own filters.
#define PCL_NO_PRECOMPILE
#include <gtest/gtest.h>
#include <pcl/point_types.h>
#include <pcl/register_point_struct.h>

#include "pcl_vote3deep/features/voxel_feature_estimation.h"

/// A Velodyne-driver-like point with a ring field, unknown to the library.
struct EIGEN_ALIGN16 RingPoint {
  PCL_ADD_POINT4D;
  float intensity;
  std::uint16_t ring;
  PCL_MAKE_ALIGNED_OPERATOR_NEW
};
POINT_CLOUD_REGISTER_POINT_STRUCT(RingPoint,
                                  (float, x, x)(float, y, y)(float, z, z)(float, intensity,
                                                                          intensity)(std::uint16_t,
                                                                                     ring, ring))

namespace {

TEST(VoxelFeatureNoPrecompile, CustomPointTypeWithIntensity) {
  pcl::PointCloud<RingPoint>::Ptr c(new pcl::PointCloud<RingPoint>);
  const float xs[3] = {0.02f, 0.1f, 0.18f};
  for (int t = 0; t < 3; ++t) {
    RingPoint p;
    p.x = xs[t];
    p.y = 0.1f;
    p.z = 0.1f;
    p.intensity = static_cast<float>(t);
    p.ring = static_cast<std::uint16_t>(t + 7);
    c->push_back(p);
  }
  pcl_vote3deep::VoxelFeatureEstimation<RingPoint> vfe;
  vfe.setInputCloud(c);
  pcl_vote3deep::SparseFeatureGrid g;
  vfe.computeFeatureGrid(g);
  ASSERT_EQ(g.size(), 1u);
  EXPECT_FLOAT_EQ(g.row(0)[1], 1.0f);
  EXPECT_NEAR(g.row(0)[2], 2.0f / 3.0f, 1e-6);
  EXPECT_NEAR(g.row(0)[3], 1.0f, 1e-6);  // three points on a line
  pcl::PointCloud<RingPoint> out;
  vfe.filter(out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_FLOAT_EQ(out[0].x, 0.1f);
  EXPECT_EQ(out[0].ring, 7);  // other fields come from the cell's first point
}

TEST(VoxelFeatureNoPrecompile, PointXYZRGBAHasNoReflectance) {
  pcl::PointCloud<pcl::PointXYZRGBA>::Ptr c(new pcl::PointCloud<pcl::PointXYZRGBA>);
  pcl::PointXYZRGBA p;
  p.x = 1.0f;
  p.y = 2.0f;
  p.z = 3.0f;
  p.r = 200;
  c->push_back(p);
  pcl_vote3deep::VoxelFeatureEstimation<pcl::PointXYZRGBA> vfe;
  vfe.setInputCloud(c);
  pcl_vote3deep::SparseFeatureGrid g;
  vfe.computeFeatureGrid(g);
  ASSERT_EQ(g.size(), 1u);
  EXPECT_EQ(g.row(0)[1], 0.0f);
}

}  // namespace
