// The binary form of a TrainingExample: mined negatives in checkpoints (without their points:
// resume() cuts them again from their frames) and gathered between MPI processes (with them).
#pragma once

#include "pcl_vote3deep/engine/byte_stream.h"
#include "pcl_vote3deep/training/crop_extractor.h"
#include "pcl_vote3deep/training/training_set.h"

namespace pcl_vote3deep {

void putExample(ByteWriter& w, const TrainingExample& e, bool with_points);
TrainingExample getExample(ByteReader<TrainingDataError>& r, bool with_points);

}  // namespace pcl_vote3deep
