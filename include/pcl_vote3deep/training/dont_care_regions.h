// DontCare regions as a training rule: KITTI's annotators mark image areas where they labelled
// nothing (objects too far, too small or too crowded to annotate) as DontCare, and the benchmark
// does not count a detection lying mostly inside one as a false positive.  Such an area may
// hold a car nobody labelled, so no negative example (random or mined) is taken there: training
// it as background would teach the model that unlabelled far cars are background.
#pragma once

#include <vector>

#include "pcl_vote3deep/evaluation/box_overlap.h"
#include "pcl_vote3deep/geometry/oriented_box.h"
#include "pcl_vote3deep/kitti/kitti_calibration.h"
#include "pcl_vote3deep/kitti/kitti_label.h"

namespace pcl_vote3deep {

/// The image boxes of the DontCare lines among labels.
std::vector<ImageBox> dontCareRegions(const std::vector<KittiObject>& labels);

/// Whether the image box of a sensor-frame box (projected with calib into a KITTI-sized image,
/// KittiCalibration::projectBoxToImage) lies inside one of regions for at least min_fraction of
/// its own area (the benchmark's DontCare rule: intersection over the detection's area).  A box
/// that does not project into the image is in none.
bool inDontCareRegion(const OrientedBox& box, const KittiCalibration& calib,
                      const std::vector<ImageBox>& regions, double min_fraction = 0.5);

}  // namespace pcl_vote3deep
