// FrameSimulator: the whole pipeline for one fully simulated frame -- generate the scene,
// build the Embree scene, scan it with the HDL-64E model and label it for KITTI.  simulate()
// is const and thread-safe, so frames can be produced in parallel.
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstdint>
#include <optional>
#include <vector>

#include "pcl_vote3deep/kitti/kitti_calibration.h"
#include "pcl_vote3deep/kitti/kitti_label.h"
#include "pcl_vote3deep/simulation/kitti_labeler.h"
#include "pcl_vote3deep/simulation/lidar_simulator.h"
#include "pcl_vote3deep/simulation/scene_generator.h"
#include "pcl_vote3deep/simulation/simulation_config.h"

namespace pcl_vote3deep {

/// One finished frame: what goes into velodyne/, label_2/ (calib is the data set's).
struct SimulatedFrame {
  pcl::PointCloud<pcl::PointXYZI> cloud;
  std::vector<KittiObject> labels;
  /// The frame's own calibration when it differs from the data set's (hybrid frames keep their
  /// real background's, which its labels refer to); empty: the writer's.
  std::optional<KittiCalibration> calibration;
  std::size_t rays_cast = 0;
  std::size_t scene_triangles = 0;
};

class FrameSimulator {
 public:
  FrameSimulator(const SimulationConfig& config, const KittiCalibration& calib);

  const SimulationConfig& config() const { return config_; }
  const KittiCalibration& calibration() const { return calib_; }
  const SceneGenerator& sceneGenerator() const { return generator_; }
  const LidarSimulator& lidar() const { return lidar_; }
  const KittiLabeler& labeler() const { return labeler_; }

  /// Frame `frame` of the data set with seed `seed`: identical output for identical inputs.
  SimulatedFrame simulate(std::uint64_t seed, int frame) const;
  /// The same, also returning the scene and the scan (for tests and statistics).
  SimulatedFrame simulate(std::uint64_t seed, int frame, Scene& scene, SimulatedScan& scan) const;

  /// Noise / visibility seeds derived from (seed, frame) -- shared with hybrid frames.
  static std::uint64_t noiseSeed(std::uint64_t seed, int frame);

 private:
  SimulationConfig config_;
  KittiCalibration calib_;
  SceneGenerator generator_;
  LidarSimulator lidar_;
  KittiLabeler labeler_;
};

}  // namespace pcl_vote3deep
