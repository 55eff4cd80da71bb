// VoxelFeatureEstimation: the first stage of Vote3Deep.  A pcl::Filter that discretises a point
// cloud into a sparse grid of cells (default 0.2 m) and computes, per occupied cell, the paper's
// 6 features (occupancy, mean and variance of reflectance, 3 shape factors).  filter() yields the
// cell centroids like pcl::VoxelGrid; computeFeatureGrid() yields the SparseFeatureGrid the
// convolution engine consumes; computeFeatureCloud() yields a PCD-writable VoxelFeature cloud.
#pragma once

#include <pcl/exceptions.h>
#include <pcl/filters/filter.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Core>
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "pcl_vote3deep/engine/sparse_feature_grid.h"
#include "pcl_vote3deep/features/cell_grouping.h"
#include "pcl_vote3deep/features/point_types.h"
#include "pcl_vote3deep/geometry/axis_aligned_box.h"

namespace pcl_vote3deep {

/// Channel order of the feature grids VoxelFeatureEstimation produces.
enum VoxelFeatureChannel : int {
  kOccupancy = 0,          ///< 1 for every stored (occupied) cell
  kIntensityMean = 1,      ///< mean reflectance of the cell's points
  kIntensityVariance = 2,  ///< population variance of the reflectance
  kLinear = 3,             ///< (l1 - l2) / l1
  kPlanar = 4,             ///< (l2 - l3) / l1
  kScatter = 5,            ///< l3 / l1
  kNumVoxelFeatures = 6
};

/// Where computeFeatureCloud places a cell's point.
enum class VoxelFeatureLocation {
  CellCenter,  ///< ((i + 0.5) s, (j + 0.5) s, (k + 0.5) s)
  Centroid     ///< mean of the cell's points
};

/// Throws pcl::BadArgumentException (a pcl::PCLException) naming `where` (e.g.
/// "pcl_vote3deep::Vote3DeepDetector::detect"), the first index of `indices` outside
/// [0, cloud_size) and the cloud's size.  PCL's own filters bound-check their indices; an index
/// past the cloud would read memory that is not the cloud's.
inline void checkIndicesInCloud(const std::string& where, const pcl::Indices& indices,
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

/// What the last filter()/computeFeatureGrid()/computeFeatureCloud() call did.
struct VoxelFeatureStats {
  std::size_t input_points = 0;         ///< points considered (indices_ size)
  std::size_t nonfinite_points = 0;     ///< skipped: non-finite x, y or z
  std::size_t cropped_points = 0;       ///< skipped: outside the crop box
  std::size_t out_of_range_points = 0;  ///< skipped: cell coordinate beyond +-kMaxCellCoord
  std::size_t used_points = 0;          ///< points that went into a cell
  std::size_t occupied_cells = 0;       ///< cells produced
};

/** \brief Vote3Deep voxel feature estimation (a pcl::Filter).
 *
 * Processing, per point p of the input (restricted to the indices if setIndices was called):
 *  1. points with a non-finite coordinate are skipped (checked when !is_dense, like
 *     pcl::VoxelGrid; in a cloud wrongly marked dense they are dropped as out of range);
 *  2. if the crop box is enabled, points outside [min, max] (inclusive, sensor frame) are skipped;
 *  3. p is rotated about the sensor z axis: q = R_z(yaw) p, i.e.
 *     q.x = cos(yaw) p.x - sin(yaw) p.y, q.y = sin(yaw) p.x + cos(yaw) p.y, q.z = p.z
 *     (a positive yaw turns the cloud counter-clockwise seen from above; this is exactly
 *     pcl::transformPointCloud with Eigen::AngleAxisf(yaw, Eigen::Vector3f::UnitZ()));
 *  4. q falls into cell (i, j, k) = (floor(q.x / s), floor(q.y / s), floor(q.z / s)), evaluated
 *     in double precision, s = cell size; cell (i, j, k) spans [i s, (i + 1) s) per axis.
 *
 * Per occupied cell with n points (in the grid frame q, reflectance r = the point's intensity):
 *  - [0] occupancy = 1;
 *  - [1] mean reflectance  = sum(r) / n;
 *  - [2] variance of reflectance = sum((r - mean)^2) / n (population variance; 0 for n = 1);
 *  - [3..5] shape factors from the eigenvalues l1 >= l2 >= l3 >= 0 of the population covariance
 *    C = sum((q - c)(q - c)^T) / n, c = centroid:
 *    c_linear = (l1 - l2) / l1, c_planar = (l2 - l3) / l1, c_scatter = l3 / l1
 *    (they sum to 1).  For n < 3 (no covariance with more than one degree of freedom) and for
 *    l1 = 0 (all points coincide) the three shape factors are defined as 0.
 * Point types without an intensity field (e.g. pcl::PointXYZ) get reflectance features 0.
 * Sums are accumulated in double after centring each cell (two passes over its points), so large
 * coordinates do not cancel.  Cells are output in ascending (i, j, k) order (lexicographic).
 *
 * Points beyond +-kMaxCellCoord cells are dropped and counted (getLastStats()).
 *
 * Implementation (single-threaded, O(n)): one pass over the points computes the cells
 * (branch-free floor with SSE2, the x86-64 baseline, with an exact fallback near cell faces),
 * an LSD radix sort of packed (cell key, point) words groups them by cell, and one pass per cell
 * computes the features.  Typically faster than pcl::VoxelGrid at the same leaf size while
 * computing all 6 features (bench/features_benchmark).
 *
 * Invalid input (no cloud) is reported with PCL_ERROR and yields an empty result, like every PCL
 * filter; invalid parameters are rejected by the setters with std::invalid_argument.  An
 * instance keeps scratch buffers between calls (the detector runs many orientations per frame):
 * use one instance per thread.
 *
 * \code
 * pcl_vote3deep::VoxelFeatureEstimation<pcl::PointXYZI> vfe;
 * vfe.setInputCloud(cloud);
 * vfe.setCellSize(0.2f);
 * vfe.setYaw(M_PI / 4);  // one of the detector's orientations
 * pcl_vote3deep::SparseFeatureGrid grid;
 * vfe.computeFeatureGrid(grid);  // grid.features(): N x 6
 * pcl::PointCloud<pcl::PointXYZI> centroids;
 * vfe.filter(centroids);  // drop-in for pcl::VoxelGrid
 * \endcode
 */
template <typename PointT>
class VoxelFeatureEstimation : public pcl::Filter<PointT> {
 protected:
  using pcl::Filter<PointT>::filter_name_;
  using pcl::Filter<PointT>::getClassName;
  using pcl::Filter<PointT>::input_;
  using pcl::Filter<PointT>::indices_;
  using pcl::Filter<PointT>::initCompute;
  using pcl::Filter<PointT>::deinitCompute;

  using PointCloud = typename pcl::Filter<PointT>::PointCloud;
  using PointCloudPtr = typename PointCloud::Ptr;
  using PointCloudConstPtr = typename PointCloud::ConstPtr;

 public:
  using Ptr = std::shared_ptr<VoxelFeatureEstimation<PointT>>;
  using ConstPtr = std::shared_ptr<const VoxelFeatureEstimation<PointT>>;

  VoxelFeatureEstimation() { filter_name_ = "VoxelFeatureEstimation"; }
  ~VoxelFeatureEstimation() override = default;

  /// Cell edge length in metres (default 0.2, as in the paper).  Throws std::invalid_argument
  /// unless 0 < size < inf.
  void setCellSize(float size);
  float getCellSize() const { return cell_size_; }

  /// Crop box in the sensor frame, applied before the yaw rotation; enables cropping.  Points on
  /// the box's faces are kept.  Throws std::invalid_argument unless min <= max per axis.
  void setCropBox(const Eigen::Vector3f& min_pt, const Eigen::Vector3f& max_pt);
  void getCropBox(Eigen::Vector3f& min_pt, Eigen::Vector3f& max_pt) const {
    min_pt = crop_.min_pt;
    max_pt = crop_.max_pt;
  }
  /// Enables/disables the crop box (disabled by default; setCropBox enables it).
  void setCropEnabled(bool enabled) { crop_enabled_ = enabled; }
  bool getCropEnabled() const { return crop_enabled_; }

  /// Yaw in radians about the sensor z axis; points are rotated by R_z(yaw) before
  /// discretisation (see the class documentation for the sign).  Default 0.
  void setYaw(float yaw);
  float getYaw() const { return yaw_; }

  /// Computes the 6-channel feature grid (see the class documentation).  The grid's cell size
  /// and yaw are set to this estimator's.
  void computeFeatureGrid(SparseFeatureGrid& grid);

  /// Computes one VoxelFeature per occupied cell (same order as computeFeatureGrid), located at
  /// the cell centre or at the centroid of its points, in the grid frame.
  void computeFeatureCloud(pcl::PointCloud<VoxelFeature>& cloud,
                           VoxelFeatureLocation location = VoxelFeatureLocation::CellCenter);

  /// Statistics of the last computation.
  const VoxelFeatureStats& getLastStats() const { return stats_; }

 protected:
  /// One point per occupied cell: x, y, z = centroid of the cell's points in the grid frame,
  /// intensity (if the type has one) = mean intensity, other fields copied from the cell's
  /// first point (lowest input index).  Ordered like computeFeatureGrid's rows.
  void applyFilter(PointCloud& output) override;

 private:
  /// Transforms and crops the input into cells_.pts (the point-type part) and groups the points
  /// by cell (cells_.group, compiled once in the library).  Fills stats_ (all but
  /// occupied_cells).
  void groupPoints();
  /// Mean x, y, z and intensity of cell c's points (its centroid and mean reflectance).
  void cellMean(std::size_t c, double* mean) const;
  /// Computes the 6 features of cell c into f; centroid into cen.
  void cellFeatures(std::size_t c, float* f, double* cen) const;

  float cell_size_ = kDefaultCellSize;
  float yaw_ = 0.0f;
  bool crop_enabled_ = false;
  AxisAlignedBox crop_;
  VoxelFeatureStats stats_;

  // Scratch, reused between calls (the detector runs many orientations per frame).
  using GridPoint = detail::CellGrouping::GridPoint;
  detail::CellGrouping cells_;  // kept points and their grouping by cell
};

}  // namespace pcl_vote3deep

#ifdef PCL_NO_PRECOMPILE
#include "pcl_vote3deep/features/impl/voxel_feature_estimation.hpp"
#endif
