// ScoredCell and thresholdScores(): detection candidates from a score grid -- the cells of one
// channel whose score exceeds a threshold, found without materialising the dense volume.
#pragma once

#include <vector>

#include "pcl_vote3deep/engine/sparse_feature_grid.h"

namespace pcl_vote3deep {

/// One output cell and its detection score.
struct ScoredCell {
  CellCoord cell;
  float score = 0.0f;
};

/// Cells of grid whose feature `channel` is > threshold, in row order.  Cells absent from the
/// sparse grid are never returned (the final layer has no ReLU, so absent means "no votes", not
/// "score 0").  Throws std::invalid_argument if channel is out of range.
std::vector<ScoredCell> thresholdScores(const SparseFeatureGrid& grid, int channel,
                                        float threshold);

}  // namespace pcl_vote3deep
