// Camera view: 3D boxes drawn into the camera image -- the 12 edges of a label's box projected
// with the frame's calibration (P2), clipped at the near plane so boxes partly behind the camera
// draw only their visible part.
#pragma once

#include "pcl_vote3deep/kitti/kitti_calibration.h"
#include "pcl_vote3deep/kitti/kitti_label.h"
#include "pcl_vote3deep/render/rgb_image.h"

namespace pcl_vote3deep {

/// Draws the projected 3D box of `object` (camera-frame location, dimensions, rotation_y) into
/// image; the front face gets a cross so the heading shows.  Boxes entirely behind the camera
/// draw nothing.
void drawBoxOnCameraImage(RgbImage& image, const KittiObject& object, const KittiCalibration& calib,
                          Rgb colour, int thickness = 2);

}  // namespace pcl_vote3deep
