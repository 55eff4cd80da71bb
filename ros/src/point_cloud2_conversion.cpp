#include "vote3deep_ros/point_cloud2_conversion.h"

#include <sensor_msgs/PointField.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>

#include "pcl_vote3deep/detection/intensity_scale.h"
#include "pcl_vote3deep/io/point_cloud_io.h"
#include "pcl_vote3deep/io/scalar_field.h"

namespace vote3deep_ros {

namespace {

using sensor_msgs::PointField;

/// A field of the message to read: where it lies in a point and its scalar type.
struct FieldReader {
  const PointField* field = nullptr;
  pcl_vote3deep::ScalarType type = pcl_vote3deep::ScalarType::kFloat32;
  explicit operator bool() const { return field != nullptr; }
  /// The field's value in the point at p, its bytes in `order`.
  double read(const std::uint8_t* p, pcl_vote3deep::ByteOrder order) const {
    return pcl_vote3deep::readScalar(p + field->offset, type, order);
  }
};

/// The field called name, or none; throws if it does not fit in a point or has a datatype
/// sensor_msgs/PointField does not define (1-8; PCL's own PCLPointField adds 64-bit integers as
/// 9 and 10, which a PointCloud2 cannot carry).
FieldReader findField(const sensor_msgs::PointCloud2& msg, const std::string& name) {
  for (const PointField& f : msg.fields) {
    if (f.name != name) continue;
    const std::optional<pcl_vote3deep::ScalarType> type =
        f.datatype >= PointField::INT8 && f.datatype <= PointField::FLOAT64
            ? pcl_vote3deep::pointFieldScalarType(f.datatype)
            : std::nullopt;
    if (!type)
      throw PointCloud2Error("datatype", "PointCloud2 field '" + name + "' has unknown datatype " +
                                             std::to_string(f.datatype) +
                                             " (sensor_msgs/PointField: 1-8)");
    if (f.count < 1 || std::size_t(f.offset) + pcl_vote3deep::scalarSize(*type) > msg.point_step)
      throw PointCloud2Error(
          "field offset", "PointCloud2 field '" + name + "' (offset " + std::to_string(f.offset) +
                              ") does not fit in point_step " + std::to_string(msg.point_step));
    return FieldReader{&f, *type};
  }
  return FieldReader();
}

/// Throws if two fields share a name: which one a reader takes would be a guess.
void refuseRepeatedNames(const sensor_msgs::PointCloud2& msg) {
  for (std::size_t i = 0; i < msg.fields.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (msg.fields[i].name == msg.fields[j].name)
        throw PointCloud2Error("duplicate field",
                               "PointCloud2 has two fields named '" + msg.fields[i].name +
                                   "' (offsets " + std::to_string(msg.fields[j].offset) + " and " +
                                   std::to_string(msg.fields[i].offset) + ")");
}

std::string fieldNames(const sensor_msgs::PointCloud2& msg) {
  std::string out;
  for (const PointField& f : msg.fields) out += (out.empty() ? "" : " ") + f.name;
  return out.empty() ? "none" : out;
}

}  // namespace

DetectorCloud toDetectorCloud(const sensor_msgs::PointCloud2& msg,
                              const std::string& intensity_field) {
  const pcl_vote3deep::ByteOrder order = msg.is_bigendian ? pcl_vote3deep::ByteOrder::kBigEndian
                                                          : pcl_vote3deep::ByteOrder::kLittleEndian;
  refuseRepeatedNames(msg);
  const FieldReader fx = findField(msg, "x");
  const FieldReader fy = findField(msg, "y");
  const FieldReader fz = findField(msg, "z");
  if (!fx || !fy || !fz)
    throw PointCloud2Error(
        "fields", "PointCloud2 without x, y and z fields (fields: " + fieldNames(msg) + ")");
  FieldReader fi;
  if (!intensity_field.empty()) {
    fi = findField(msg, intensity_field);
    if (!fi)
      throw PointCloud2Error("intensity field", "PointCloud2 has no intensity field '" +
                                                    intensity_field +
                                                    "' (fields: " + fieldNames(msg) + ")");
  } else {
    int best = -1;
    for (const PointField& f : msg.fields) {
      const int rank = pcl_vote3deep::intensityFieldRank(f.name);
      if (rank >= 0 && (best < 0 || rank < best)) {
        best = rank;
        fi = findField(msg, f.name);
      }
    }
    if (!fi)
      throw PointCloud2Error(
          "intensity field",
          "PointCloud2 has no intensity field (fields: " + fieldNames(msg) +
              "); the models need intensity: name the field with the intensity_field parameter");
  }
  const std::size_t n = static_cast<std::size_t>(msg.width) * msg.height;
  if (n > 0 && (msg.point_step == 0 ||
                static_cast<std::size_t>(msg.row_step) < msg.width * std::size_t(msg.point_step) ||
                msg.data.size() < static_cast<std::size_t>(msg.row_step) * msg.height))
    throw PointCloud2Error("data size", "PointCloud2 data (" + std::to_string(msg.data.size()) +
                                            " bytes) does not hold " + std::to_string(msg.width) +
                                            " x " + std::to_string(msg.height) +
                                            " points of row_step " + std::to_string(msg.row_step) +
                                            ", point_step " + std::to_string(msg.point_step));

  DetectorCloud out;
  out.intensity_field = fi.field->name;
  out.cloud.reset(new pcl::PointCloud<pcl::PointXYZI>);
  pcl::PointCloud<pcl::PointXYZI>& cloud = *out.cloud;
  cloud.resize(n);
  cloud.width = msg.width;
  cloud.height = msg.height;
  cloud.is_dense = false;
  float lo = std::numeric_limits<float>::infinity(), hi = -lo;
  for (std::uint32_t r = 0; r < msg.height; ++r) {
    const std::uint8_t* row = msg.data.data() + static_cast<std::size_t>(r) * msg.row_step;
    for (std::uint32_t c = 0; c < msg.width; ++c) {
      const std::uint8_t* p = row + static_cast<std::size_t>(c) * msg.point_step;
      pcl::PointXYZI& q = cloud[static_cast<std::size_t>(r) * msg.width + c];
      q.x = static_cast<float>(fx.read(p, order));
      q.y = static_cast<float>(fy.read(p, order));
      q.z = static_cast<float>(fz.read(p, order));
      q.intensity = static_cast<float>(fi.read(p, order));
      if (std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z) &&
          std::isfinite(q.intensity)) {
        lo = std::min(lo, q.intensity);
        hi = std::max(hi, q.intensity);
      } else {
        ++out.non_finite;
      }
    }
  }
  if (hi < lo) lo = hi = 0.0f;  // no finite point
  out.raw_min = lo;
  out.raw_max = hi;
  out.type_full_scale = pcl_vote3deep::typeFullScale(fi.type);
  return out;
}

}  // namespace vote3deep_ros
