// Explicit instantiations of Vote3DeepDetector and pointsInDetection (see point_type_lists.h).
#include "pcl_vote3deep/detection/vote3deep_detector.h"

#include <pcl/impl/instantiate.hpp>

#include "pcl_vote3deep/detection/impl/vote3deep_detector.hpp"
#include "pcl_vote3deep/point_type_lists.h"

PCL_INSTANTIATE(Vote3DeepDetector, PCL_VOTE3DEEP_XYZ_POINT_TYPES)
PCL_INSTANTIATE(pointsInDetection, PCL_VOTE3DEEP_XYZ_POINT_TYPES)
