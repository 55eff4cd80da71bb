// pcl_vote3deep::VoxelFeature: the PCL point type of one occupied cell of a Vote3Deep feature
// grid (position + the 6 cell features), so a feature grid can be saved as PCD and inspected in
// any PCL tool (pcl_viewer, CloudCompare, ...).
#pragma once

#include <pcl/point_types.h>
#include <pcl/register_point_struct.h>

namespace pcl_vote3deep {

/** \brief One occupied cell of a feature grid.
 *
 * x, y, z: the cell centre ((i + 0.5) s, (j + 0.5) s, (k + 0.5) s) or the centroid of the cell's
 * points (see VoxelFeatureEstimation::computeFeatureCloud), in the grid frame, i.e. the sensor
 * frame rotated by the estimator's yaw.  The six features are the channels of the
 * SparseFeatureGrid in the same order: occupancy (always 1 for a stored cell), mean and
 * (population) variance of the reflectance, and the shape factors c_linear = (l1 - l2) / l1,
 * c_planar = (l2 - l3) / l1, c_scatter = l3 / l1 of the eigenvalues l1 >= l2 >= l3 of the
 * points' covariance (all three 0 for cells with fewer than 3 points or l1 = 0).
 */
struct EIGEN_ALIGN16 VoxelFeature {
  PCL_ADD_POINT4D;  // x, y, z (+ padding)
  float occupancy;
  float intensity_mean;
  float intensity_variance;
  float c_linear;
  float c_planar;
  float c_scatter;

  VoxelFeature()
      : occupancy(0.0f),
        intensity_mean(0.0f),
        intensity_variance(0.0f),
        c_linear(0.0f),
        c_planar(0.0f),
        c_scatter(0.0f) {
    x = y = z = 0.0f;
    data[3] = 1.0f;
  }
  PCL_MAKE_ALIGNED_OPERATOR_NEW
};

}  // namespace pcl_vote3deep

// clang-format off
POINT_CLOUD_REGISTER_POINT_STRUCT(pcl_vote3deep::VoxelFeature,
                                  (float, x, x)
                                  (float, y, y)
                                  (float, z, z)
                                  (float, occupancy, occupancy)
                                  (float, intensity_mean, intensity_mean)
                                  (float, intensity_variance, intensity_variance)
                                  (float, c_linear, c_linear)
                                  (float, c_planar, c_planar)
                                  (float, c_scatter, c_scatter))
// clang-format on
