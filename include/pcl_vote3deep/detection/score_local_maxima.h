// scoreLocalMaxima: the first, cheap step of duplicate pruning -- of the cells above threshold in
// one orientation's score grid, keep those whose score is a maximum of their 3 x 3 x 3
// neighbourhood.  A cell beside a higher-scoring one would give a box shifted by one cell, which
// box NMS removes anyway (one cell = 0.2 m shifts a car box by a fraction of its size), so this
// changes little in the result and cuts the candidates NMS has to compare pairwise.
#pragma once

#include <vector>

#include "pcl_vote3deep/engine/score_threshold.h"

namespace pcl_vote3deep {

/// The cells of `cells` (unique coordinates) that no 26-neighbour in `cells` beats: a neighbour
/// beats a cell if its score is higher, or equal with a smaller packed coordinate (so a plateau
/// keeps exactly one cell).  Order of `cells` is kept.
std::vector<ScoredCell> scoreLocalMaxima(const std::vector<ScoredCell>& cells);

}  // namespace pcl_vote3deep
