// Hdl64eSensor: laser layout and return model (constants documented in hdl64e_sensor.h).
#include "pcl_vote3deep/simulation/hdl64e_sensor.h"

#include <algorithm>
#include <cmath>

#include "pcl_vote3deep/geometry/angle.h"

namespace pcl_vote3deep {

namespace {
constexpr float kDegToRad = kPiF / 180.0f;
}

Hdl64eSensor::Hdl64eSensor(const SensorParameters& params) : params_(params) {
  if (params_.azimuth_steps < 1) params_.azimuth_steps = 1;
  SimRandom rng(params_.calibration_seed, 0x4C415345ull /* "LASE" */);
  for (int i = 0; i < kNumLasers; ++i) {
    elevation_[i] = nominalElevation(i) + static_cast<float>(rng.normal()) *
                                              params_.elevation_offset_sigma_deg * kDegToRad;
    azimuth_offset_[i] =
        static_cast<float>(rng.normal()) * params_.azimuth_offset_sigma_deg * kDegToRad;
  }
  // Drawn from their own stream, so the geometric calibration above stays as it was.
  SimRandom refl(params_.calibration_seed, 0x5245464Cull /* "REFL" */);
  for (int i = 0; i < kNumLasers; ++i) {
    refl_gain_[i] = std::exp(static_cast<float>(refl.normal()) * params_.laser_gain_sigma);
    refl_offset_[i] =
        params_.laser_offset_mean + static_cast<float>(refl.normal()) * params_.laser_offset_sigma;
  }
}

float Hdl64eSensor::nominalElevation(int laser) const {
  laser = std::clamp(laser, 0, kNumLasers - 1);
  const int half = kNumLasers / 2;
  float deg;
  if (laser < half) {
    deg = params_.upper_top_deg + (params_.upper_bottom_deg - params_.upper_top_deg) *
                                      static_cast<float>(laser) / static_cast<float>(half - 1);
  } else {
    deg = params_.lower_top_deg + (params_.lower_bottom_deg - params_.lower_top_deg) *
                                      static_cast<float>(laser - half) /
                                      static_cast<float>(half - 1);
  }
  return deg * kDegToRad;
}

Eigen::Vector3f Hdl64eSensor::rayDirection(int laser, int step) const {
  const float az =
      2.0f * kPiF * static_cast<float>(step) / static_cast<float>(params_.azimuth_steps) +
      azimuth_offset_[laser];
  const float el = elevation_[laser];
  return Eigen::Vector3f(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
}

void Hdl64eSensor::rayDirections(std::vector<float>& dir_xyz) const {
  const int steps = params_.azimuth_steps;
  dir_xyz.resize(static_cast<std::size_t>(3) * kNumLasers * steps);
  std::size_t k = 0;
  for (int l = 0; l < kNumLasers; ++l)
    for (int s = 0; s < steps; ++s) {
      const Eigen::Vector3f d = rayDirection(l, s);
      dir_xyz[k++] = d.x();
      dir_xyz[k++] = d.y();
      dir_xyz[k++] = d.z();
    }
}

int Hdl64eSensor::nearestLaser(float elevation) const {
  int best = 0;
  float best_d = 1e9f;
  for (int i = 0; i < kNumLasers; ++i) {
    const float d = std::abs(elevation_[i] - elevation);
    if (d < best_d) {
      best_d = d;
      best = i;
    }
  }
  return best;
}

float Hdl64eSensor::detectionProbability(const Material& material, float albedo,
                                         float cos_incidence, float range) const {
  if (range > params_.max_range || range < params_.min_range) return 0.0f;
  cos_incidence = std::abs(cos_incidence);
  if (cos_incidence < std::cos(params_.grazing_cutoff_deg * kDegToRad)) return 0.0f;
  float effective = albedo * std::pow(cos_incidence, params_.detection_incidence_exponent);
  if (material.retroreflective) effective = std::max(effective, 0.8f);
  effective = std::max(effective, 1e-4f);
  const float r50 = params_.half_detection_range * std::sqrt(2.0f * effective);
  const float q = range / r50;
  const float q2 = q * q;
  return material.return_probability * (1.0f - params_.base_dropout) / (1.0f + q2 * q2);
}

float Hdl64eSensor::expectedReflectance(const Material& material, float albedo, float cos_incidence,
                                        float range) const {
  const float falloff = std::exp(
      -std::pow(range / params_.reflectance_falloff_range, params_.reflectance_falloff_power));
  if (material.retroreflective) return std::clamp(0.98f * std::pow(falloff, 0.3f), 0.0f, 1.0f);
  const float c = std::max(std::abs(cos_incidence), 1e-3f);
  const float r =
      params_.reflectance_gain * albedo * std::pow(c, params_.incidence_exponent) * falloff;
  return std::clamp(r, 0.0f, 1.0f);
}

SensorReturn Hdl64eSensor::sampleReturn(const Material& material, float albedo, float cos_incidence,
                                        float range, SimRandom& rng, int laser,
                                        float reflectance_scale) const {
  SensorReturn ret;
  const float p = detectionProbability(material, albedo, cos_incidence, range);
  if (p <= 0.0f || rng.uniform() >= p) return ret;
  ret.range = range + static_cast<float>(rng.normal()) * params_.range_noise_sigma;
  if (ret.range <= params_.min_range || ret.range > params_.max_range) return ret;
  float r = expectedReflectance(material, albedo, cos_incidence, range);
  if (material.retroreflective) r -= 0.1f * static_cast<float>(rng.uniform());
  r += static_cast<float>(rng.normal()) * params_.reflectance_noise;
  if (laser >= 0 && laser < kNumLasers) r = refl_gain_[laser] * r + refl_offset_[laser];
  r *= reflectance_scale;
  // KITTI stores reflectance with 0.01 resolution.
  ret.reflectance = std::round(std::clamp(r, 0.0f, 1.0f) * 100.0f) / 100.0f;
  ret.valid = true;
  return ret;
}

}  // namespace pcl_vote3deep
