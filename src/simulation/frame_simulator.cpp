// FrameSimulator: scene -> Embree -> scan -> labels.
#include "pcl_vote3deep/simulation/frame_simulator.h"

namespace pcl_vote3deep {

FrameSimulator::FrameSimulator(const SimulationConfig& config, const KittiCalibration& calib)
    : config_(config),
      calib_(calib),
      generator_(config.scene, config.sensor.mount_height),
      lidar_(Hdl64eSensor(config.sensor)),
      labeler_(calib, config.labeling) {
  config_.validate();
}

std::uint64_t FrameSimulator::noiseSeed(std::uint64_t seed, int frame) {
  return SimRandom::splitmix(SimRandom::splitmix(seed ^ 0x4E4F495345ull) ^
                             static_cast<std::uint64_t>(frame));
}

SimulatedFrame FrameSimulator::simulate(std::uint64_t seed, int frame) const {
  Scene scene;
  SimulatedScan scan;
  return simulate(seed, frame, scene, scan);
}

SimulatedFrame FrameSimulator::simulate(std::uint64_t seed, int frame, Scene& scene,
                                        SimulatedScan& scan) const {
  scene = generator_.generate(seed, frame);
  RayCaster caster;
  caster.build(scene);
  const std::uint64_t noise = noiseSeed(seed, frame);
  lidar_.scan(caster, scene, noise, scan);
  SimulatedFrame out;
  out.labels = labeler_.label(scene, caster, scan, noise);
  out.cloud = scan.cloud;
  out.rays_cast = scan.rays_cast;
  out.scene_triangles = caster.numTriangles();
  return out;
}

}  // namespace pcl_vote3deep
