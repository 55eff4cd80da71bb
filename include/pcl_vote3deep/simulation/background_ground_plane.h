// BackgroundGroundPlane: the ground of a real scan, found with PCL's sample-consensus plane
// segmentation (pcl::SACSegmentation, SACMODEL_PERPENDICULAR_PLANE, RANSAC), plus a local height
// lookup from the ground inliers so that inserted objects stand on slightly sloped or cambered
// roads.  Used by the hybrid frame generator (objects are placed on it) and by the realism
// statistics (fraction of ground returns).
#pragma once

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <unordered_map>
#include <vector>

namespace pcl_vote3deep {

/// A ground plane n . p + d = 0 with the unit normal pointing up (n.z > 0).
struct GroundPlane {
  Eigen::Vector3f normal{0, 0, 1};
  float d = 1.73f;  ///< KITTI: ground about 1.73 m below the sensor, so d ~ +1.73

  /// Signed height of p above the plane (m).
  float signedDistance(const Eigen::Vector3f& p) const { return normal.dot(p) + d; }
  /// The plane's z at (x, y).
  float heightAt(float x, float y) const {
    return -(normal.x() * x + normal.y() * y + d) / normal.z();
  }
  /// Angle between the normal and the z axis (rad).
  float tilt() const;
};

/// Parameters of the ground search (defaults suit an HDL-64E on KITTI's car).
struct GroundPlaneParameters {
  float distance_threshold = 0.15f;  ///< RANSAC inlier distance (m)
  int max_iterations = 500;          ///< RANSAC iterations
  float max_tilt_deg = 10.0f;        ///< the plane must be within this of horizontal
  /// Only points at least this far below the sensor are ground candidates (m); KITTI's ground
  /// lies 1.73 m below the sensor, so -1.0 m keeps curbs and slopes but no walls or car roofs.
  float candidate_max_z = -1.0f;
  float candidate_min_range = 2.5f;   ///< ignore the recording car's own returns (m)
  float candidate_max_range = 40.0f;  ///< far returns add noise, not information (m)
  /// Points within this height of the plane (or of the local ground) count as ground (m).
  float ground_band = 0.20f;
  float local_radius = 2.0f;  ///< radius of the local height lookup (m)
  int local_min_points = 5;   ///< fewer local inliers: fall back to the plane
};

class BackgroundGroundPlane {
 public:
  using Ptr = std::shared_ptr<BackgroundGroundPlane>;
  using ConstPtr = std::shared_ptr<const BackgroundGroundPlane>;

  BackgroundGroundPlane() = default;
  explicit BackgroundGroundPlane(const GroundPlaneParameters& p) : params_(p) {}

  void setParameters(const GroundPlaneParameters& p) { params_ = p; }
  const GroundPlaneParameters& getParameters() const { return params_; }

  /// Segments the ground of cloud (velodyne frame).  Returns false (and keeps a default plane at
  /// -1.73 m) if no plane with enough inliers was found.  Deterministic: PCL's RANSAC is seeded
  /// with a fixed value.
  bool compute(const pcl::PointCloud<pcl::PointXYZI>& cloud);

  bool valid() const { return valid_; }
  const GroundPlane& plane() const { return plane_; }
  /// Indices (into the input cloud) of the RANSAC inliers.
  const std::vector<int>& inliers() const { return inliers_; }
  /// Indices of every point within ground_band of the local ground height.
  std::vector<int> groundIndices(const pcl::PointCloud<pcl::PointXYZI>& cloud) const;
  /// True for a point within ground_band of the local ground.
  bool isGround(const Eigen::Vector3f& p) const;

  /// Ground height at (x, y): median of the per-cell (1 m grid) median inlier heights of the
  /// cells within local_radius, or the plane's z if those cells hold fewer than
  /// local_min_points inliers.  support (optional) receives that inlier count.
  float localHeight(float x, float y, int* support = nullptr) const;
  /// Number of ground inliers within radius of (x, y).
  int groundSupport(float x, float y, float radius) const;

 private:
  GroundPlaneParameters params_;
  GroundPlane plane_;
  bool valid_ = false;
  std::vector<int> inliers_;
  pcl::PointCloud<pcl::PointXYZ>::Ptr inlier_xy_;  ///< inliers flattened to z = 0
  pcl::PointCloud<pcl::PointXYZ>::Ptr inlier_xyz_;
  std::shared_ptr<pcl::KdTreeFLANN<pcl::PointXYZ>> tree_;
  struct Cell {
    float median_z = 0;
    int count = 0;
  };
  std::unordered_map<std::int64_t, Cell> cells_;  ///< 1 m grid of inlier heights
  static std::int64_t cellKey(int ix, int iy) {
    return (static_cast<std::int64_t>(ix) << 32) ^ static_cast<std::uint32_t>(iy);
  }
};

}  // namespace pcl_vote3deep
