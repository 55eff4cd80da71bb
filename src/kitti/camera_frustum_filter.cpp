// Explicit instantiations of CameraFrustumFilter (see point_type_lists.h).
#include "pcl_vote3deep/kitti/camera_frustum_filter.h"

#include <pcl/impl/instantiate.hpp>

#include "pcl_vote3deep/kitti/impl/camera_frustum_filter.hpp"
#include "pcl_vote3deep/point_type_lists.h"

PCL_INSTANTIATE(CameraFrustumFilter, PCL_VOTE3DEEP_XYZ_POINT_TYPES)
