// KITTI result lines from sensor-frame detections: the one adaptor between the detector, which
// works in the sensor frame, and KITTI's camera-frame result files.  It sits in detection, not
// io, because io comes before detection in the module order and cannot see Detection; it is the
// only part of detection that uses io's KITTI types.
#pragma once

#include <optional>
#include <vector>

#include "pcl_vote3deep/detection/detection.h"
#include "pcl_vote3deep/kitti/kitti_calibration.h"
#include "pcl_vote3deep/kitti/kitti_label.h"

namespace pcl_vote3deep {

/// A detection's KITTI result line (16 fields) through a frame's calibration: type, camera-frame
/// location, dimensions, rotation_y and alpha (labelFromSensorBox), the 2D box its 3D box
/// projects to in an image of image_width x image_height (KittiCalibration::projectBoxToImage)
/// and the score; nullopt if the box does not project into the image.
std::optional<KittiObject> toKittiResult(const Detection& detection, const KittiCalibration& calib,
                                         int image_width = kKittiImageWidth,
                                         int image_height = kKittiImageHeight);

/// The result lines of the detections that project into the image, in the detections' order,
/// at most max_per_class per class (0: no limit) of those in the image.  With `in_image`, the
/// detections whose lines are returned, in the same order (for sensor-frame output of the
/// same objects).
std::vector<KittiObject> toKittiResults(const std::vector<Detection>& detections,
                                        const KittiCalibration& calib,
                                        int image_width = kKittiImageWidth,
                                        int image_height = kKittiImageHeight, int max_per_class = 0,
                                        std::vector<Detection>* in_image = nullptr);

/// Result lines for a cloud without a calibration: every detection's sensor-frame box in KITTI's
/// camera-style axes (KittiCalibration::axisSwap), 2D box 0 0 0 0, and its score.
std::vector<KittiObject> toUncalibratedKittiResults(const std::vector<Detection>& detections);

}  // namespace pcl_vote3deep
