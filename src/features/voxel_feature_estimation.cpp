// Explicit instantiations of VoxelFeatureEstimation (see point_type_lists.h).  Other types:
// define PCL_NO_PRECOMPILE before including the header.
#include "pcl_vote3deep/features/voxel_feature_estimation.h"

#include <pcl/impl/instantiate.hpp>

#include "pcl_vote3deep/features/impl/voxel_feature_estimation.hpp"
#include "pcl_vote3deep/point_type_lists.h"

PCL_INSTANTIATE(VoxelFeatureEstimation, PCL_VOTE3DEEP_XYZ_POINT_TYPES)
