// CameraFrustumFilter implementation (see camera_frustum_filter.h).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <stdexcept>

#include "pcl_vote3deep/exports.h"
#include "pcl_vote3deep/kitti/camera_frustum_filter.h"

namespace pcl_vote3deep {

template <typename PointT>
void CameraFrustumFilter<PointT>::setImageSize(int width, int height) {
  if (width < 1 || height < 1)
    throw std::invalid_argument("CameraFrustumFilter::setImageSize: " + std::to_string(width) +
                                " x " + std::to_string(height) + " is no image");
  width_ = width;
  height_ = height;
}

template <typename PointT>
void CameraFrustumFilter<PointT>::setCamera(int camera) {
  if (camera < 0 || camera > 3)
    throw std::invalid_argument("CameraFrustumFilter::setCamera: camera " + std::to_string(camera) +
                                " outside [0, 3]");
  camera_ = camera;
}

template <typename PointT>
void CameraFrustumFilter<PointT>::applyFilter(pcl::Indices& indices) {
  const Eigen::Matrix3d R = calib_.R0_rect * calib_.Tr_velo_to_cam.leftCols<3>();
  const Eigen::Vector3d t = calib_.R0_rect * calib_.Tr_velo_to_cam.col(3);
  const Eigen::Matrix<double, 3, 4> P = calib_.P[camera_];
  indices.clear();
  indices.reserve(indices_->size());
  removed_indices_->clear();
  for (const auto i : *indices_) {
    const PointT& p = (*input_)[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      if (extract_removed_indices_) removed_indices_->push_back(i);
      continue;
    }
    const Eigen::Vector3d c = R * Eigen::Vector3d(p.x, p.y, p.z) + t;
    bool in_view = false;
    if (c.z() >= kMinDepth) {
      const Eigen::Vector3d q = P * c.homogeneous();
      const double u = q.x() / q.z(), v = q.y() / q.z();
      in_view = u >= 0 && u < width_ && v >= 0 && v < height_;
    }
    if (in_view != negative_)
      indices.push_back(i);
    else if (extract_removed_indices_)
      removed_indices_->push_back(i);
  }
}

}  // namespace pcl_vote3deep

#define PCL_INSTANTIATE_CameraFrustumFilter(T) \
  template class PCL_VOTE3DEEP_EXPORTS pcl_vote3deep::CameraFrustumFilter<T>;
