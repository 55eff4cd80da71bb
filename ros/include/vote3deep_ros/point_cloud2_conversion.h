// PointCloud2 conversion: a sensor_msgs/PointCloud2 of any field layout (x, y, z and an
// intensity field, each of any numeric type, in any order, with any padding or further fields)
// into the pcl::PointCloud<pcl::PointXYZI> the detector takes, its intensity brought onto the
// models' scale (KITTI reflectance, [0, 1]).  A cloud whose intensity is not on that scale is
// refused rather than detected on: 0-255 intensity (what most drivers publish) multiplies the
// detections many times over.
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <sensor_msgs/PointCloud2.h>

#include <string>
#include <vector>

namespace vote3deep_ros {

/// The models' intensity scale: KITTI reflectance, in [0, 1].
constexpr float kMaxModelIntensity = 1.0f;

/// How a cloud's intensity is read.
struct IntensityOptions {
  /// The intensity field; empty: the first of intensityFieldNames() the cloud has.
  std::string field;
  /// Intensities are divided by it.  0 means automatic: 1 for a cloud already on the models'
  /// scale, 255 for an 8-bit field or values up to 255, 65535 for a 16-bit field or values up
  /// to 65535.
  double scale = 1.0;
};

/// The intensity field names tried, in order, when IntensityOptions::field is empty.
const std::vector<std::string>& intensityFieldNames();

/// A converted cloud and what was read.
struct DetectorCloud {
  pcl::PointCloud<pcl::PointXYZI>::Ptr cloud;
  std::string intensity_field;           ///< the field read as intensity
  double scale = 1.0;                    ///< what the intensities were divided by
  float raw_min = 0.0f, raw_max = 0.0f;  ///< the field's range over the finite points (as sent)
};

/// Converts msg (x, y, z and intensity; organised clouds keep their width and height).  Throws
/// std::invalid_argument naming the problem: a missing x, y, z or intensity field, a field
/// outside the point, big-endian data, a data size that does not match width, height and
/// row_step, a non-positive scale, or an intensity that still exceeds kMaxModelIntensity after
/// scaling (the message gives the range seen and the scale to set).
DetectorCloud toDetectorCloud(const sensor_msgs::PointCloud2& msg, const IntensityOptions& options);

}  // namespace vote3deep_ros
