// PointCloud2 conversion: a sensor_msgs/PointCloud2 of any field layout (x, y, z and an
// intensity field, each of any numeric type, in any order, with any padding or further fields)
// into the pcl::PointCloud<pcl::PointXYZI> the detector takes, intensities as sent.  Whether
// they are on the models' scale is the library's rule, not the node's: the detector maps them
// from the cloud's full scale (Vote3DeepDetector::setIntensityScale, detection/intensity_scale.h)
// and refuses a cloud off that scale; DetectorCloud::type_full_scale is what the field's
// datatype proves (typeFullScale, io/scalar_field.h), for
// Vote3DeepDetector::setIntensityFieldScale.
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <sensor_msgs/PointCloud2.h>

#include <stdexcept>
#include <string>

namespace vote3deep_ros {

/// A PointCloud2 that cannot be read; kind() names the kind of problem ("fields", "datatype",
/// "duplicate field", "field offset", "intensity field", "data size"), so the node throttles its
/// log per kind.
class PointCloud2Error : public std::invalid_argument {
 public:
  PointCloud2Error(const std::string& kind, const std::string& what)
      : std::invalid_argument(what), kind_(kind) {}
  const std::string& kind() const { return kind_; }

 private:
  std::string kind_;
};

/// A converted cloud and what was read.
struct DetectorCloud {
  pcl::PointCloud<pcl::PointXYZI>::Ptr cloud;  ///< intensities as sent
  std::string intensity_field;                 ///< the field read as intensity
  /// The full scale the field's datatype implies: 255 for UINT8, 65535 for UINT16, 0 (none)
  /// for any other type.
  float type_full_scale = 0.0f;
  float raw_min = 0.0f, raw_max = 0.0f;  ///< the field's range over the finite points
  std::size_t non_finite = 0;            ///< points with a non-finite coordinate or intensity
};

/// Converts msg (x, y, z and intensity of any datatype, little- or big-endian as msg says;
/// organised clouds keep their width and height), each field read by the library's scalar
/// reader (pcl_vote3deep/io/scalar_field.h, the PCD and PLY readers' too).  The intensity field
/// is `intensity_field`, or when that is empty the best-ranked name of the library's intensity
/// spellings (pcl_vote3deep::intensityFieldRank, as the PCD and PLY readers choose it).  Throws
/// naming the problem: a missing x, y, z or intensity field, a field
/// outside the point or of an unknown datatype, a data size that does not match width, height
/// and row_step, two fields of one name (as the PCD reader refuses repeated names), a datatype
/// sensor_msgs/PointField does not define (1-8).  Throws PointCloud2Error.
DetectorCloud toDetectorCloud(const sensor_msgs::PointCloud2& msg,
                              const std::string& intensity_field = "");

}  // namespace vote3deep_ros
