// Explicit instantiations of Vote3DeepDetector for the common PCL point types.  Other types:
// define PCL_NO_PRECOMPILE before including the header.
#include "pcl_vote3deep/detection/vote3deep_detector.h"

#include "pcl_vote3deep/detection/impl/vote3deep_detector.hpp"

#define PCL_VOTE3DEEP_INSTANTIATE_DETECTOR(T)                    \
  template class pcl_vote3deep::Vote3DeepDetector<T>;            \
  template std::vector<int> pcl_vote3deep::pointsInDetection<T>( \
      const typename pcl::PointCloud<T>::ConstPtr&, const pcl_vote3deep::Detection&);

PCL_VOTE3DEEP_INSTANTIATE_DETECTOR(pcl::PointXYZ)
PCL_VOTE3DEEP_INSTANTIATE_DETECTOR(pcl::PointXYZI)
PCL_VOTE3DEEP_INSTANTIATE_DETECTOR(pcl::PointXYZRGB)
PCL_VOTE3DEEP_INSTANTIATE_DETECTOR(pcl::PointXYZINormal)
