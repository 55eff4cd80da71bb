#include "vote3deep_ros/point_cloud2_conversion.h"

#include <sensor_msgs/PointField.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "pcl_vote3deep/detection/intensity_scale.h"
#include "pcl_vote3deep/io/point_cloud_io.h"

namespace vote3deep_ros {

namespace {

using sensor_msgs::PointField;

/// Bytes of one element of a PointField datatype; 0 for an unknown one.
std::size_t datatypeSize(std::uint8_t datatype) {
  switch (datatype) {
    case PointField::INT8:
    case PointField::UINT8:
      return 1;
    case PointField::INT16:
    case PointField::UINT16:
      return 2;
    case PointField::INT32:
    case PointField::UINT32:
    case PointField::FLOAT32:
      return 4;
    case PointField::FLOAT64:
      return 8;
    default:
      return 0;
  }
}

template <typename T>
double readAs(const std::uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return static_cast<double>(v);
}

/// One field of a point, whatever its datatype (checked by findField).
double readField(const std::uint8_t* p, std::uint8_t datatype) {
  switch (datatype) {
    case PointField::INT8:
      return readAs<std::int8_t>(p);
    case PointField::UINT8:
      return readAs<std::uint8_t>(p);
    case PointField::INT16:
      return readAs<std::int16_t>(p);
    case PointField::UINT16:
      return readAs<std::uint16_t>(p);
    case PointField::INT32:
      return readAs<std::int32_t>(p);
    case PointField::UINT32:
      return readAs<std::uint32_t>(p);
    case PointField::FLOAT32:
      return readAs<float>(p);
    default:
      return readAs<double>(p);
  }
}

/// The field called name, or nullptr; throws if it does not fit in a point or has an unknown
/// datatype.
const PointField* findField(const sensor_msgs::PointCloud2& msg, const std::string& name) {
  for (const PointField& f : msg.fields) {
    if (f.name != name) continue;
    const std::size_t size = datatypeSize(f.datatype);
    if (size == 0)
      throw std::invalid_argument("PointCloud2 field '" + name + "' has unknown datatype " +
                                  std::to_string(f.datatype));
    if (f.count < 1 || f.offset + size > msg.point_step)
      throw std::invalid_argument("PointCloud2 field '" + name + "' (offset " +
                                  std::to_string(f.offset) + ") does not fit in point_step " +
                                  std::to_string(msg.point_step));
    return &f;
  }
  return nullptr;
}

std::string fieldNames(const sensor_msgs::PointCloud2& msg) {
  std::string out;
  for (const PointField& f : msg.fields) out += (out.empty() ? "" : " ") + f.name;
  return out.empty() ? "none" : out;
}

}  // namespace

DetectorCloud toDetectorCloud(const sensor_msgs::PointCloud2& msg,
                              const std::string& intensity_field) {
  if (msg.is_bigendian) throw std::invalid_argument("big-endian PointCloud2 data is not supported");
  const PointField* fx = findField(msg, "x");
  const PointField* fy = findField(msg, "y");
  const PointField* fz = findField(msg, "z");
  if (!fx || !fy || !fz)
    throw std::invalid_argument(
        "PointCloud2 without x, y and z fields (fields: " + fieldNames(msg) + ")");
  const PointField* fi = nullptr;
  if (!intensity_field.empty()) {
    fi = findField(msg, intensity_field);
    if (!fi)
      throw std::invalid_argument("PointCloud2 has no intensity field '" + intensity_field +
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
      throw std::invalid_argument(
          "PointCloud2 has no intensity field (fields: " + fieldNames(msg) +
          "); the models need intensity: name the field with the intensity_field parameter");
  }
  const std::size_t n = static_cast<std::size_t>(msg.width) * msg.height;
  if (n > 0 && (msg.point_step == 0 ||
                static_cast<std::size_t>(msg.row_step) < msg.width * std::size_t(msg.point_step) ||
                msg.data.size() < static_cast<std::size_t>(msg.row_step) * msg.height))
    throw std::invalid_argument(
        "PointCloud2 data (" + std::to_string(msg.data.size()) + " bytes) does not hold " +
        std::to_string(msg.width) + " x " + std::to_string(msg.height) + " points of row_step " +
        std::to_string(msg.row_step) + ", point_step " + std::to_string(msg.point_step));

  DetectorCloud out;
  out.intensity_field = fi->name;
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
      q.x = static_cast<float>(readField(p + fx->offset, fx->datatype));
      q.y = static_cast<float>(readField(p + fy->offset, fy->datatype));
      q.z = static_cast<float>(readField(p + fz->offset, fz->datatype));
      q.intensity = static_cast<float>(readField(p + fi->offset, fi->datatype));
      if (std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z) &&
          std::isfinite(q.intensity)) {
        lo = std::min(lo, q.intensity);
        hi = std::max(hi, q.intensity);
      }
    }
  }
  if (hi < lo) lo = hi = 0.0f;  // no finite point
  out.raw_min = lo;
  out.raw_max = hi;
  out.type_full_scale = fi->datatype == PointField::UINT8    ? 255.0f
                        : fi->datatype == PointField::UINT16 ? 65535.0f
                                                             : 0.0f;
  return out;
}

float cloudIntensityScale(float scale, const DetectorCloud& cloud) {
  return scale == pcl_vote3deep::kAutoIntensityScale && cloud.type_full_scale > 0.0f
             ? cloud.type_full_scale
             : scale;
}

}  // namespace vote3deep_ros
