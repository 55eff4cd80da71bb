// Camera-like views of a 360-degree scan: calibrations whose left colour camera is the given
// frame's camera turned about the sensor's vertical axis.  Self-training cuts a scan nobody
// labelled (or the part of a labelled frame its camera does not see) into such views, so that
// each view is an ordinary KITTI frame: training crops come from the view as from the camera's
// view of a labelled frame, negatives stay out of its DontCare regions (image boxes), and
// mining sees the detections that project into its image -- every rule of the trainer applies
// unchanged.
#pragma once

#include <vector>

#include "pcl_vote3deep/kitti/kitti_calibration.h"

namespace pcl_vote3deep {

/// One view: the azimuth its camera looks along (rad, velodyne frame, atan2(y, x)) and its
/// calibration.
struct ScanView {
  double azimuth = 0.0;
  KittiCalibration calibration;
};

/// The azimuth of calib's left colour camera's optical axis in the velodyne frame (rad).
double cameraAzimuth(const KittiCalibration& calib);

/// Half the horizontal field of view of calib's left colour camera over an image image_width
/// pixels wide (rad): the smaller of the angles from the optical axis to the image's left and
/// right edges (P2's focal length and principal point).  Throws std::invalid_argument for a
/// camera without a positive focal length or a principal point outside the image.
double cameraHalfFieldOfView(const KittiCalibration& calib, int image_width = kKittiImageWidth);

/// calib with its velodyne -> camera transform turned so that the camera looks `turn` rad
/// further counter-clockwise about the sensor's z axis (the camera moves with it: the turn is
/// about the sensor, not the camera).
KittiCalibration turnedCalibration(const KittiCalibration& calib, double turn);

/// Views covering the whole scan: ceil(2 pi / field of view) views of calib's camera, evenly
/// spaced in azimuth, the first along calib's own camera.
std::vector<ScanView> fullScanViews(const KittiCalibration& calib);

/// Views covering what calib's camera does not see: the fewest views of its field of view
/// spanning the arc outside it, evenly spaced, the first and the last touching the camera's
/// edges, so that no view overlaps the camera's own view.
std::vector<ScanView> outsideViews(const KittiCalibration& calib);

}  // namespace pcl_vote3deep
