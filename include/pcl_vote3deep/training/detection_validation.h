// Validation of a class model during training: the detector on whole validation frames, scored
// by the project's KITTI evaluator (image-plane 2D and 3D AP, moderate difficulty, 11-point as
// in the paper, 40-point too).
#pragma once

#include <string>
#include <vector>

#include "pcl_vote3deep/engine/model_file.h"
#include "pcl_vote3deep/evaluation/kitti_evaluator.h"
#include "pcl_vote3deep/training/training_set.h"

namespace pcl_vote3deep {

struct ValidationResult {
  bool valid = false;  ///< false if the class has no countable ground truth in the set
  double ap_image = 0, ap_bev = 0, ap_3d = 0;  ///< moderate, 11-point, percent
  double ap40_image = 0, ap40_3d = 0;          ///< moderate, 40-point, percent
  /// Moderate 11-point image-plane AP sampled at actual recall levels (KittiApResult::
  /// ap_11_recall): the meaningful figure for sets with under 40 objects of the class.
  double ap_image_recall = 0;
  /// Moderate 11-point AP with the loose overlaps (0.5 Car / 0.25 others; the easier variant of
  /// 3D detection papers): fixed-size boxes rarely reach 0.7 3D IoU with smaller cars.
  double ap_image_loose = 0, ap_3d_loose = 0;
  int n_gt = 0, n_detections = 0;
  /// Precision-recall curve of the image-plane moderate AP (for plots).
  std::vector<double> recall, precision;
};

struct ValidationOptions {
  float score_threshold = -0.5f;  ///< detector threshold
  int max_detections = 100;       ///< per frame after NMS
  int threads = 0;
};

/// The detector's result lines on every frame of set (the camera's view of each frame, at most
/// options.max_detections in the image per frame) beside the frames' labels, frame for frame,
/// keyed "<folder index>/<id>": what validateModel evaluates, for evaluations of their own
/// (e.g. with bootstrap intervals).  Throws IoError for an unreadable cloud.
void detectValidationFrames(const Model& model, const TrainingSet& set,
                            const ValidationOptions& options, std::vector<FrameLabels>& labels,
                            std::vector<FrameLabels>& results);

/// Runs model over every frame of set and evaluates.  Only Car, Pedestrian and Cyclist have
/// KITTI metrics: throws std::invalid_argument for another class.
ValidationResult validateModel(const Model& model, const TrainingSet& set,
                               const ValidationOptions& options);

}  // namespace pcl_vote3deep
