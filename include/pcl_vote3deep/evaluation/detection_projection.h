// Detection projection: turns 3D detections into the image-plane detections KITTI's 2D
// benchmark scores, as the paper does -- each 3D box is projected with the frame's calibration,
// its 2D box becomes the bounding rectangle of the projected corners clipped to the image, and
// detections that fall outside the image are discarded.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "pcl_vote3deep/kitti/kitti_calibration.h"
#include "pcl_vote3deep/kitti/kitti_label.h"

namespace pcl_vote3deep {

struct ProjectionStats {
  std::size_t kept = 0;       ///< detections whose box projects into the image
  std::size_t discarded = 0;  ///< removed: behind the camera, outside the image, or no 3D box
};

/// Recomputes every detection's bbox from its 3D box (KittiCalibration::projectBoxToImage) and
/// removes the ones outside the image.  Detections without an orientation (alpha == -10) get
/// the observation angle of their 3D box, alpha = rotation_y - atan2(x, z), wrapped to
/// [-pi, pi].  Detections with non-positive dimensions are discarded.
ProjectionStats projectDetectionsToImage(std::vector<KittiObject>& detections,
                                         const KittiCalibration& calibration,
                                         int image_width = kKittiImageWidth,
                                         int image_height = kKittiImageHeight);

/// Width and height of a PNG, read from its header; nullopt if the file is missing or not a
/// PNG.
std::optional<std::pair<int, int>> readPngImageSize(const std::string& path);

}  // namespace pcl_vote3deep
