// The class's fixed box from its training labels: per dimension the 95th percentile of the
// ground-truth boxes (paper section III), the size the detector reports and the receptive field
// the network is built for.
#pragma once

#include <vector>

#include "pcl_vote3deep/engine/paper_models.h"
#include "pcl_vote3deep/geometry/oriented_box.h"

namespace pcl_vote3deep {

/// Per dimension (length, width, height independently) the nearest-rank percentile of boxes:
/// the value at rank ceil(p / 100 * n) of the sorted sizes.  Throws std::invalid_argument for no
/// boxes or p outside (0, 100].
ObjectBox percentileClassBox(const std::vector<OrientedBox>& boxes, double percentile = 95.0);

}  // namespace pcl_vote3deep
