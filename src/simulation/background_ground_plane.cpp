// BackgroundGroundPlane: RANSAC ground segmentation of a real scan (see the header).
#include "pcl_vote3deep/simulation/background_ground_plane.h"

#include <pcl/ModelCoefficients.h>
#include <pcl/PointIndices.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <algorithm>
#include <cmath>

#include "pcl_vote3deep/common/order_statistics.h"
#include "pcl_vote3deep/geometry/angle.h"

namespace pcl_vote3deep {

float GroundPlane::tilt() const { return std::acos(std::min(1.0f, std::abs(normal.z()))); }

bool BackgroundGroundPlane::compute(const pcl::PointCloud<pcl::PointXYZI>& cloud) {
  valid_ = false;
  plane_ = GroundPlane();
  inliers_.clear();

  // Ground candidates: well below the sensor, off the recording car, not too far.
  pcl::PointCloud<pcl::PointXYZ>::Ptr candidates(new pcl::PointCloud<pcl::PointXYZ>);
  std::vector<int> candidate_index;
  candidates->reserve(cloud.size() / 2);
  const float rmin2 = params_.candidate_min_range * params_.candidate_min_range;
  const float rmax2 = params_.candidate_max_range * params_.candidate_max_range;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto& p = cloud[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    const float r2 = p.x * p.x + p.y * p.y;
    if (p.z > params_.candidate_max_z || r2 < rmin2 || r2 > rmax2) continue;
    candidates->push_back(pcl::PointXYZ(p.x, p.y, p.z));
    candidate_index.push_back(static_cast<int>(i));
  }
  if (candidates->size() < 50) return false;

  pcl::SACSegmentation<pcl::PointXYZ> seg;  // seeded deterministically (random = false)
  seg.setOptimizeCoefficients(true);
  seg.setModelType(pcl::SACMODEL_PERPENDICULAR_PLANE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setAxis(Eigen::Vector3f(0, 0, 1));
  seg.setEpsAngle(params_.max_tilt_deg * kPiF / 180.0f);
  seg.setDistanceThreshold(params_.distance_threshold);
  seg.setMaxIterations(params_.max_iterations);
  seg.setInputCloud(candidates);
  pcl::PointIndices plane_inliers;
  pcl::ModelCoefficients coefficients;
  seg.segment(plane_inliers, coefficients);
  if (plane_inliers.indices.size() < 50 || coefficients.values.size() != 4) return false;

  Eigen::Vector3f n(coefficients.values[0], coefficients.values[1], coefficients.values[2]);
  float d = coefficients.values[3];
  const float norm = n.norm();
  if (!(norm > 0)) return false;
  n /= norm;
  d /= norm;
  if (n.z() < 0) {
    n = -n;
    d = -d;
  }
  plane_.normal = n;
  plane_.d = d;

  // Every candidate within the band of the plane is a ground inlier (the refined plane may
  // accept points the RANSAC pass did not score).
  inlier_xy_.reset(new pcl::PointCloud<pcl::PointXYZ>);
  inlier_xyz_.reset(new pcl::PointCloud<pcl::PointXYZ>);
  for (std::size_t k = 0; k < candidates->size(); ++k) {
    const auto& p = (*candidates)[k];
    if (std::abs(plane_.signedDistance(p.getVector3fMap())) > params_.distance_threshold) continue;
    inliers_.push_back(candidate_index[k]);
    inlier_xy_->push_back(pcl::PointXYZ(p.x, p.y, 0.0f));
    inlier_xyz_->push_back(p);
  }
  if (inliers_.size() < 50) return false;
  cells_.clear();
  std::unordered_map<std::int64_t, std::vector<float>> zs;
  for (const auto& p : *inlier_xyz_)
    zs[cellKey(static_cast<int>(std::floor(p.x)), static_cast<int>(std::floor(p.y)))].push_back(
        p.z);
  for (auto& [key, z] : zs)
    cells_[key] = Cell{medianElementInPlace(z.begin(), z.end()), static_cast<int>(z.size())};
  tree_ = std::make_shared<pcl::KdTreeFLANN<pcl::PointXYZ>>();
  tree_->setInputCloud(inlier_xy_);
  valid_ = true;
  return true;
}

int BackgroundGroundPlane::groundSupport(float x, float y, float radius) const {
  if (!tree_) return 0;
  std::vector<int> idx;
  std::vector<float> dist;
  return tree_->radiusSearch(pcl::PointXYZ(x, y, 0.0f), radius, idx, dist);
}

float BackgroundGroundPlane::localHeight(float x, float y, int* support) const {
  const float plane_z = plane_.heightAt(x, y);
  const int reach = static_cast<int>(std::ceil(params_.local_radius));
  const int cx = static_cast<int>(std::floor(x)), cy = static_cast<int>(std::floor(y));
  float medians[64];
  int n_cells = 0, n_points = 0;
  const float r2 = (params_.local_radius + 0.5f) * (params_.local_radius + 0.5f);
  for (int dx = -reach; dx <= reach; ++dx)
    for (int dy = -reach; dy <= reach; ++dy) {
      const float ddx = cx + dx + 0.5f - x, ddy = cy + dy + 0.5f - y;
      if (ddx * ddx + ddy * ddy > r2 || n_cells >= 64) continue;
      const auto it = cells_.find(cellKey(cx + dx, cy + dy));
      if (it == cells_.end()) continue;
      medians[n_cells++] = it->second.median_z;
      n_points += it->second.count;
    }
  if (support) *support = n_points;
  if (n_points < params_.local_min_points || n_cells == 0) return plane_z;
  return medianElementInPlace(medians, medians + n_cells);
}

bool BackgroundGroundPlane::isGround(const Eigen::Vector3f& p) const {
  if (std::abs(plane_.signedDistance(p)) <= params_.ground_band) return true;
  // Slightly sloped roads: compare with the local ground height, but only where the plane is
  // near (a wall's foot is never more than a band off the plane).
  if (std::abs(plane_.signedDistance(p)) > 3.0f * params_.ground_band) return false;
  return std::abs(p.z() - localHeight(p.x(), p.y())) <= params_.ground_band;
}

std::vector<int> BackgroundGroundPlane::groundIndices(
    const pcl::PointCloud<pcl::PointXYZI>& cloud) const {
  std::vector<int> out;
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (isGround(cloud[i].getVector3fMap())) out.push_back(static_cast<int>(i));
  return out;
}

}  // namespace pcl_vote3deep
