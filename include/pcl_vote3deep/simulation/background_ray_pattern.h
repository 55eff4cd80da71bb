// BackgroundRayPattern: every laser ray of a real scan, recovered from its points and from the
// sensor's pattern.  Each return gives a ray (its direction from the sensor origin, its measured
// range); the rays that produced no return (sky, glass, dark or distant surfaces) are recovered
// from the pattern: the scan is split into laser rings (KITTI's .bin files store the 64 lasers
// one after the other, each sweeping the azimuth once; an unordered cloud is split by elevation),
// each ring's azimuth step and phase are measured, and every empty azimuth slot of a ring becomes
// a no-return ray at the ring's elevation.  Re-casting all of them against inserted meshes gives
// an inserted object its returns even in front of the sky.
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Core>
#include <limits>
#include <vector>

#include "pcl_vote3deep/geometry/angle.h"

namespace pcl_vote3deep {

/// One laser ray of a scan.
struct ScanRay {
  Eigen::Vector3f direction{1, 0, 0};  ///< unit direction from the sensor origin
  /// Measured range (m).  A no-return ray in an open gap (sky, glass, ...) has +infinity; one
  /// in a short gap between two returns (a dropout on a surface) has the nearer neighbour's
  /// range: only something in front of that surface can catch it.
  float range = std::numeric_limits<float>::infinity();
  int point_index = -1;  ///< index of its return in the cloud, -1 for a no-return ray
  int ring = -1;         ///< laser ring (0 = highest elevation)
  bool hasReturn() const { return point_index >= 0; }
};

/// One recovered laser ring.
struct LaserRing {
  float elevation = 0;      ///< far-field elevation (rad): median over returns beyond 20 m
  float azimuth_step = 0;   ///< azimuth increment between firings (rad)
  float azimuth_phase = 0;  ///< slot centres at phase + k * step (rad)
  int returns = 0;          ///< points assigned to the ring
  int slots = 0;            ///< azimuth slots in a full turn
};

struct RayPatternParameters {
  /// Split by the azimuth wrap of an ordered scan (KITTI .bin) when it yields this many rings
  /// or more; otherwise cluster elevations.
  int min_ordered_rings = 16;
  int max_rings = 128;
  /// Elevations used when clustering an unordered cloud: empty = HDL-64E-like automatic
  /// clustering (histogram peaks of far-field elevations).
  std::vector<float> ring_elevations;
  /// Azimuth step (rad) when it cannot be measured; KITTI's 10 Hz HDL-64E scans fire about
  /// every 0.174 deg (~2070 firings per turn, measured on the sample frames' rings).
  float default_azimuth_step = 0.174f * kPiF / 180.0f;
  /// Ignore points closer than this (the recording car's own returns) (m).
  float min_range = 1.0f;
  /// No-return rays are generated only for rings whose returns cover at least this fraction
  /// of the turn (a ring that sees nearly nothing is not a ring).
  float min_ring_coverage = 0.05f;
  /// A gap between neighbouring returns of a ring holds missing firings when it exceeds this
  /// many steps (1.7: the apparent azimuth of a return jitters by a fraction of a step).
  float gap_factor = 1.7f;
  /// Gaps of at most this many missing firings are dropouts on a surface (see ScanRay::range).
  int short_gap_firings = 2;
  /// A no-return ray closer than this many firing steps to a return's direction is dropped.
  float no_return_clearance = 0.6f;
};

class BackgroundRayPattern {
 public:
  BackgroundRayPattern() = default;
  explicit BackgroundRayPattern(const RayPatternParameters& p) : params_(p) {}
  void setParameters(const RayPatternParameters& p) { params_ = p; }
  const RayPatternParameters& getParameters() const { return params_; }

  /// Recovers rings and rays of a scan in the velodyne frame (sensor at the origin).
  void compute(const pcl::PointCloud<pcl::PointXYZI>& cloud);

  /// True if the cloud was split by the ordered-scan wrap (false: elevation clustering).
  bool orderedScan() const { return ordered_; }
  const std::vector<LaserRing>& rings() const { return rings_; }
  /// Ring of every input point (-1: not part of the pattern, e.g. too close).  No-return rays are
  /// recovered only in azimuth sectors (5 deg) where the scan has returns at all.
  const std::vector<int>& pointRing() const { return point_ring_; }
  /// All rays: one per kept return, then the no-return rays.
  const std::vector<ScanRay>& rays() const { return rays_; }
  std::size_t numReturnRays() const { return num_return_rays_; }
  std::size_t numNoReturnRays() const { return rays_.size() - num_return_rays_; }

  /// Unit direction for a ring elevation and an azimuth (rad).
  static Eigen::Vector3f direction(float elevation, float azimuth);

 private:
  void splitOrdered(const pcl::PointCloud<pcl::PointXYZI>& cloud, std::vector<int>& ring) const;
  void splitByElevation(const pcl::PointCloud<pcl::PointXYZI>& cloud, std::vector<int>& ring) const;

  RayPatternParameters params_;
  bool ordered_ = false;
  std::vector<LaserRing> rings_;
  std::vector<int> point_ring_;
  std::vector<ScanRay> rays_;
  std::size_t num_return_rays_ = 0;
};

}  // namespace pcl_vote3deep
