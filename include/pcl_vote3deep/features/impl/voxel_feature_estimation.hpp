// Implementation of pcl_vote3deep::VoxelFeatureEstimation (see ../voxel_feature_estimation.h).
// Included by the library's explicit instantiations, or by user code that defines
// PCL_NO_PRECOMPILE to use other point types.
#pragma once

#include <pcl/common/eigen.h>
#include <pcl/common/point_tests.h>
#include <pcl/console/print.h>
#include <pcl/type_traits.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "pcl_vote3deep/exports.h"
#include "pcl_vote3deep/features/voxel_feature_estimation.h"

namespace pcl_vote3deep {

template <typename PointT>
void VoxelFeatureEstimation<PointT>::setCellSize(float size) {
  if (!(size > 0.0f) || !std::isfinite(size))
    throw std::invalid_argument("[pcl_vote3deep::" + getClassName() +
                                "::setCellSize] cell size must be positive and finite, got " +
                                std::to_string(size));
  cell_size_ = size;
}

template <typename PointT>
void VoxelFeatureEstimation<PointT>::setCropBox(const Eigen::Vector3f& min_pt,
                                                const Eigen::Vector3f& max_pt) {
  const AxisAlignedBox box{min_pt, max_pt};
  if (const int a = box.invalidAxis(); a >= 0)
    throw std::invalid_argument("[pcl_vote3deep::" + getClassName() +
                                "::setCropBox] min must be <= max on every axis (axis " +
                                std::to_string(a) + ": " + std::to_string(min_pt[a]) + " > " +
                                std::to_string(max_pt[a]) + ")");
  crop_ = box;
  crop_enabled_ = true;
}

template <typename PointT>
void VoxelFeatureEstimation<PointT>::setYaw(float yaw) {
  if (!std::isfinite(yaw))
    throw std::invalid_argument("[pcl_vote3deep::" + getClassName() +
                                "::setYaw] yaw must be finite");
  yaw_ = yaw;
}

template <typename PointT>
void VoxelFeatureEstimation<PointT>::groupPoints() {
  stats_ = VoxelFeatureStats();
  const PointCloud& cloud = *input_;
  const auto& indices = *indices_;
  checkIndicesInCloud("pcl_vote3deep::" + getClassName(), indices, cloud.size());
  const std::size_t n_in = indices.size();
  stats_.input_points = n_in;
  cells_.pts.resize(n_in);
  cells_.src_index.resize(n_in);

  const bool check_finite = !cloud.is_dense;
  const bool crop = crop_enabled_;
  const bool rotate = yaw_ != 0.0f;
  // Same float rotation as Eigen::AngleAxisf(yaw, UnitZ) applied by pcl::transformPointCloud.
  const float cy = std::cos(yaw_), sy = std::sin(yaw_);
  // The point-type part: non-finite check, crop, rotation into the grid frame; the cells are
  // found and grouped by the compiled CellGrouping.
  std::size_t n = 0;
  for (std::size_t t = 0; t < n_in; ++t) {
    const auto index = indices[t];
    const PointT& p = cloud[index];
    if (check_finite && !pcl::isXYZFinite(p)) {
      ++stats_.nonfinite_points;
      continue;
    }
    if (crop && crop_.excludes(p.x, p.y, p.z)) {
      ++stats_.cropped_points;
      continue;
    }
    GridPoint& q = cells_.pts[n];
    if (rotate) {
      q.x = cy * p.x - sy * p.y;
      q.y = sy * p.x + cy * p.y;
    } else {
      q.x = p.x;
      q.y = p.y;
    }
    q.z = p.z;
    if constexpr (pcl::traits::has_intensity_v<PointT>)
      q.intensity = p.intensity;
    else
      q.intensity = 0.0f;
    cells_.src_index[n] = static_cast<std::uint32_t>(index);
    ++n;
  }
  stats_.out_of_range_points = cells_.group(n, static_cast<double>(cell_size_));
  stats_.used_points = cells_.src_index.size();
}

template <typename PointT>
inline void VoxelFeatureEstimation<PointT>::cellMean(std::size_t c, double* mean) const {
  const std::uint32_t b = cells_.cell_begin[c], e = cells_.cell_begin[c + 1];
  double sx = 0.0, sy = 0.0, sz = 0.0, si = 0.0;
  for (std::uint32_t t = b; t < e; ++t) {
    const GridPoint& p = cells_.sorted_pts[t];
    sx += p.x;
    sy += p.y;
    sz += p.z;
    si += p.intensity;
  }
  const double inv_n = 1.0 / static_cast<double>(e - b);
  mean[0] = sx * inv_n;
  mean[1] = sy * inv_n;
  mean[2] = sz * inv_n;
  mean[3] = si * inv_n;
}

template <typename PointT>
inline void VoxelFeatureEstimation<PointT>::cellFeatures(std::size_t c, float* f,
                                                         double* cen) const {
  const std::uint32_t b = cells_.cell_begin[c], e = cells_.cell_begin[c + 1];
  const std::uint32_t n = e - b;
  const double inv_n = 1.0 / static_cast<double>(n);
  // Pass 1: centroid and mean reflectance.
  double mean[4];
  cellMean(c, mean);
  const double mx = mean[0], my = mean[1], mz = mean[2], mi = mean[3];
  cen[0] = mx;
  cen[1] = my;
  cen[2] = mz;
  f[kOccupancy] = 1.0f;
  f[kIntensityMean] = static_cast<float>(mi);
  f[kIntensityVariance] = 0.0f;
  f[kLinear] = f[kPlanar] = f[kScatter] = 0.0f;
  if (n == 1) return;
  // Pass 2: centred second moments.
  double xx = 0.0, xy = 0.0, xz = 0.0, yy = 0.0, yz = 0.0, zz = 0.0, ii = 0.0;
  for (std::uint32_t t = b; t < e; ++t) {
    const GridPoint& p = cells_.sorted_pts[t];
    const double dx = p.x - mx, dy = p.y - my, dz = p.z - mz, di = p.intensity - mi;
    xx += dx * dx;
    xy += dx * dy;
    xz += dx * dz;
    yy += dy * dy;
    yz += dy * dz;
    zz += dz * dz;
    ii += di * di;
  }
  f[kIntensityVariance] = static_cast<float>(ii * inv_n);
  if (n < 3) return;
  Eigen::Matrix3d cov;
  cov << xx, xy, xz, xy, yy, yz, xz, yz, zz;
  cov *= inv_n;
  Eigen::Vector3d ev;  // ascending
  pcl::eigen33(cov, ev);
  const double l1 = std::max(ev[2], 0.0);
  const double l2 = std::min(std::max(ev[1], 0.0), l1);
  const double l3 = std::min(std::max(ev[0], 0.0), l2);
  if (!(l1 > 0.0)) return;
  const double inv_l1 = 1.0 / l1;
  f[kLinear] = static_cast<float>((l1 - l2) * inv_l1);
  f[kPlanar] = static_cast<float>((l2 - l3) * inv_l1);
  f[kScatter] = static_cast<float>(l3 * inv_l1);
}

template <typename PointT>
void VoxelFeatureEstimation<PointT>::computeFeatureGrid(SparseFeatureGrid& grid) {
  grid.reset(kNumVoxelFeatures);
  grid.setCellSize(cell_size_);
  grid.setYaw(yaw_);
  if (!initCompute()) {
    PCL_ERROR("[pcl_vote3deep::%s::computeFeatureGrid] No input dataset given!\n",
              getClassName().c_str());
    stats_ = VoxelFeatureStats();
    return;
  }
  groupPoints();
  const std::size_t cells = cells_.cell_coords.size();
  SparseFeatureGrid::FeatureMatrix features(static_cast<Eigen::Index>(cells), kNumVoxelFeatures);
  double cen[3];
  for (std::size_t c = 0; c < cells; ++c)
    cellFeatures(c, features.data() + c * kNumVoxelFeatures, cen);
  stats_.occupied_cells = cells;
  // Coordinates are unique and in range by construction: the grid builds its hash index lazily,
  // on first lookup (the convolution engine may never need it).  Copy: keeps the scratch warm.
  grid.assignUnique(cells_.cell_coords, std::move(features));
  deinitCompute();
}

template <typename PointT>
void VoxelFeatureEstimation<PointT>::computeFeatureCloud(pcl::PointCloud<VoxelFeature>& cloud,
                                                         VoxelFeatureLocation location) {
  cloud.clear();
  if (!initCompute()) {
    PCL_ERROR("[pcl_vote3deep::%s::computeFeatureCloud] No input dataset given!\n",
              getClassName().c_str());
    stats_ = VoxelFeatureStats();
    return;
  }
  cloud.header = input_->header;
  groupPoints();
  const std::size_t cells = cells_.cell_coords.size();
  cloud.resize(cells);
  const double s = static_cast<double>(cell_size_);
  float f[kNumVoxelFeatures];
  double cen[3];
  for (std::size_t c = 0; c < cells; ++c) {
    cellFeatures(c, f, cen);
    VoxelFeature& v = cloud[c];
    if (location == VoxelFeatureLocation::Centroid) {
      v.x = static_cast<float>(cen[0]);
      v.y = static_cast<float>(cen[1]);
      v.z = static_cast<float>(cen[2]);
    } else {
      const CellCoord& k = cells_.cell_coords[c];
      v.x = static_cast<float>((k.x + 0.5) * s);
      v.y = static_cast<float>((k.y + 0.5) * s);
      v.z = static_cast<float>((k.z + 0.5) * s);
    }
    v.occupancy = f[kOccupancy];
    v.intensity_mean = f[kIntensityMean];
    v.intensity_variance = f[kIntensityVariance];
    v.c_linear = f[kLinear];
    v.c_planar = f[kPlanar];
    v.c_scatter = f[kScatter];
  }
  cloud.width = static_cast<std::uint32_t>(cells);
  cloud.height = 1;
  cloud.is_dense = true;
  stats_.occupied_cells = cells;
  deinitCompute();
}

template <typename PointT>
void VoxelFeatureEstimation<PointT>::applyFilter(PointCloud& output) {
  if (!input_) {
    PCL_WARN("[pcl_vote3deep::%s::applyFilter] No input dataset given!\n", getClassName().c_str());
    output.width = output.height = 0;
    output.clear();
    return;
  }
  groupPoints();
  const std::size_t cells = cells_.cell_coords.size();
  output.resize(cells);
  for (std::size_t c = 0; c < cells; ++c) {
    double mean[4];
    cellMean(c, mean);
    PointT& o = output[c];
    o = (*input_)[cells_.src_index[cells_.order[cells_.cell_begin[c]]]];
    o.x = static_cast<float>(mean[0]);
    o.y = static_cast<float>(mean[1]);
    o.z = static_cast<float>(mean[2]);
    if constexpr (pcl::traits::has_intensity_v<PointT>) o.intensity = static_cast<float>(mean[3]);
  }
  output.width = static_cast<std::uint32_t>(cells);
  output.height = 1;
  output.is_dense = true;
  stats_.occupied_cells = cells;
}

}  // namespace pcl_vote3deep

#define PCL_INSTANTIATE_VoxelFeatureEstimation(T) \
  template class PCL_VOTE3DEEP_EXPORTS pcl_vote3deep::VoxelFeatureEstimation<T>;
