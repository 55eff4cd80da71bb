// Explicit instantiations of VoxelFeatureEstimation for the common PCL point types.  Other types:
// define PCL_NO_PRECOMPILE before including the header.
#include "pcl_vote3deep/features/voxel_feature_estimation.h"

#include "pcl_vote3deep/features/impl/voxel_feature_estimation.hpp"

PCL_VOTE3DEEP_INSTANTIATE_VoxelFeatureEstimation(pcl::PointXYZ)
PCL_VOTE3DEEP_INSTANTIATE_VoxelFeatureEstimation(pcl::PointXYZI)
PCL_VOTE3DEEP_INSTANTIATE_VoxelFeatureEstimation(pcl::PointXYZRGB)
PCL_VOTE3DEEP_INSTANTIATE_VoxelFeatureEstimation(pcl::PointXYZINormal)
