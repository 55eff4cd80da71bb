// toDetectorCloud: any field layout and datatype, organised clouds, the intensity field's
// names, and the intensity scale: 0-255 clouds refused unless scaled, the automatic scale.
#include <gtest/gtest.h>
#include <sensor_msgs/PointField.h>

#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "point_field.h"
#include "vote3deep_ros/point_cloud2_conversion.h"

namespace {

using sensor_msgs::PointField;
using vote3deep_ros::IntensityOptions;
using vote3deep_ros::toDetectorCloud;

/// A cloud of `values` points, each field (name, datatype) packed in order with `pad` bytes
/// after each; point i has x = i, y = -i, z = 0.5 i and intensity `intensity[i]`.
struct Layout {
  std::vector<std::pair<std::string, std::uint8_t>> fields;
  std::uint32_t pad = 0;
};

std::size_t sizeOf(std::uint8_t t) {
  return t == PointField::FLOAT64                              ? 8
         : (t == PointField::INT8 || t == PointField::UINT8)   ? 1
         : (t == PointField::INT16 || t == PointField::UINT16) ? 2
                                                               : 4;
}

template <typename T>
void put(std::uint8_t* p, double v) {
  const T t = static_cast<T>(v);
  std::memcpy(p, &t, sizeof(T));
}

void write(std::uint8_t* p, std::uint8_t type, double v) {
  switch (type) {
    case PointField::INT8:
      put<std::int8_t>(p, v);
      break;
    case PointField::UINT8:
      put<std::uint8_t>(p, v);
      break;
    case PointField::INT16:
      put<std::int16_t>(p, v);
      break;
    case PointField::UINT16:
      put<std::uint16_t>(p, v);
      break;
    case PointField::INT32:
      put<std::int32_t>(p, v);
      break;
    case PointField::UINT32:
      put<std::uint32_t>(p, v);
      break;
    case PointField::FLOAT32:
      put<float>(p, v);
      break;
    default:
      put<double>(p, v);
  }
}

sensor_msgs::PointCloud2 makeCloud(const Layout& layout, const std::vector<double>& intensity,
                                   std::uint32_t height = 1) {
  sensor_msgs::PointCloud2 msg;
  std::uint32_t offset = 0;
  for (const auto& [name, type] : layout.fields) {
    vote3deep_ros_test::addPointField(msg, name, offset, type);
    offset += static_cast<std::uint32_t>(sizeOf(type)) + layout.pad;
  }
  msg.point_step = offset;
  msg.height = height;
  msg.width = static_cast<std::uint32_t>(intensity.size()) / height;
  msg.row_step = msg.point_step * msg.width + 3;  // rows padded too
  msg.data.assign(static_cast<std::size_t>(msg.row_step) * msg.height, 0);
  for (std::uint32_t r = 0; r < msg.height; ++r)
    for (std::uint32_t c = 0; c < msg.width; ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * msg.width + c;
      std::uint8_t* p = msg.data.data() + r * msg.row_step + c * msg.point_step;
      for (const PointField& f : msg.fields) {
        double v = 7;  // other fields
        if (f.name == "x") v = static_cast<double>(i);
        if (f.name == "y") v = -static_cast<double>(i);
        if (f.name == "z") v = 0.5 * static_cast<double>(i);
        if (f.name == "intensity" || f.name == "reflectance" || f.name == "scalar_Intensity" ||
            f.name == "signal")
          v = intensity[i];
        write(p + f.offset, f.datatype, v);
      }
    }
  return msg;
}

std::string errorOf(const sensor_msgs::PointCloud2& msg, const IntensityOptions& o) {
  try {
    toDetectorCloud(msg, o);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(PointCloud2Conversion, ReadsAnyLayoutAndDatatype) {
  const Layout layout{{{"ring", PointField::UINT16},
                       {"intensity", PointField::FLOAT32},
                       {"z", PointField::FLOAT64},
                       {"time", PointField::FLOAT32},
                       {"y", PointField::INT16},
                       {"x", PointField::INT32}},
                      2};
  const auto out = toDetectorCloud(makeCloud(layout, {0.0, 0.25, 1.0, 0.5}), IntensityOptions());
  ASSERT_EQ(out.cloud->size(), 4u);
  EXPECT_EQ(out.intensity_field, "intensity");
  EXPECT_EQ(out.scale, 1.0);
  EXPECT_FLOAT_EQ(out.raw_max, 1.0f);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ((*out.cloud)[i].x, static_cast<float>(i));
    EXPECT_EQ((*out.cloud)[i].y, -static_cast<float>(i));
    EXPECT_EQ((*out.cloud)[i].z, 0.5f * static_cast<float>(i));
  }
  EXPECT_EQ((*out.cloud)[1].intensity, 0.25f);
}

TEST(PointCloud2Conversion, KeepsOrganisedCloudsAndPaddedRows) {
  const Layout layout{{{"x", PointField::FLOAT32},
                       {"y", PointField::FLOAT32},
                       {"z", PointField::FLOAT32},
                       {"intensity", PointField::FLOAT32}}};
  const auto out =
      toDetectorCloud(makeCloud(layout, {0.1, 0.2, 0.3, 0.4, 0.5, 0.6}, 2), IntensityOptions());
  EXPECT_EQ(out.cloud->width, 3u);
  EXPECT_EQ(out.cloud->height, 2u);
  EXPECT_EQ((*out.cloud)[4].x, 4.0f);
  EXPECT_FLOAT_EQ((*out.cloud)[5].intensity, 0.6f);
}

TEST(PointCloud2Conversion, RefusesEightBitIntensityUnlessScaled) {
  const Layout layout{{{"x", PointField::FLOAT32},
                       {"y", PointField::FLOAT32},
                       {"z", PointField::FLOAT32},
                       {"intensity", PointField::FLOAT32}}};
  const auto msg = makeCloud(layout, {0, 12, 255, 100});
  const std::string e = errorOf(msg, IntensityOptions());
  EXPECT_NE(e.find("[0, 255]"), std::string::npos) << e;
  EXPECT_NE(e.find("intensity_scale to 255"), std::string::npos) << e;
  IntensityOptions scaled;
  scaled.scale = 255;
  const auto out = toDetectorCloud(msg, scaled);
  EXPECT_FLOAT_EQ((*out.cloud)[2].intensity, 1.0f);
  EXPECT_FLOAT_EQ((*out.cloud)[3].intensity, 100.0f / 255.0f);
}

TEST(PointCloud2Conversion, AutomaticScaleFromTypeAndRange) {
  IntensityOptions automatic;
  automatic.scale = 0;
  const Layout u8{{{"x", PointField::FLOAT32},
                   {"y", PointField::FLOAT32},
                   {"z", PointField::FLOAT32},
                   {"intensity", PointField::UINT8}}};
  EXPECT_EQ(toDetectorCloud(makeCloud(u8, {0, 1, 0}), automatic).scale, 255.0);  // dark 8-bit
  const Layout f32{{{"x", PointField::FLOAT32},
                    {"y", PointField::FLOAT32},
                    {"z", PointField::FLOAT32},
                    {"intensity", PointField::FLOAT32}}};
  EXPECT_EQ(toDetectorCloud(makeCloud(f32, {0.1, 0.9}), automatic).scale, 1.0);
  EXPECT_EQ(toDetectorCloud(makeCloud(f32, {3, 200}), automatic).scale, 255.0);
  EXPECT_EQ(toDetectorCloud(makeCloud(f32, {3, 4000}), automatic).scale, 65535.0);
  EXPECT_NE(errorOf(makeCloud(f32, {3, 1e6}), automatic).find("no known scale"), std::string::npos);
}

TEST(PointCloud2Conversion, FindsIntensityUnderOtherNamesOrTheGivenOne) {
  const Layout kitti{{{"x", PointField::FLOAT32},
                      {"y", PointField::FLOAT32},
                      {"z", PointField::FLOAT32},
                      {"reflectance", PointField::FLOAT32}}};
  EXPECT_EQ(toDetectorCloud(makeCloud(kitti, {0.5}), IntensityOptions()).intensity_field,
            "reflectance");
  const Layout cc{{{"x", PointField::FLOAT32},
                   {"y", PointField::FLOAT32},
                   {"z", PointField::FLOAT32},
                   {"scalar_Intensity", PointField::FLOAT32}}};
  EXPECT_EQ(toDetectorCloud(makeCloud(cc, {0.5}), IntensityOptions()).intensity_field,
            "scalar_Intensity");
  const Layout signal{{{"x", PointField::FLOAT32},
                       {"y", PointField::FLOAT32},
                       {"z", PointField::FLOAT32},
                       {"signal", PointField::UINT16}}};
  EXPECT_NE(errorOf(makeCloud(signal, {9}), IntensityOptions()).find("no intensity field"),
            std::string::npos);
  IntensityOptions named;
  named.field = "signal";
  named.scale = 0;
  EXPECT_EQ(toDetectorCloud(makeCloud(signal, {9}), named).scale, 65535.0);
  named.field = "missing";
  EXPECT_NE(errorOf(makeCloud(signal, {9}), named).find("no intensity field 'missing'"),
            std::string::npos);
}

TEST(PointCloud2Conversion, RefusesBrokenClouds) {
  const Layout xy{
      {{"x", PointField::FLOAT32}, {"y", PointField::FLOAT32}, {"intensity", PointField::FLOAT32}}};
  EXPECT_NE(errorOf(makeCloud(xy, {0.5}), IntensityOptions()).find("without x, y and z"),
            std::string::npos);
  const Layout full{{{"x", PointField::FLOAT32},
                     {"y", PointField::FLOAT32},
                     {"z", PointField::FLOAT32},
                     {"intensity", PointField::FLOAT32}}};
  sensor_msgs::PointCloud2 shortData = makeCloud(full, {0.5, 0.5});
  shortData.data.resize(shortData.data.size() - 8);
  EXPECT_NE(errorOf(shortData, IntensityOptions()).find("does not hold"), std::string::npos);
  sensor_msgs::PointCloud2 outside = makeCloud(full, {0.5});
  outside.fields[3].offset = outside.point_step - 2;
  EXPECT_NE(errorOf(outside, IntensityOptions()).find("does not fit"), std::string::npos);
  sensor_msgs::PointCloud2 big = makeCloud(full, {0.5});
  big.is_bigendian = true;
  EXPECT_NE(errorOf(big, IntensityOptions()).find("big-endian"), std::string::npos);
  IntensityOptions negative;
  negative.scale = -1;
  EXPECT_NE(errorOf(makeCloud(full, {0.5}), negative).find("not a positive"), std::string::npos);
}

TEST(PointCloud2Conversion, EmptyAndNonFiniteCloudsConvert) {
  const Layout full{{{"x", PointField::FLOAT32},
                     {"y", PointField::FLOAT32},
                     {"z", PointField::FLOAT32},
                     {"intensity", PointField::FLOAT32}}};
  EXPECT_EQ(toDetectorCloud(makeCloud(full, {}), IntensityOptions()).cloud->size(), 0u);
  sensor_msgs::PointCloud2 msg = makeCloud(full, {0.5, 300});
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(msg.data.data() + msg.point_step, &nan, 4);     // point 1: x NaN
  const auto out = toDetectorCloud(msg, IntensityOptions());  // 300 is on a non-finite point
  EXPECT_FLOAT_EQ(out.raw_max, 0.5f);
}

}  // namespace
