// KittiCalibration: a KITTI calib file (P0-P3, R0_rect, Tr_velo_to_cam, Tr_imu_to_velo) and the
// geometry built on it: velodyne <-> rectified camera transforms, 3D box corners in either
// frame, and projection of a 3D box to its 2D image box clipped to the image.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>

#include "pcl_vote3deep/io/io_error.h"
#include "pcl_vote3deep/kitti/kitti_label.h"

namespace pcl_vote3deep {

/// KITTI's image size for the object benchmark.
constexpr int kKittiImageWidth = 1242;
constexpr int kKittiImageHeight = 375;

class KittiCalibration {
 public:
  using Matrix34 = Eigen::Matrix<double, 3, 4>;

  KittiCalibration();  ///< identity transforms, P matrices of a unit camera

  /// Reads a calib file.  Throws IoError naming file and line for a missing key or a wrong
  /// count of numbers (P0-P3 and Tr_*: 12, R0_rect: 9).  Tr_imu_to_velo is optional
  /// (identity if absent); "Tr_velo_cam"/"R_rect" spellings of the raw data are accepted.
  static KittiCalibration load(const std::string& path);
  /// KITTI's axis convention for a cloud without a calibration: camera x = -sensor y, y = -z,
  /// z = x (the rotation part of a typical Tr_velo_to_cam, no translation, R0_rect identity),
  /// so that result lines of uncalibrated clouds are still in KITTI's camera-style frame.
  static KittiCalibration axisSwap();
  /// Writes the file in KITTI's layout.
  void save(const std::string& path) const;

  Matrix34 P[4];            ///< projection matrices of cameras 0-3 (P2: left colour)
  Eigen::Matrix3d R0_rect;  ///< rectifying rotation
  Matrix34 Tr_velo_to_cam;  ///< velodyne -> (unrectified) camera 0
  Matrix34 Tr_imu_to_velo;  ///< IMU -> velodyne

  /// Velodyne point -> rectified camera frame: R0_rect * Tr_velo_to_cam * [p; 1].
  Eigen::Vector3d velodyneToRect(const Eigen::Vector3d& p) const;
  /// Rectified camera frame -> velodyne (exact inverse of velodyneToRect).
  Eigen::Vector3d rectToVelodyne(const Eigen::Vector3d& p) const;
  /// Projects a rectified-camera point with P2; returns pixel (u, v) and writes the depth.
  Eigen::Vector2d projectRectToImage(const Eigen::Vector3d& p, double* depth = nullptr) const;

  /// The 8 corners of a label's 3D box in the rectified camera frame (columns).  Corner order:
  /// 0-3 bottom face (y = location.y), 4-7 top face, counter-clockwise seen from above,
  /// starting at (+l/2, +w/2) in the object frame (x forward along the heading, z left).
  static Eigen::Matrix<double, 3, 8> boxCornersRect(const KittiObject& object);
  /// The same corners in the velodyne frame.
  Eigen::Matrix<double, 3, 8> boxCornersVelodyne(const KittiObject& object) const;

  /// Projects a 3D box to its 2D image box (left, top, right, bottom) clipped to the image: the
  /// one image-box rule of the project (labels, detections, truncation).  The box's edges are
  /// first clipped at the near plane z = 0.1 m (parts behind the camera do not project); nullopt
  /// if the box lies entirely behind that plane or its image box misses the image.
  std::optional<Eigen::Vector4d> projectBoxToImage(const KittiObject& object,
                                                   int image_width = kKittiImageWidth,
                                                   int image_height = kKittiImageHeight) const;
  /// The projected box clipped at the near plane only, not to the image (for truncation = the
  /// fraction of its area outside the image).
  std::optional<Eigen::Vector4d> projectBoxToImageUnclipped(const KittiObject& object) const;
};

}  // namespace pcl_vote3deep
