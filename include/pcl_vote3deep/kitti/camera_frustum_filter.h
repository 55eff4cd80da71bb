// CameraFrustumFilter: the points a KITTI camera sees, as a PCL indices filter (like
// pcl::FrustumCulling, but through a KITTI calibration file's projection instead of a pose and
// field of view).  Its output indices feed Vote3DeepDetector::setIndices, so the detector stays
// in the sensor frame and knows nothing of cameras.  It lives in io because a KITTI calibration
// (kitti/kitti_calibration.h) is what defines the view.
#pragma once

#include <pcl/filters/filter_indices.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <memory>
#include <string>

#include "pcl_vote3deep/kitti/kitti_calibration.h"

namespace pcl_vote3deep {

/** \brief Keeps the points (of indices_, if set) in front of a KITTI camera that project into
 * its image: in the rectified camera frame (KittiCalibration::velodyneToRect) at a depth of at
 * least kMinDepth, with pixel (u, v) = the projection through P[camera] in [0, width) x
 * [0, height).  Points with a non-finite coordinate are removed.  Output indices keep the input
 * order.  setNegative(true) keeps the complement (non-finite points stay removed), and
 * removed indices are available with extract_removed_indices, as in every pcl::FilterIndices.
 *
 * Use: filter the cloud into a pcl::Indices and pass it to Vote3DeepDetector::setIndices, then
 * turn the detections into KITTI result lines (kitti/kitti_results.h; docs/detection.md):
 * \code
 * pcl_vote3deep::CameraFrustumFilter<pcl::PointXYZI> view;
 * view.setCalibration(calib);
 * view.setInputCloud(cloud);
 * auto in_view = std::make_shared<pcl::Indices>();
 * view.filter(*in_view);
 * detector.setInputCloud(cloud);
 * detector.setIndices(in_view);
 * std::vector<pcl_vote3deep::Detection> detections;
 * detector.detect(detections);
 * const std::vector<pcl_vote3deep::KittiObject> lines =
 *     pcl_vote3deep::toKittiResults(detections, calib);  // boxes outside the image dropped
 * \endcode
 * Setters reject invalid values with std::invalid_argument.  Without a calibration the filter
 * uses KittiCalibration's default (identity transforms, unit camera).
 */
template <typename PointT>
class CameraFrustumFilter : public pcl::FilterIndices<PointT> {
 protected:
  using pcl::FilterIndices<PointT>::filter_name_;
  using pcl::FilterIndices<PointT>::input_;
  using pcl::FilterIndices<PointT>::indices_;
  using pcl::FilterIndices<PointT>::negative_;
  using pcl::FilterIndices<PointT>::removed_indices_;
  using pcl::FilterIndices<PointT>::extract_removed_indices_;

 public:
  using Ptr = std::shared_ptr<CameraFrustumFilter<PointT>>;
  using ConstPtr = std::shared_ptr<const CameraFrustumFilter<PointT>>;

  /// Points closer to the camera plane than this (m) are not in view: KITTI's near plane, as in
  /// KittiCalibration::projectBoxToImage.
  static constexpr double kMinDepth = 0.1;

  explicit CameraFrustumFilter(bool extract_removed_indices = false)
      : pcl::FilterIndices<PointT>(extract_removed_indices) {
    filter_name_ = "CameraFrustumFilter";
  }

  void setCalibration(const KittiCalibration& calib) { calib_ = calib; }
  const KittiCalibration& getCalibration() const { return calib_; }

  /// Image size in pixels (default KITTI's, kKittiImageWidth x kKittiImageHeight).  Throws
  /// std::invalid_argument unless both are >= 1.
  void setImageSize(int width, int height);
  int getImageWidth() const { return width_; }
  int getImageHeight() const { return height_; }

  /// The camera whose projection matrix P[camera] is used: 0-3, default 2 (left colour, the
  /// KITTI object benchmark's).  Throws std::invalid_argument outside [0, 3].
  void setCamera(int camera);
  int getCamera() const { return camera_; }

 protected:
  void applyFilter(pcl::Indices& indices) override;

 private:
  KittiCalibration calib_;
  int width_ = kKittiImageWidth, height_ = kKittiImageHeight;
  int camera_ = 2;
};

}  // namespace pcl_vote3deep

#ifdef PCL_NO_PRECOMPILE
#include "pcl_vote3deep/kitti/impl/camera_frustum_filter.hpp"
#endif
