// Camera-like views of a 360-degree scan (see scan_views.h).
#include "pcl_vote3deep/training/scan_views.h"

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>

#include "pcl_vote3deep/geometry/angle.h"

namespace pcl_vote3deep {

double cameraAzimuth(const KittiCalibration& calib) {
  const Eigen::Vector3d axis = calib.rectToVelodyne(Eigen::Vector3d(0, 0, 1)) -
                               calib.rectToVelodyne(Eigen::Vector3d::Zero());
  return std::atan2(axis.y(), axis.x());
}

double cameraHalfFieldOfView(const KittiCalibration& calib, int image_width) {
  const double fx = calib.P[2](0, 0), cx = calib.P[2](0, 2);
  if (!(fx > 0.0) || !(cx > 0.0) || !(cx < image_width))
    throw std::invalid_argument(
        "cameraHalfFieldOfView: the calibration's P2 has no positive focal length or its "
        "principal point lies outside the image");
  return std::min(std::atan(cx / fx), std::atan((image_width - cx) / fx));
}

KittiCalibration turnedCalibration(const KittiCalibration& calib, double turn) {
  // A point at azimuth a + turn must land where the camera saw azimuth a: rotate the velodyne
  // frame by -turn about z before the camera's own transform.
  const Eigen::Matrix3d rz = Eigen::AngleAxisd(-turn, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  KittiCalibration out = calib;
  out.Tr_velo_to_cam.leftCols<3>() = calib.Tr_velo_to_cam.leftCols<3>() * rz;
  return out;
}

namespace {

std::vector<ScanView> evenlySpaced(const KittiCalibration& calib, double first, double last,
                                   int count) {
  std::vector<ScanView> views;
  const double a0 = cameraAzimuth(calib);
  for (int k = 0; k < count; ++k) {
    const double turn =
        count == 1 ? 0.5 * (first + last) : first + (last - first) * k / (count - 1);
    views.push_back(ScanView{wrapAngle(a0 + turn), turnedCalibration(calib, turn)});
  }
  return views;
}

}  // namespace

std::vector<ScanView> fullScanViews(const KittiCalibration& calib) {
  const double fov = 2.0 * cameraHalfFieldOfView(calib);
  const int n = static_cast<int>(std::ceil(2.0 * kPi / fov - 1e-9));
  return evenlySpaced(calib, 0.0, 2.0 * kPi * (n - 1) / n, n);
}

std::vector<ScanView> outsideViews(const KittiCalibration& calib) {
  const double h = cameraHalfFieldOfView(calib);
  const double arc = 2.0 * kPi - 2.0 * h;  // what the camera does not see
  const int n = static_cast<int>(std::ceil(arc / (2.0 * h) - 1e-9));
  // Centres from one edge + h to the other edge - h.
  return evenlySpaced(calib, 2.0 * h, 2.0 * kPi - 2.0 * h, n);
}

}  // namespace pcl_vote3deep
