// result_files.h: reading vote3deep_detect's result files of either format back as sensor-frame
// boxes, for the apps that draw them (vote3deep_bev, vote3deep_demo).  Header-only, for the apps.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "app_common.h"
#include "model_directory.h"
#include "pcl_vote3deep/detection/detection_json.h"
#include "pcl_vote3deep/kitti/kitti_box.h"
#include "pcl_vote3deep/kitti/kitti_label.h"
#include "pcl_vote3deep/render/bird_eye_view.h"

namespace pcl_vote3deep {
namespace app {

/// The boxes of a result or label file: a .json detections file (--format json) as written;
/// a KITTI .txt through `calib`, or, without one, through KITTI's axes without a calibration
/// (what vote3deep_detect writes without --calib; a warning says so).  KITTI lines with a score
/// are detections, those without ground truth; DontCare and boxless lines are skipped.
inline std::vector<BevBox> readResultBoxes(const std::string& path,
                                           const std::optional<KittiCalibration>& calib,
                                           const BirdEyeView& bev) {
  std::vector<BevBox> out;
  if (std::filesystem::path(path).extension() == ".json") {
    for (const Detection& d : readDetectionFrame(path).detections)
      out.push_back(BevBox{d.box, d.class_name, false});
    return out;
  }
  const std::vector<KittiObject> labels = readKittiLabels(path);
  if (!calib)
    printWarning(path +
                 ": no calibration given: read in KITTI's axes without one (x = -y_sensor, "
                 "y = -z_sensor, z = x_sensor), as vote3deep_detect writes without --calib");
  return bev.boxesFromLabels(labels, calib ? *calib : KittiCalibration::axisSwap());
}

}  // namespace app
}  // namespace pcl_vote3deep
