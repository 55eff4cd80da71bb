// Explicit instantiations of VoxelFeatureEstimation (see point_type_lists.h).  Other types:
// define PCL_NO_PRECOMPILE before including the header.
#include "pcl_vote3deep/features/voxel_feature_estimation.h"

#include <pcl/exceptions.h>

#include <algorithm>
#include <pcl/impl/instantiate.hpp>

#include "pcl_vote3deep/features/impl/voxel_feature_estimation.hpp"
#include "pcl_vote3deep/point_type_lists.h"

namespace pcl_vote3deep {

void checkIndicesInCloud(const std::string& where, const pcl::Indices& indices,
                         std::size_t cloud_size) {
  const auto bad = std::find_if(indices.begin(), indices.end(), [&](pcl::index_t i) {
    return i < 0 || static_cast<std::size_t>(i) >= cloud_size;
  });
  if (bad == indices.end()) return;
  throw pcl::BadArgumentException(
      "[" + where + "] index " + std::to_string(*bad) + " (position " +
          std::to_string(bad - indices.begin()) +
          " of setIndices()) is outside the input cloud of " + std::to_string(cloud_size) +
          " points (valid: 0 to " +
          (cloud_size ? std::to_string(cloud_size - 1) : std::string("none")) + ")",
      nullptr, "pcl_vote3deep::checkIndicesInCloud");
}

}  // namespace pcl_vote3deep

PCL_INSTANTIATE(VoxelFeatureEstimation, PCL_VOTE3DEEP_XYZ_POINT_TYPES)
