// LidarSimulator: one revolution of an Hdl64eSensor in a scene -- casts every laser firing
// through a RayCaster and turns the hits into a KITTI-like velodyne cloud (x, y, z,
// reflectance), remembering which scene object each point came from.  Also casts arbitrary
// ray sets (e.g. the rays recovered from a real scan, for hybrid frames).
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstdint>
#include <vector>

#include "pcl_vote3deep/simulation/hdl64e_sensor.h"
#include "pcl_vote3deep/simulation/ray_caster.h"
#include "pcl_vote3deep/simulation/scene.h"

namespace pcl_vote3deep {

struct SimulatedScan {
  pcl::PointCloud<pcl::PointXYZI> cloud;  ///< velodyne frame, reflectance in intensity (0..1)
  std::vector<int> point_object;          ///< per point: scene object index
  std::vector<std::uint8_t> point_laser;  ///< per point: laser (ring) index, 0 = top
  std::vector<int> object_points;         ///< per scene object: number of returns
  std::size_t rays_cast = 0;
  std::size_t rays_hit = 0;  ///< rays that hit geometry (returned or dropped)
  void clear();
};

class LidarSimulator {
 public:
  explicit LidarSimulator(const Hdl64eSensor& sensor = Hdl64eSensor());

  const Hdl64eSensor& sensor() const { return sensor_; }

  /// Full revolution from the sensor origin (0, 0, 0), tilted by the scene's sensor roll/pitch
  /// (points in the velodyne frame).  caster must hold the scene built with
  /// RayCaster::build(scene) (ids = object indices).  noise_seed drives range noise and
  /// dropouts.
  void scan(const RayCaster& caster, const Scene& scene, std::uint64_t noise_seed,
            SimulatedScan& out) const;

  /// Casts the given rays (3 floats per unit direction, one laser index per ray) from origin
  /// and appends the returns to out (object ids as given to the caster; object_points is
  /// resized to cover them).  The return model is the sensor's.  albedo_scale(object id) is
  /// looked up in `scene` when the id is a valid index, else 1.
  void castRays(const RayCaster& caster, const Scene& scene, const Eigen::Vector3f& origin,
                const std::vector<float>& dirs, const std::vector<std::uint8_t>& lasers,
                std::uint64_t noise_seed, SimulatedScan& out) const;

 private:
  void castRaysImpl(const RayCaster& caster, const Scene& scene, const Eigen::Vector3f& origin,
                    const std::vector<float>& dirs, const std::vector<float>& out_dirs,
                    const std::vector<std::uint8_t>& lasers, std::uint64_t noise_seed,
                    SimulatedScan& out) const;

  Hdl64eSensor sensor_;
  std::vector<float> dirs_;
  std::vector<std::uint8_t> lasers_;
};

}  // namespace pcl_vote3deep
