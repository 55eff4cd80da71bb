// BackgroundFreeSpace: free-space test for inserted objects (see the header).
#include "pcl_vote3deep/simulation/background_free_space.h"

#include <algorithm>
#include <cmath>

namespace pcl_vote3deep {

BackgroundFreeSpace::BackgroundFreeSpace(const pcl::PointCloud<pcl::PointXYZI>& cloud,
                                         const BackgroundGroundPlane& ground,
                                         const FreeSpaceParameters& params)
    : cloud_(cloud), ground_(ground), params_(params), flat_(new pcl::PointCloud<pcl::PointXYZ>) {
  flat_->resize(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i)
    (*flat_)[i] = pcl::PointXYZ(cloud[i].x, cloud[i].y, 0.0f);
  if (!flat_->empty()) tree_.setInputCloud(flat_);
}

int BackgroundFreeSpace::obstaclePointsInside(const OrientedBox& box, float margin) const {
  if (flat_->empty()) return 0;
  const float reach = 0.5f * std::hypot(box.length, box.width) + margin + 0.05f;
  std::vector<int> idx;
  std::vector<float> dist;
  tree_.radiusSearch(pcl::PointXYZ(box.bottom_center.x(), box.bottom_center.y(), 0.0f), reach, idx,
                     dist);
  const float c = std::cos(box.yaw), s = std::sin(box.yaw);
  const float ground_z = ground_.localHeight(box.bottom_center.x(), box.bottom_center.y());
  int n = 0;
  for (int i : idx) {
    const auto& p = cloud_[i];
    const float dx = p.x - box.bottom_center.x(), dy = p.y - box.bottom_center.y();
    const float u = c * dx + s * dy, v = -s * dx + c * dy;
    if (std::abs(u) > 0.5f * box.length + margin || std::abs(v) > 0.5f * box.width + margin)
      continue;
    const float h = p.z - std::min(ground_z, box.bottom_center.z());
    if (h < params_.ground_clearance || h > box.height + margin) continue;
    ++n;
  }
  return n;
}

int BackgroundFreeSpace::groundSupport(const OrientedBox& box) const {
  const float range = std::hypot(box.bottom_center.x(), box.bottom_center.y());
  const float radius =
      std::max(params_.min_support_radius, params_.support_radius_per_metre * range);
  return ground_.groundSupport(box.bottom_center.x(), box.bottom_center.y(), radius);
}

bool BackgroundFreeSpace::footprintsOverlap(const OrientedBox& a, const OrientedBox& b,
                                            float margin) {
  // Separating axis theorem for two rectangles: the four edge normals.
  auto corners = [margin](const OrientedBox& o, Eigen::Vector2f out[4]) {
    const float c = std::cos(o.yaw), s = std::sin(o.yaw);
    const Eigen::Vector2f ex(c, s), ey(-s, c);
    const float hl = 0.5f * o.length + margin, hw = 0.5f * o.width + margin;
    const Eigen::Vector2f ctr = o.bottom_center.head<2>();
    out[0] = ctr + hl * ex + hw * ey;
    out[1] = ctr - hl * ex + hw * ey;
    out[2] = ctr - hl * ex - hw * ey;
    out[3] = ctr + hl * ex - hw * ey;
  };
  Eigen::Vector2f ca[4], cb[4];
  corners(a, ca);
  corners(b, cb);
  const Eigen::Vector2f axes[4] = {Eigen::Vector2f(std::cos(a.yaw), std::sin(a.yaw)),
                                   Eigen::Vector2f(-std::sin(a.yaw), std::cos(a.yaw)),
                                   Eigen::Vector2f(std::cos(b.yaw), std::sin(b.yaw)),
                                   Eigen::Vector2f(-std::sin(b.yaw), std::cos(b.yaw))};
  for (const auto& ax : axes) {
    float amin = 1e30f, amax = -1e30f, bmin = 1e30f, bmax = -1e30f;
    for (int k = 0; k < 4; ++k) {
      const float pa = ax.dot(ca[k]), pb = ax.dot(cb[k]);
      amin = std::min(amin, pa);
      amax = std::max(amax, pa);
      bmin = std::min(bmin, pb);
      bmax = std::max(bmax, pb);
    }
    if (amax < bmin || bmax < amin) return false;
  }
  return true;
}

bool BackgroundFreeSpace::isFree(const OrientedBox& box) const {
  for (const auto& r : reserved_)
    if (footprintsOverlap(box, r, 0.5f * params_.margin)) return false;
  if (groundSupport(box) < params_.min_ground_support) return false;
  const float x = box.bottom_center.x(), y = box.bottom_center.y();
  if (std::abs(ground_.localHeight(x, y) - ground_.plane().heightAt(x, y)) >
      params_.max_ground_step)
    return false;
  return obstaclePointsInside(box, params_.margin) == 0;
}

}  // namespace pcl_vote3deep
