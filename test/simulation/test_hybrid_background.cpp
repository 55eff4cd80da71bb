// Tests of the real-background pieces of hybrid frames: RANSAC ground plane, recovery of the
// laser pattern (rings, azimuth step, no-return rays) and the free-space test.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "pcl_vote3deep/io/point_cloud_io.h"
#include "pcl_vote3deep/simulation/background_free_space.h"
#include "pcl_vote3deep/simulation/background_ground_plane.h"
#include "pcl_vote3deep/simulation/background_ray_pattern.h"
#include "pcl_vote3deep/simulation/sim_random.h"

using namespace pcl_vote3deep;

namespace {

const std::string kSample = std::string(VOTE3DEEP_DATA_DIR) + "/kitti_sample";
constexpr float kDeg = static_cast<float>(M_PI) / 180.0f;

pcl::PointCloud<pcl::PointXYZI> loadSample(const std::string& id) {
  pcl::PointCloud<pcl::PointXYZI> cloud;
  loadVelodyneBin(kSample + "/velodyne/" + id + ".bin", cloud);
  return cloud;
}

/// An ordered synthetic scan like KITTI's files: `rings` lasers one after the other, each a full
/// turn of `steps` firings starting at azimuth 0, hitting a ground plane z = ground_z (or a
/// cylinder wall of radius 30 m for rays above the horizon).  Firings with dropped[ring][step]
/// produce no point.
pcl::PointCloud<pcl::PointXYZI> syntheticScan(int rings, int steps, float ground_z,
                                              const std::set<std::pair<int, int>>& dropped,
                                              std::vector<Eigen::Vector3f>* dropped_dirs) {
  pcl::PointCloud<pcl::PointXYZI> cloud;
  for (int r = 0; r < rings; ++r) {
    const float el = (1.0f - 20.0f * r / (rings - 1)) * kDeg;  // +1 .. -19 deg
    for (int s = 0; s < steps; ++s) {
      float az = 2.0f * static_cast<float>(M_PI) * s / steps;
      if (az > static_cast<float>(M_PI)) az -= 2.0f * static_cast<float>(M_PI);
      const Eigen::Vector3f d = BackgroundRayPattern::direction(el, az);
      if (dropped.count({r, s})) {
        if (dropped_dirs) dropped_dirs->push_back(d);
        continue;
      }
      float t = d.z() < -0.01f ? ground_z / d.z() : 30.0f / std::cos(el);
      if (t > 30.0f / std::cos(el)) t = 30.0f / std::cos(el);
      pcl::PointXYZI p;
      p.x = d.x() * t;
      p.y = d.y() * t;
      p.z = d.z() * t;
      p.intensity = 0.2f;
      cloud.push_back(p);
    }
  }
  return cloud;
}

}  // namespace

TEST(BackgroundGroundPlane, RecoversATiltedPlaneAmongClutter) {
  SimRandom rng(1);
  pcl::PointCloud<pcl::PointXYZI> cloud;
  // Ground z = -1.6 + 0.02 x - 0.01 y with 3 cm noise, plus walls and poles.
  for (int i = 0; i < 5000; ++i) {
    const float x = static_cast<float>(rng.uniform(-30, 30)),
                y = static_cast<float>(rng.uniform(-30, 30));
    pcl::PointXYZI p;
    p.x = x;
    p.y = y;
    p.z = -1.6f + 0.02f * x - 0.01f * y + static_cast<float>(rng.normal(0, 0.03));
    cloud.push_back(p);
  }
  for (int i = 0; i < 3000; ++i) {
    pcl::PointXYZI p;
    p.x = static_cast<float>(rng.uniform(-30, 30));
    p.y = 12.0f;
    p.z = static_cast<float>(rng.uniform(-1.6, 4));
    cloud.push_back(p);
  }
  BackgroundGroundPlane ground;
  ASSERT_TRUE(ground.compute(cloud));
  const GroundPlane& g = ground.plane();
  EXPECT_GT(g.normal.z(), 0.99f);
  EXPECT_NEAR(g.heightAt(0, 0), -1.6f, 0.03f);
  EXPECT_NEAR(g.heightAt(20, 0), -1.6f + 0.4f, 0.05f);
  EXPECT_NEAR(g.heightAt(0, 20), -1.6f - 0.2f, 0.05f);
  EXPECT_NEAR(ground.localHeight(10, -10), -1.6f + 0.2f + 0.1f, 0.05f);
  // Wall points above the band are not ground.
  EXPECT_FALSE(ground.isGround(Eigen::Vector3f(0, 12, 1.0f)));
  EXPECT_TRUE(ground.isGround(Eigen::Vector3f(0, 0, -1.6f)));
}

TEST(BackgroundGroundPlane, FindsKittiGroundAt173m) {
  const auto cloud = loadSample("000000");
  BackgroundGroundPlane ground;
  ASSERT_TRUE(ground.compute(cloud));
  // KITTI: the sensor is mounted 1.73 m above the road (setup page); allow for pitch/terrain.
  EXPECT_NEAR(ground.plane().heightAt(0, 0), -1.73f, 0.15f);
  EXPECT_LT(ground.plane().tilt(), 3.0f * kDeg);
  const double fraction = static_cast<double>(ground.groundIndices(cloud).size()) / cloud.size();
  EXPECT_GT(fraction, 0.2);
  EXPECT_LT(fraction, 0.8);
}

TEST(BackgroundRayPattern, RecoversMissingFiringsOfAnOrderedScan) {
  std::set<std::pair<int, int>> dropped;
  const int rings = 16, steps = 720;
  // A block of sky-like no-returns in ring 2 and isolated dropouts elsewhere.
  for (int s = 100; s < 160; ++s) dropped.insert({2, s});
  for (int r = 5; r < rings; r += 3) dropped.insert({r, 300 + r});
  std::vector<Eigen::Vector3f> truth;
  const auto cloud = syntheticScan(rings, steps, -1.73f, dropped, &truth);
  BackgroundRayPattern pattern;
  pattern.compute(cloud);
  ASSERT_TRUE(pattern.orderedScan());
  ASSERT_EQ(pattern.rings().size(), static_cast<std::size_t>(rings));
  EXPECT_EQ(pattern.numReturnRays(), cloud.size());
  EXPECT_EQ(pattern.numNoReturnRays(), truth.size());
  for (const auto& ring : pattern.rings()) EXPECT_NEAR(ring.azimuth_step, 2 * M_PI / steps, 1e-4);
  // Every recovered no-return ray points at a dropped firing (within a fifth of a step).
  const float tol = 0.2f * 2.0f * static_cast<float>(M_PI) / steps;
  for (std::size_t i = pattern.numReturnRays(); i < pattern.rays().size(); ++i) {
    float best = 10.0f;
    for (const auto& d : truth)
      best = std::min(best, std::acos(std::min(1.0f, d.dot(pattern.rays()[i].direction))));
    EXPECT_LT(best, tol);
  }
}

TEST(BackgroundRayPattern, SplitsKittiFramesIntoTheirLasers) {
  const auto cloud = loadSample("000000");
  BackgroundRayPattern pattern;
  pattern.compute(cloud);
  ASSERT_TRUE(pattern.orderedScan());
  // 64 lasers (KITTI's files start each laser's turn at the front, so the split is exact).
  EXPECT_EQ(pattern.rings().size(), 64u);
  int descending = 0;
  for (std::size_t r = 0; r < pattern.rings().size(); ++r) {
    const auto& ring = pattern.rings()[r];
    EXPECT_GT(ring.elevation, -25.5f * kDeg);
    EXPECT_LT(ring.elevation, 3.5f * kDeg);
    // ~2070 firings per turn in the files (0.174 deg).
    EXPECT_NEAR(ring.azimuth_step / kDeg, 0.174f, 0.006f) << "ring " << r;
    if (r > 0 && ring.elevation < pattern.rings()[r - 1].elevation) ++descending;
  }
  EXPECT_GE(descending, 56);  // ordered top to bottom, save a few interleaved lasers
  // Every return is a ray, and the sky / absorbed firings are recovered too.
  EXPECT_GE(pattern.numReturnRays(), cloud.size() - 500);
  EXPECT_GT(pattern.numNoReturnRays(), 5000u);
  // Rays per turn stay close to the firings per turn (no invented rays in azimuth jitter).
  double slots = 0;
  for (const auto& ring : pattern.rings()) slots += ring.slots;
  const double total = static_cast<double>(pattern.rays().size());
  EXPECT_LT(total, 1.05 * slots);
  EXPECT_GT(total, 0.95 * slots);
}

TEST(BackgroundFreeSpace, RejectsOccupiedUnobservedAndReservedBoxes) {
  SimRandom rng(3);
  pcl::PointCloud<pcl::PointXYZI> cloud;
  for (int i = 0; i < 20000; ++i) {
    pcl::PointXYZI p;
    p.x = static_cast<float>(rng.uniform(0, 40));
    p.y = static_cast<float>(rng.uniform(-20, 20));
    if (p.x > 30 && p.y > 0) continue;  // an unobserved corner (no ground returns)
    p.z = -1.73f;
    cloud.push_back(p);
  }
  // A pole at (15, 5).
  for (int k = 0; k < 40; ++k) {
    pcl::PointXYZI p;
    p.x = 15.0f;
    p.y = 5.0f;
    p.z = -1.5f + 0.07f * k;
    cloud.push_back(p);
  }
  BackgroundGroundPlane ground;
  ASSERT_TRUE(ground.compute(cloud));
  BackgroundFreeSpace free_space(cloud, ground);
  OrientedBox box;
  box.length = 4.2f;
  box.width = 1.8f;
  box.height = 1.5f;
  box.bottom_center = Eigen::Vector3f(15, -5, -1.73f);
  EXPECT_TRUE(free_space.isFree(box));
  box.bottom_center = Eigen::Vector3f(15, 5.5f, -1.73f);  // the pole inside
  EXPECT_GT(free_space.obstaclePointsInside(box, 0.4f), 0);
  EXPECT_FALSE(free_space.isFree(box));
  box.bottom_center = Eigen::Vector3f(36, 10, -1.73f);  // never observed
  EXPECT_FALSE(free_space.isFree(box));
  box.bottom_center = Eigen::Vector3f(20, -10, -1.73f);
  EXPECT_TRUE(free_space.isFree(box));
  OrientedBox other = box;
  other.bottom_center.x() += 3.0f;
  other.yaw = 0.5f;
  free_space.reserve(other);
  EXPECT_FALSE(free_space.isFree(box));
  other.bottom_center.x() += 5.0f;
  EXPECT_FALSE(BackgroundFreeSpace::footprintsOverlap(box, other, 0.2f));
}

TEST(BackgroundRayPattern, CroppedScanKeepsItsLasersAndFieldOfView) {
  // 002155 is cropped to the camera's view: each laser covers ~80 deg of the turn, and the
  // lasers below ~-15 deg (ground under the camera's lower image edge) are cropped away: the
  // file holds 47 laser runs (the first one is the end of a turn).
  const auto cloud = loadSample("002155");
  BackgroundRayPattern pattern;
  pattern.compute(cloud);
  ASSERT_TRUE(pattern.orderedScan());
  EXPECT_EQ(pattern.rings().size(), 47u);
  float max_abs_az = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i)
    max_abs_az = std::max(max_abs_az, std::abs(std::atan2(cloud[i].y, cloud[i].x)));
  // No invented rays outside the recorded field of view (5 deg coverage bins).
  for (std::size_t i = pattern.numReturnRays(); i < pattern.rays().size(); ++i) {
    const auto& d = pattern.rays()[i].direction;
    EXPECT_LE(std::abs(std::atan2(d.y(), d.x())), max_abs_az + 5.0f * kDeg);
  }
  EXPECT_GT(pattern.numNoReturnRays(), 1000u);
}
