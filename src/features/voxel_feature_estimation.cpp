// Explicit instantiations of VoxelFeatureEstimation for the common PCL point types.  Other types:
// define PCL_NO_PRECOMPILE before including the header (or use
// PCL_VOTE3DEEP_INSTANTIATE_VoxelFeatureEstimation(T) with the impl header in your own .cpp).
#include "pcl_vote3deep/features/voxel_feature_estimation.h"

#include "pcl_vote3deep/features/impl/voxel_feature_estimation.hpp"

template class pcl_vote3deep::VoxelFeatureEstimation<pcl::PointXYZ>;
template class pcl_vote3deep::VoxelFeatureEstimation<pcl::PointXYZI>;
template class pcl_vote3deep::VoxelFeatureEstimation<pcl::PointXYZRGB>;
template class pcl_vote3deep::VoxelFeatureEstimation<pcl::PointXYZINormal>;
