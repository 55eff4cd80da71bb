// Angles: pi and the one wrap used everywhere (labels, detections, orientation bins, ray
// patterns, the simulator).
#pragma once

#include <cmath>

namespace pcl_vote3deep {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;
/// The float pi and 2 pi: float code multiplies by these (never a literal of its own).
constexpr float kPiF = static_cast<float>(kPi);
constexpr float kTwoPiF = static_cast<float>(kTwoPi);

/// Wraps an angle (rad) to [-pi, pi] without loops: exact for any finite input, NaN for
/// non-finite input (never a hang).
inline double wrapAngle(double a) { return std::remainder(a, kTwoPi); }
inline float wrapAngle(float a) {
  return static_cast<float>(std::remainder(static_cast<double>(a), kTwoPi));
}

/// Wraps a float angle in [-pi, 3 pi) (e.g. a point between two azimuths of [-pi, pi] where the
/// turn closes over +-pi) to [-pi, pi] by one subtraction of the float 2 pi, exact in float there
/// (Sterbenz's lemma); float sweeps over a scan use it where wrapAngle's round trip through
/// double would move the last bit.
inline float wrapAngleOnce(float a) { return a > kPiF ? a - kTwoPiF : a; }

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
/// are those turned by multiples of a quarter turn (the velodyne and rectified
/// camera frames of kitti/kitti_calibration.h).
inline double axisOffset(double a) { return std::abs(std::remainder(a, 0.5 * kPi)); }

}  // namespace pcl_vote3deep
