// Hdl64eSensor: a Velodyne HDL-64E as mounted on the KITTI recording car -- the 64 laser
// directions (KITTI's vertical layout plus small per-laser calibration offsets), the 360 degree
// firing pattern, and the return model (range noise, dropouts with range / grazing incidence /
// low reflectivity / glass, reflectance from albedo, incidence and range).  Every constant is
// documented with its source in SensorParameters.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "pcl_vote3deep/simulation/material.h"
#include "pcl_vote3deep/simulation/sim_random.h"

namespace pcl_vote3deep {

struct SensorParameters {
  /// Height of the sensor above the ground: 1.73 m (KITTI setup page,
  /// cvlibs.net/datasets/kitti/setup.php).
  float mount_height = 1.73f;
  /// Firings per laser and revolution.  The HDL-64E S2 fires ~1.333 M points/s (manual;
  /// KITTI's setup page: "~1.3 million points/second") over 64 lasers: at 10 Hz that is
  /// 1.333e6 / 64 / 10 = 2083 firings per laser and turn (0.173 deg), which is what the real
  /// sample shows (its rings hold at most ~2040 points; KITTI range images are 64 x 2048).  The
  /// "0.09 deg" of the setup page is the device's resolution at 5 Hz.
  int azimuth_steps = 2083;
  /// Upper block: 32 lasers from +2.0 deg down to -8.33 deg, ~1/3 deg apart; lower block:
  /// 32 lasers from -8.83 deg down to -24.9 deg, ~1/2 deg apart (HDL-64E S2 manual: 26.9 deg
  /// vertical field of view, +2 to -24.9 deg; block spacing from its calibration file; checked
  /// against the rings of data/kitti_sample).
  float upper_top_deg = 2.0f, upper_bottom_deg = -8.33f;
  float lower_top_deg = -8.83f, lower_bottom_deg = -24.9f;
  /// Per-laser calibration offsets (seeded by calibration_seed): elevation / azimuth sigma.
  float elevation_offset_sigma_deg = 0.03f;
  float azimuth_offset_sigma_deg = 0.15f;
  /// Range limits: 120 m (KITTI setup page), ~0.9 m minimum (HDL-64E manual).
  float max_range = 120.0f;
  float min_range = 0.9f;
  /// Range noise sigma.  The device's "2 cm distance accuracy" (KITTI setup page) is for a
  /// calibration target; 3 cm (beam footprint on uneven surfaces, the car's motion during a
  /// turn) matches the planarity of the real frames' cells (c_planar histogram, data/).
  float range_noise_sigma = 0.03f;
  /// Detection model: a diffuse target of albedo a at incidence angle th returns with
  /// probability p = return_probability * (1 - base_dropout) / (1 + (r / R)^4), where
  /// R = half_detection_range * sqrt(2 a cos(th)^detection_incidence_exponent) is the range of
  /// 50% detection (R = half_detection_range for a = 0.5 at normal incidence).  HDL-64E manual:
  /// ~50 m for 10% pavement, 120 m for 80% cars/foliage.  The exponent (< 1: the received power
  /// of a real beam footprint falls slower than Lambert's cosine at grazing incidence) and R are
  /// fitted to the real frames in data/ (kitti_sample + kitti_extra): 19-36 % of their returns
  /// at 30-80 m are ground, and 4.7 % of all returns lie beyond 40 m.
  float half_detection_range = 85.0f;
  float detection_incidence_exponent = 0.1f;
  /// Incidence cutoff: no return beyond this angle from the surface normal (deg).  KITTI's flat
  /// road still returns at 40-70 m (87.5-88.6 deg); 86 deg would end the ground at 25 m.
  float grazing_cutoff_deg = 88.5f;
  /// Random dropout independent of the target (lost packets, sun, etc.).
  float base_dropout = 0.03f;
  /// Reflectance model: r = gain * a * cos^incidence_exponent * exp(-(range / falloff)^power)
  /// + N(0, reflectance_noise), clamped to 0..1; retro-reflectors return 0.85-1.0 up close.
  /// Fitted to data/ (kitti_sample + kitti_extra): mean ~0.25-0.3 within 30 m, 0.16 at 30-40 m,
  /// 0.1 at 40-50 m, ~0.05 at 50-60 m; KITTI's channel depends little on incidence.
  float reflectance_gain = 1.0f;
  float incidence_exponent = 0.15f;
  float reflectance_falloff_range = 40.0f;
  float reflectance_falloff_power = 3.0f;
  float reflectance_noise = 0.04f;
  /// Per-laser reflectance calibration (seeded by calibration_seed): laser l reports
  /// gain_l * r + offset_l, with gain_l = exp(N(0, laser_gain_sigma)) and offset_l =
  /// N(laser_offset_mean, laser_offset_sigma).  KITTI's lasers differ much: within 20 m the share
  /// of returns below 0.05 ranges from 3 % to 32 % between the rings of data/ (kitti_sample +
  /// kitti_extra), overall 12 %; the values are fitted to that share and to the reflectance
  /// histogram of the real frames' cells.
  float laser_gain_sigma = 0.2f;
  float laser_offset_mean = -0.05f;
  float laser_offset_sigma = 0.06f;
  /// Foliage is a volume, not a surface: a pulse that does not return from a leaf goes on
  /// through the crown, and a return lies up to Exp(foliage_depth) behind the mesh surface.
  float foliage_depth = 0.25f;
  /// Seed of the per-laser calibration offsets (one "unit" of the sensor).
  std::uint64_t calibration_seed = 64;
};

/// The outcome of one pulse hitting a surface.
struct SensorReturn {
  bool valid = false;
  float range = 0.0f;        ///< measured range (m), noise included
  float reflectance = 0.0f;  ///< 0..1
};

class Hdl64eSensor {
 public:
  static constexpr int kNumLasers = 64;

  explicit Hdl64eSensor(const SensorParameters& params = SensorParameters());

  const SensorParameters& parameters() const { return params_; }
  int numAzimuthSteps() const { return params_.azimuth_steps; }
  int numRays() const { return kNumLasers * params_.azimuth_steps; }

  /// Nominal elevation of laser i (0 = top), radians, without calibration offsets.
  float nominalElevation(int laser) const;
  /// Elevation and azimuth offset of laser i including its calibration offset (radians).
  float laserElevation(int laser) const { return elevation_[laser]; }
  float laserAzimuthOffset(int laser) const { return azimuth_offset_[laser]; }
  /// Unit direction (velodyne frame) of laser i at firing step s.
  Eigen::Vector3f rayDirection(int laser, int step) const;
  /// Fills dir_xyz (3 floats per ray, laser-major: ray = laser * steps + step).
  void rayDirections(std::vector<float>& dir_xyz) const;
  /// The laser whose elevation is nearest to the given elevation (radians).
  int nearestLaser(float elevation) const;

  /// Probability that a pulse returns from a surface (albedo, cosine of incidence, range,
  /// material); 0 beyond range limits or the grazing cutoff.
  float detectionProbability(const Material& material, float albedo, float cos_incidence,
                             float range) const;
  /// Noise-free expected reflectance in 0..1.
  float expectedReflectance(const Material& material, float albedo, float cos_incidence,
                            float range) const;
  /// Samples the return of a pulse that hit a surface at true range `range`.
  /// laser >= 0 applies that laser's reflectance calibration.  reflectance_scale multiplies
  /// the reported reflectance (after noise and calibration, so a dark paint reports ~0), not
  /// the return probability.
  SensorReturn sampleReturn(const Material& material, float albedo, float cos_incidence,
                            float range, SimRandom& rng, int laser = -1,
                            float reflectance_scale = 1.0f) const;
  /// Reflectance calibration of laser i: reported = gain * r + offset.
  float laserReflectanceGain(int laser) const { return refl_gain_[laser]; }
  float laserReflectanceOffset(int laser) const { return refl_offset_[laser]; }

 private:
  SensorParameters params_;
  std::array<float, kNumLasers> elevation_{};
  std::array<float, kNumLasers> azimuth_offset_{};
  std::array<float, kNumLasers> refl_gain_{};
  std::array<float, kNumLasers> refl_offset_{};
};

}  // namespace pcl_vote3deep
