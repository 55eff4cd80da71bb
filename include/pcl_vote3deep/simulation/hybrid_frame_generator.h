// HybridFrameGenerator: simulated road users inserted into real LiDAR scans ("hybrid frames").
// The ground of the scan is found by RANSAC (BackgroundGroundPlane); objects made by the
// ObjectFactory are placed on it in free space -- ground returns under the footprint, no real
// point inside the (grown) box, no overlap with labelled or already inserted objects -- and every
// laser ray of the scan (BackgroundRayPattern: the rays of the real returns and the recovered
// no-return rays) is re-cast against the inserted meshes with Embree and the simulator's HDL-64E
// return model: a real return behind an inserted surface is removed, the object's returns are
// added, so occlusion and density follow the real sensor's pattern.  Real labels are kept, the
// inserted objects are labelled by the simulator's KittiLabeler exactly like fully simulated
// ones (visibility from the rays: the share of an object's rays not blocked by a real return or
// another inserted object).
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "pcl_vote3deep/kitti/kitti_calibration.h"
#include "pcl_vote3deep/kitti/kitti_label.h"
#include "pcl_vote3deep/simulation/background_free_space.h"
#include "pcl_vote3deep/simulation/background_ground_plane.h"
#include "pcl_vote3deep/simulation/background_ray_pattern.h"
#include "pcl_vote3deep/simulation/frame_simulator.h"
#include "pcl_vote3deep/simulation/scene.h"
#include "pcl_vote3deep/simulation/simulation_config.h"

namespace pcl_vote3deep {

struct HybridParameters {
  int min_objects = 3;  ///< objects inserted per frame, uniform in [min, max]
  int max_objects = 8;
  float min_range = 5.0f;  ///< placement range window (m, sensor to object centre)
  float max_range = 45.0f;
  /// Placement azimuth window |azimuth| <= this (deg).  40 deg keeps the objects inside the
  /// left colour camera's view, the only place KITTI labels objects; 180 places all around.
  float max_abs_azimuth_deg = 40.0f;
  FreeSpaceParameters free_space;  ///< what counts as free space in the scan
  /// Placement needs at least 2x this many rays reaching the object (about this many returns
  /// after the sensor's dropouts); objects that still end with few returns are labelled by the
  /// labeller's rules (DontCare below its min_points), as in fully simulated frames.
  int min_object_returns = 8;
  /// An insertion may hide at most this share of a labelled real object's points.
  float max_hidden_label_fraction = 0.1f;
  int attempts_per_object = 60;
  /// A real return less than this in front of an inserted surface is hidden by it too (ties,
  /// range noise; m).  Real returns farther along a ray that hits an inserted surface are removed.
  float occlusion_tolerance = 0.02f;
  /// Share of vehicles aligned with the road (yaw 0 or pi plus noise); the rest random.
  float aligned_vehicle_fraction = 0.75f;
};

/// One inserted object and what the insertion did.
struct InsertedObject {
  SceneObject object;
  int returns = 0;  ///< returns added on it
  /// Rays taken over by this object: it is their first inserted hit and no real return lies
  /// in front of it.
  int rays_hitting = 0;
  int no_return_rays_hitting = 0;  ///< of those, recovered rays that had no real return
  float visible_fraction = 1.0f;
  std::optional<KittiObject> label;  ///< nullopt: not labelled (outside the camera view, ...)
};

struct HybridFrame {
  SimulatedFrame frame;  ///< cloud and labels (real labels kept, inserted ones appended)
  std::vector<InsertedObject> inserted;
  std::size_t background_points = 0;
  std::size_t removed_points = 0;  ///< real returns hidden by inserted objects
  std::size_t added_points = 0;
  std::size_t rays = 0;  ///< rays re-cast (returns + recovered no-return rays)
  std::size_t no_return_rays = 0;
  GroundPlane ground;
  bool ground_found = false;
  /// Per output point: -1 for a real point, else the index into `inserted`.
  std::vector<int> point_source;
};

class HybridFrameGenerator {
 public:
  HybridFrameGenerator(const SimulationConfig& config = SimulationConfig(),
                       const HybridParameters& params = HybridParameters());

  const SimulationConfig& config() const { return config_; }
  const HybridParameters& parameters() const { return params_; }
  void setRayPatternParameters(const RayPatternParameters& p) { ray_params_ = p; }
  void setGroundParameters(const GroundPlaneParameters& p) { ground_params_ = p; }

  /// Random objects (class mix of the config) inserted into one real scan; reproducible from
  /// (seed, frame).  real_labels may be empty (unlabelled scans); calib is used for the labels.
  HybridFrame generate(const pcl::PointCloud<pcl::PointXYZI>& background,
                       const std::vector<KittiObject>& real_labels, const KittiCalibration& calib,
                       std::uint64_t seed, int frame) const;

  /// Inserts the given objects at their poses (no placement search, no free-space check; z is
  /// taken as given).  For tests and for users who place objects themselves.
  HybridFrame insert(const pcl::PointCloud<pcl::PointXYZI>& background,
                     const std::vector<KittiObject>& real_labels, const KittiCalibration& calib,
                     const std::vector<SceneObject>& objects, std::uint64_t seed, int frame) const;

 private:
  HybridFrame castAndLabel(const pcl::PointCloud<pcl::PointXYZI>& background,
                           const std::vector<KittiObject>& real_labels,
                           const KittiCalibration& calib, const BackgroundRayPattern& pattern,
                           const std::vector<SceneObject>& objects, std::uint64_t seed,
                           int frame) const;

  SimulationConfig config_;
  HybridParameters params_;
  RayPatternParameters ray_params_;
  GroundPlaneParameters ground_params_;
  LidarSimulator lidar_;
};

}  // namespace pcl_vote3deep
