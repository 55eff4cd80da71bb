// KittiBevFrames: KITTI label and result frames as bird's-eye-view frames in the sensor frame
// (evaluation/bev_recall_precision.h), each box turned through its frame's calibration
// (kitti/kitti_box.h), so the analyses of the sensor-frame judging scans (box errors, recall by
// range) run on KITTI frames too.
#pragma once

#include <vector>

#include "pcl_vote3deep/evaluation/bev_recall_precision.h"
#include "pcl_vote3deep/evaluation/kitti_evaluator.h"
#include "pcl_vote3deep/kitti/kitti_benchmark.h"
#include "pcl_vote3deep/kitti/kitti_calibration.h"

namespace pcl_vote3deep {

/// One BevFrame per ground-truth frame: its labels as truths (DontCare regions left out; a truth
/// counts when it lies within `counted` difficulty, kittiWithinDifficulty) and its results as
/// detections (type, score, box), all through calibrations[i].  Throws std::invalid_argument
/// when the three lists differ in length or a results frame's id differs from its ground
/// truth's.
std::vector<BevFrame> kittiBevFrames(const std::vector<FrameLabels>& ground_truth,
                                     const std::vector<FrameLabels>& results,
                                     const std::vector<KittiCalibration>& calibrations,
                                     KittiDifficulty counted = KittiDifficulty::kHard);

}  // namespace pcl_vote3deep
