// Hard negative mining (paper section V-C): the current model runs as the detector over whole
// training frames, and the highest-scoring false positives of each frame become negatives.
#pragma once

#include <vector>

#include "pcl_vote3deep/engine/model_file.h"
#include "pcl_vote3deep/training/crop_extractor.h"
#include "pcl_vote3deep/training/training_set.h"

namespace pcl_vote3deep {

struct HardNegativeOptions {
  int per_frame = 10;             ///< false positives kept per frame (highest scores)
  float score_threshold = -0.5f;  ///< detector threshold while mining
  /// A detection is false if its bird's-eye-view IoU with every box of the class is below this.
  /// Above the random negatives' 0 it also mines poorly localised detections of real objects
  /// (a car box slid 1.5 m along the car has IoU ~0.5), which teaches the score to peak at the
  /// object's centre.
  double max_overlap = 0.25;
  /// ... and its IoU with every neutral-type box (Van for Car, Person_sitting for Pedestrian)
  /// is below this: a detection on a van is neither right nor wrong for the evaluation.
  /// Detections mostly inside a DontCare region (dont_care_regions.h) are not false either.
  double neutral_max_overlap = 0.25;
  int threads = 0;  ///< detector threads (0: OpenMP default)
};

/// Mines frame `frame_index` of set with model: runs Vote3DeepDetector (the model's bins, the
/// frame's calibration), keeps the per_frame highest-scoring false positives and cuts them as
/// negatives (ExampleSource::kMinedNegative) at their detection centre and bin heading.
/// Throws IoError if the cloud cannot be read.
std::vector<TrainingExample> mineHardNegatives(const Model& model, const TrainingSet& set,
                                               int frame_index, const CropExtractor& extractor,
                                               const HardNegativeOptions& options);

}  // namespace pcl_vote3deep
