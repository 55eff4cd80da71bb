// LidarSimulator: ray casting + the sensor's return model -> velodyne cloud.
#include "pcl_vote3deep/simulation/lidar_simulator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pcl_vote3deep {

void SimulatedScan::clear() {
  cloud.clear();
  point_object.clear();
  point_laser.clear();
  object_points.clear();
  rays_cast = 0;
  rays_hit = 0;
}

LidarSimulator::LidarSimulator(const Hdl64eSensor& sensor) : sensor_(sensor) {
  sensor_.rayDirections(dirs_);
  const int steps = sensor_.numAzimuthSteps();
  lasers_.resize(static_cast<std::size_t>(Hdl64eSensor::kNumLasers) * steps);
  for (int l = 0; l < Hdl64eSensor::kNumLasers; ++l)
    std::fill(lasers_.begin() + static_cast<std::ptrdiff_t>(l) * steps,
              lasers_.begin() + static_cast<std::ptrdiff_t>(l + 1) * steps,
              static_cast<std::uint8_t>(l));
}

void LidarSimulator::scan(const RayCaster& caster, const Scene& scene, std::uint64_t noise_seed,
                          SimulatedScan& out) const {
  out.clear();
  out.cloud.reserve(lasers_.size() / 2);
  out.point_object.reserve(lasers_.size() / 2);
  out.point_laser.reserve(lasers_.size() / 2);
  if (scene.sensor_roll == 0.0f && scene.sensor_pitch == 0.0f) {
    castRays(caster, scene, Eigen::Vector3f::Zero(), dirs_, lasers_, noise_seed, out);
    return;
  }
  // Tilted sensor: cast the world-frame directions, report the returns along the sensor-frame
  // ones (p_sensor = R^T p_world = d_sensor * range).
  const Eigen::Matrix3f R = scene.sensorToWorld();
  std::vector<float> world(dirs_.size());
  for (std::size_t i = 0; i < dirs_.size(); i += 3) {
    const Eigen::Vector3f d = R * Eigen::Vector3f(dirs_[i], dirs_[i + 1], dirs_[i + 2]);
    world[i] = d.x();
    world[i + 1] = d.y();
    world[i + 2] = d.z();
  }
  castRaysImpl(caster, scene, Eigen::Vector3f::Zero(), world, dirs_, lasers_, noise_seed, out);
}

void LidarSimulator::castRays(const RayCaster& caster, const Scene& scene,
                              const Eigen::Vector3f& origin, const std::vector<float>& dirs,
                              const std::vector<std::uint8_t>& lasers, std::uint64_t noise_seed,
                              SimulatedScan& out) const {
  castRaysImpl(caster, scene, origin, dirs, dirs, lasers, noise_seed, out);
}

void LidarSimulator::castRaysImpl(const RayCaster& caster, const Scene& scene,
                                  const Eigen::Vector3f& origin, const std::vector<float>& dirs,
                                  const std::vector<float>& out_dirs,
                                  const std::vector<std::uint8_t>& lasers, std::uint64_t noise_seed,
                                  SimulatedScan& out) const {
  const std::size_t n = dirs.size() / 3;
  if (lasers.size() != n)
    throw std::invalid_argument("LidarSimulator::castRays: one laser index per ray expected");
  if (out.object_points.size() < scene.objects.size())
    out.object_points.resize(scene.objects.size(), 0);
  SimRandom rng(noise_seed, 0x5343414Eull /* "SCAN" */, out.rays_cast);
  constexpr std::size_t kChunk = 1024;
  RayHit hits[kChunk];
  const float t_max = sensor_.parameters().max_range * 1.01f;
  for (std::size_t base = 0; base < n; base += kChunk) {
    const std::size_t m = std::min(kChunk, n - base);
    caster.intersect(origin, dirs.data() + 3 * base, m, t_max, hits);
    for (std::size_t k = 0; k < m; ++k) {
      RayHit h = hits[k];
      if (!h.hit()) continue;
      ++out.rays_hit;
      const float* d = dirs.data() + 3 * (base + k);
      const Eigen::Vector3f dir(d[0], d[1], d[2]);
      SensorReturn r;
      // A pulse that passes through glass (no return from the pane) goes on to whatever lies
      // behind it: seats, the far side of the car, the scene beyond -- attenuated by the pane
      // both ways (kPaneTransmission: two-way transmission of tinted automotive glass at 905 nm,
      // ~0.4 one way; more light through the panes lets seat backs return out to 40 m and beyond,
      // while real cabins go dark there -- docs/simulation.md, "Car cabins").  At most 3 panes.
      constexpr float kPaneTransmission = 0.15f;
      float transmission = 1.0f;
      for (int pass = 0; pass < 4 && h.hit(); ++pass) {
        const Material& mat = materialProperties(h.material);
        float albedo = mat.albedo * transmission;
        float reflectance_scale = 1.0f;
        if (!mat.retroreflective && h.material != MaterialId::Glass && h.object >= 0 &&
            static_cast<std::size_t>(h.object) < scene.objects.size()) {
          albedo *= scene.objects[h.object].albedo_scale;
          if (h.material == MaterialId::CarPaint)
            reflectance_scale = scene.objects[h.object].paint_reflectance_scale;
        }
        if (mat.albedo_spread > 0.0f)
          albedo = std::max(0.0f, albedo + mat.albedo_spread * static_cast<float>(rng.normal()));
        const float cos_inc = -h.normal.dot(dir);
        const float t0 = h.t;
        r = sensor_.sampleReturn(mat, albedo, cos_inc, t0, rng, lasers[base + k],
                                 reflectance_scale);
        if (h.material == MaterialId::Foliage) {
          // A crown is a volume: returns come from inside it, and a pulse that misses the
          // leaves goes on (unattenuated) to what lies behind.
          if (r.valid) {
            r.range += sensor_.parameters().foliage_depth *
                       static_cast<float>(-std::log(1.0 - rng.uniform()));
            break;
          }
        } else if (r.valid ||
                   (h.material != MaterialId::Glass && h.material != MaterialId::Window)) {
          break;
        } else {
          transmission *= kPaneTransmission;
        }
        const Eigen::Vector3f from = origin + dir * (t0 + 1e-3f);
        h = caster.intersect(from, dir, t_max - t0);
        h.t += t0 + 1e-3f;
      }
      if (!r.valid) continue;
      pcl::PointXYZI p;
      const float* od = out_dirs.data() + 3 * (base + k);
      p.x = origin.x() + od[0] * r.range;
      p.y = origin.y() + od[1] * r.range;
      p.z = origin.z() + od[2] * r.range;
      p.intensity = r.reflectance;
      out.cloud.push_back(p);
      out.point_object.push_back(h.object);
      out.point_laser.push_back(lasers[base + k]);
      if (h.object >= 0) {
        if (static_cast<std::size_t>(h.object) >= out.object_points.size())
          out.object_points.resize(h.object + 1, 0);
        ++out.object_points[h.object];
      }
    }
  }
  out.rays_cast += n;
}

}  // namespace pcl_vote3deep
