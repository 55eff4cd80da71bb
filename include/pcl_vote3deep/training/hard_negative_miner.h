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
  /// A detection is false if its bird's-eye-view IoU with every keep-out box is below this.
  double max_overlap = 0.25;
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
