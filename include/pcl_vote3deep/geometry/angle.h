// Angles: the one wrap used everywhere (labels, detections, orientation bins, ray patterns).
#pragma once

#include <cmath>

namespace pcl_vote3deep {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;

/// Wraps an angle (rad) to [-pi, pi] without loops: exact for any finite input, NaN for
/// non-finite input (never a hang).
inline double wrapAngle(double a) { return std::remainder(a, kTwoPi); }
inline float wrapAngle(float a) {
  return static_cast<float>(std::remainder(static_cast<double>(a), kTwoPi));
}

/// Wraps an angle to [0, period) (e.g. period = pi for headings that are symmetric under a
/// half turn).
inline double wrapAnglePositive(double a, double period = kTwoPi) {
  double r = std::fmod(a, period);
  if (r < 0) r += period;
  if (r >= period) r = 0.0;  // -tiny + period rounds up to period
  return r;
}

/// Angle (rad) from a heading to the nearest of the four axis directions, in [0, pi / 4]: how
/// far a car is turned from the sensor's (and a straight road's) axes, in any frame whose axes
/// are those turned by multiples of a quarter turn (KITTI's velodyne and rectified camera frames).
inline double axisOffset(double a) { return std::abs(std::remainder(a, 0.5 * kPi)); }

}  // namespace pcl_vote3deep
