// The point types the libraries are compiled for, as a Boost.Preprocessor sequence in the style
// of PCL's PCL_XYZ_POINT_TYPES, for PCL_INSTANTIATE: every point-type template of the project
// (VoxelFeatureEstimation, Vote3DeepDetector, CameraFrustumFilter) is instantiated for exactly
// these, in one .cpp per class.  Any other type: define PCL_NO_PRECOMPILE before including the
// class's header, which then brings its implementation along.
#pragma once

#include <pcl/point_types.h>

/// Lidar points with and without intensity (intensity-less types get reflectance features 0),
/// colour and normals.
#define PCL_VOTE3DEEP_XYZ_POINT_TYPES \
  (pcl::PointXYZ)(pcl::PointXYZI)(pcl::PointXYZRGB)(pcl::PointXYZINormal)
