// defaultKittiCalibration(): the calibration of real KITTI frame 000000 (data/kitti_sample/
// calib/000000.txt) compiled into the library, so simulated data sets need no external file.
#pragma once

#include "pcl_vote3deep/kitti/kitti_calibration.h"

namespace pcl_vote3deep {

/// KITTI training frame 000000's calibration (P0-P3, R0_rect, Tr_velo_to_cam, Tr_imu_to_velo).
KittiCalibration defaultKittiCalibration();

}  // namespace pcl_vote3deep
