// toDetectorCloud: any field layout and datatype, organised clouds, the intensity field's
// names (the library's), intensities as sent; the intensity scale is the library's rule: 0-255
// clouds refused by the detector unless their scale is given, the field type's automatic scale.
#include <gtest/gtest.h>
#include <sensor_msgs/PointField.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "pcl_vote3deep/detection/intensity_scale.h"
#include "pcl_vote3deep/detection/vote3deep_detector.h"
#include "pcl_vote3deep/engine/model_file.h"
#include "point_field.h"
#include "vote3deep_ros/point_cloud2_conversion.h"

namespace {

using sensor_msgs::PointField;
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

/// The cloud; with `big_endian` each field's bytes in big-endian order (is_bigendian set).
sensor_msgs::PointCloud2 makeCloud(const Layout& layout, const std::vector<double>& intensity,
                                   std::uint32_t height = 1, bool big_endian = false) {
  sensor_msgs::PointCloud2 msg;
  msg.is_bigendian = big_endian;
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
            f.name == "signal" || f.name == "reflectivity")
          v = intensity[i];
        write(p + f.offset, f.datatype, v);  // this little-endian host's order
        if (big_endian) std::reverse(p + f.offset, p + f.offset + sizeOf(f.datatype));
      }
    }
  return msg;
}

std::string errorOf(const sensor_msgs::PointCloud2& msg, const std::string& field = "") {
  try {
    toDetectorCloud(msg, field);
  } catch (const vote3deep_ros::PointCloud2Error& e) {
    return e.kind() + ": " + e.what();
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
  const auto out = toDetectorCloud(makeCloud(layout, {0.0, 0.25, 1.0, 0.5}));
  ASSERT_EQ(out.cloud->size(), 4u);
  EXPECT_EQ(out.intensity_field, "intensity");
  EXPECT_EQ(out.type_full_scale, 0.0f);  // a float field implies no scale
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
  const auto out = toDetectorCloud(makeCloud(layout, {0.1, 0.2, 0.3, 0.4, 0.5, 0.6}, 2));
  EXPECT_EQ(out.cloud->width, 3u);
  EXPECT_EQ(out.cloud->height, 2u);
  EXPECT_EQ((*out.cloud)[4].x, 4.0f);
  EXPECT_FLOAT_EQ((*out.cloud)[5].intensity, 0.6f);
}

TEST(PointCloud2Conversion, EightBitIntensityIsRefusedByTheLibraryUnlessItsScaleIsGiven) {
  const Layout layout{{{"x", PointField::FLOAT32},
                       {"y", PointField::FLOAT32},
                       {"z", PointField::FLOAT32},
                       {"intensity", PointField::FLOAT32}}};
  const auto out = toDetectorCloud(makeCloud(layout, {0, 12, 255, 100}));
  EXPECT_EQ((*out.cloud)[2].intensity, 255.0f);  // as sent: the detector maps the scale
  EXPECT_FLOAT_EQ(out.raw_max, 255.0f);
  pcl_vote3deep::Vote3DeepDetector<pcl::PointXYZI> detector;
  detector.addModel(
      pcl_vote3deep::loadModel(std::string(VOTE3DEEP_DATA_DIR) + "/models/car.v3dmodel"));
  detector.setInputCloud(out.cloud);
  std::vector<pcl_vote3deep::Detection> dets;
  detector.setIntensityScale(1.0f);  // strict: ~intensity_scale 1
  detector.setIntensityFieldScale(out.type_full_scale);
  try {
    detector.detect(dets);
    ADD_FAILURE() << "a 0-255 cloud was detected on at scale 1";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("[0, 255]"), std::string::npos) << m;                // the range seen
    EXPECT_NE(m.find("setIntensityScale(255)"), std::string::npos) << m;  // and the fix
  }
  detector.setIntensityScale(255.0f);
  EXPECT_NO_THROW(detector.detect(dets));
  detector.setIntensityScale(pcl_vote3deep::kAutoIntensityScale);  // the node's default
  EXPECT_NO_THROW(detector.detect(dets));                          // recognised from the range
  EXPECT_EQ(detector.getLastIntensityScale().scale, 255.0f);
}

TEST(PointCloud2Conversion, AutomaticScaleFromTheFieldType) {
  const float automatic = pcl_vote3deep::kAutoIntensityScale;
  const Layout u8{{{"x", PointField::FLOAT32},
                   {"y", PointField::FLOAT32},
                   {"z", PointField::FLOAT32},
                   {"intensity", PointField::UINT8}}};
  const auto dark = toDetectorCloud(makeCloud(u8, {0, 1, 0}));  // a dark 8-bit cloud
  EXPECT_EQ(dark.type_full_scale, 255.0f);

  const Layout u16{{{"x", PointField::FLOAT32},
                    {"y", PointField::FLOAT32},
                    {"z", PointField::FLOAT32},
                    {"intensity", PointField::UINT16}}};
  EXPECT_EQ(toDetectorCloud(makeCloud(u16, {3, 4000})).type_full_scale, 65535.0f);
  const Layout f32{{{"x", PointField::FLOAT32},
                    {"y", PointField::FLOAT32},
                    {"z", PointField::FLOAT32},
                    {"intensity", PointField::FLOAT32}}};
  // No type scale: the library recognises 1, 255 or 65535 from the range.
  EXPECT_EQ(toDetectorCloud(makeCloud(f32, {3, 200})).type_full_scale, 0.0f);
  // A dark 8-bit cloud (all below 1) is 0-255 by its type, not KITTI's [0, 1].
  const std::vector<float> values = {0.0f, 1.0f};
  EXPECT_EQ(pcl_vote3deep::chooseIntensityScale(values, automatic, dark.type_full_scale).scale,
            255.0f);
}

TEST(PointCloud2Conversion, FindsIntensityUnderOtherNamesOrTheGivenOne) {
  const Layout kitti{{{"x", PointField::FLOAT32},
                      {"y", PointField::FLOAT32},
                      {"z", PointField::FLOAT32},
                      {"reflectance", PointField::FLOAT32}}};
  EXPECT_EQ(toDetectorCloud(makeCloud(kitti, {0.5})).intensity_field, "reflectance");
  const Layout cc{{{"x", PointField::FLOAT32},
                   {"y", PointField::FLOAT32},
                   {"z", PointField::FLOAT32},
                   {"scalar_Intensity", PointField::FLOAT32}}};
  EXPECT_EQ(toDetectorCloud(makeCloud(cc, {0.5})).intensity_field, "scalar_Intensity");
  const Layout signal{{{"x", PointField::FLOAT32},
                       {"y", PointField::FLOAT32},
                       {"z", PointField::FLOAT32},
                       {"signal", PointField::UINT16}}};
  EXPECT_NE(errorOf(makeCloud(signal, {9})).find("no intensity field"), std::string::npos);
  EXPECT_EQ(toDetectorCloud(makeCloud(signal, {9}), "signal").type_full_scale, 65535.0f);
  EXPECT_NE(errorOf(makeCloud(signal, {9}), "missing").find("no intensity field 'missing'"),
            std::string::npos);
  // Ouster's reflectivity is a calibrated return strength, not intensity (the library's rule,
  // pcl_vote3deep::intensityFieldRank): only named, it is read.
  const Layout ouster{{{"x", PointField::FLOAT32},
                       {"y", PointField::FLOAT32},
                       {"z", PointField::FLOAT32},
                       {"reflectivity", PointField::UINT16}}};
  EXPECT_NE(errorOf(makeCloud(ouster, {9})).find("no intensity field"), std::string::npos);
  EXPECT_EQ(toDetectorCloud(makeCloud(ouster, {9}), "reflectivity").intensity_field,
            "reflectivity");
}

TEST(PointCloud2Conversion, RefusesBrokenClouds) {
  const Layout xy{
      {{"x", PointField::FLOAT32}, {"y", PointField::FLOAT32}, {"intensity", PointField::FLOAT32}}};
  EXPECT_NE(errorOf(makeCloud(xy, {0.5})).find("without x, y and z"), std::string::npos);
  const Layout full{{{"x", PointField::FLOAT32},
                     {"y", PointField::FLOAT32},
                     {"z", PointField::FLOAT32},
                     {"intensity", PointField::FLOAT32}}};
  sensor_msgs::PointCloud2 shortData = makeCloud(full, {0.5, 0.5});
  shortData.data.resize(shortData.data.size() - 8);
  EXPECT_NE(errorOf(shortData).find("does not hold"), std::string::npos);
  sensor_msgs::PointCloud2 outside = makeCloud(full, {0.5});
  outside.fields[3].offset = outside.point_step - 2;
  EXPECT_NE(errorOf(outside).find("does not fit"), std::string::npos);
  sensor_msgs::PointCloud2 unknown = makeCloud(full, {0.5});
  unknown.fields[1].datatype = 12;
  EXPECT_NE(errorOf(unknown).find("'y' has unknown datatype 12"), std::string::npos);
}

// Big-endian data (is_bigendian) reads as the library's readers read it: the same cloud as
// its little-endian copy, for every datatype.
TEST(PointCloud2Conversion, BigEndianCloudsConvertAsTheirLittleEndianCopies) {
  const std::uint16_t one = 1;
  unsigned char first = 0;
  std::memcpy(&first, &one, 1);
  ASSERT_EQ(first, 1) << "the test's encoder assumes a little-endian host";
  const std::uint8_t types[] = {PointField::INT8,    PointField::UINT8,  PointField::INT16,
                                PointField::UINT16,  PointField::INT32,  PointField::UINT32,
                                PointField::FLOAT32, PointField::FLOAT64};
  for (const std::uint8_t xyz : types)
    for (const std::uint8_t intensity : types) {
      const Layout layout{{{"x", xyz},
                           {"time", PointField::FLOAT32},
                           {"y", PointField::FLOAT64},
                           {"z", xyz},
                           {"intensity", intensity}},
                          1};
      const std::vector<double> values = {0.0, 1.0, 2.0, 100.0, 7.0, 3.0};
      const auto little = toDetectorCloud(makeCloud(layout, values, 2, false));
      const auto big = toDetectorCloud(makeCloud(layout, values, 2, true));
      ASSERT_EQ(big.cloud->size(), values.size());
      EXPECT_EQ(big.cloud->width, 3u);
      EXPECT_EQ(big.type_full_scale, little.type_full_scale);
      EXPECT_EQ(big.raw_max, little.raw_max);
      for (std::size_t i = 0; i < values.size(); ++i) {
        const pcl::PointXYZI& b = (*big.cloud)[i];
        const pcl::PointXYZI& l = (*little.cloud)[i];
        EXPECT_EQ(b.x, l.x);
        EXPECT_EQ(b.y, l.y);
        EXPECT_EQ(b.z, l.z);
        EXPECT_EQ(b.intensity, l.intensity);
        // The values written, so neither copy is misread the same way (signed fields hold x =
        // i and -i for y; unsigned ones are written as i).
        EXPECT_EQ(b.x, static_cast<float>(i));
        EXPECT_EQ(b.y, -static_cast<float>(i));
        EXPECT_EQ(b.intensity, static_cast<float>(values[i]));
      }
    }
}

TEST(PointCloud2Conversion, EmptyAndNonFiniteCloudsConvert) {
  const Layout full{{{"x", PointField::FLOAT32},
                     {"y", PointField::FLOAT32},
                     {"z", PointField::FLOAT32},
                     {"intensity", PointField::FLOAT32}}};
  EXPECT_EQ(toDetectorCloud(makeCloud(full, {})).cloud->size(), 0u);
  sensor_msgs::PointCloud2 msg = makeCloud(full, {0.5, 300});
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(msg.data.data() + msg.point_step, &nan, 4);  // point 1: x NaN
  const auto out = toDetectorCloud(msg);                   // 300 is on a non-finite point
  EXPECT_FLOAT_EQ(out.raw_max, 0.5f);
}

// Issue 37 row 5: two fields of one name were read silently (the first one); refused, as the
// PCD reader refuses repeated names.
TEST(PointCloud2Conversion, RefusesRepeatedFieldNames) {
  for (const char* twice : {"x", "intensity", "ring"}) {
    SCOPED_TRACE(twice);
    const Layout layout{{{"x", PointField::FLOAT32},
                         {"y", PointField::FLOAT32},
                         {"z", PointField::FLOAT32},
                         {"intensity", PointField::FLOAT32},
                         {"ring", PointField::UINT16},
                         {twice, PointField::FLOAT32}}};
    const std::string e = errorOf(makeCloud(layout, {0.5, 0.25}));
    EXPECT_NE(
        e.find("duplicate field: PointCloud2 has two fields named '" + std::string(twice) + "'"),
        std::string::npos)
        << e;
  }
}

// Issue 37 row 15: datatype 9 (PCL's INT64, which sensor_msgs/PointField does not define) was
// read as an 8-byte integer and reported as "does not fit in point_step"; it is unknown.
TEST(PointCloud2Conversion, NamesDatatypesPointFieldDoesNotDefine) {
  const Layout full{{{"x", PointField::FLOAT32},
                     {"y", PointField::FLOAT32},
                     {"z", PointField::FLOAT32},
                     {"intensity", PointField::FLOAT32}}};
  for (const std::uint8_t type : {0, 9, 10, 255}) {
    sensor_msgs::PointCloud2 msg = makeCloud(full, {0.5});
    msg.fields[3].datatype = type;
    EXPECT_EQ(errorOf(msg), "datatype: PointCloud2 field 'intensity' has unknown datatype " +
                                std::to_string(type) + " (sensor_msgs/PointField: 1-8)");
  }
}

// The fuzz of PointCloud2 layouts (issue 37): random fields (names drawn from a small set, so
// names repeat), datatypes 0-11, offsets, counts, strides and data sizes.  Every message either
// converts -- and then each point equals a plain reading of its bytes -- or is refused with a
// PointCloud2Error; nothing else (no crash, no other exception, no read outside the data).
TEST(PointCloud2Conversion, FuzzedLayoutsConvertExactlyOrAreRefused) {
  std::mt19937 rng(37);
  auto uniform = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  const char* names[] = {"x", "y", "z", "intensity", "ring", "i", "reflectance"};
  int converted = 0, refused = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    // A valid layout (x, y, z, an intensity spelling and extras, each of a random datatype, in
    // random order with random gaps), then random damage: a repeated name, a datatype outside
    // 1-8, a field moved past the point, a zero count.
    sensor_msgs::PointCloud2 msg;
    std::vector<std::string> fields = {"x", "y", "z", names[uniform(3, 6)]};
    for (int extra = uniform(0, 2); extra > 0; --extra)
      fields.push_back("extra" + std::to_string(extra));
    std::shuffle(fields.begin(), fields.end(), rng);
    std::uint32_t offset = 0;
    for (const std::string& name : fields) {
      sensor_msgs::PointField pf;
      pf.name = name;
      pf.datatype = static_cast<std::uint8_t>(uniform(1, 8));
      pf.offset = offset;
      pf.count = 1;
      offset += static_cast<std::uint32_t>(sizeOf(pf.datatype) + uniform(0, 3));
      msg.fields.push_back(pf);
    }
    msg.point_step = offset + static_cast<std::uint32_t>(uniform(0, 4));
    const int damage = uniform(0, 5);
    sensor_msgs::PointField& victim = msg.fields[static_cast<std::size_t>(uniform(0, 3))];
    if (damage == 1) msg.fields.push_back(msg.fields[static_cast<std::size_t>(uniform(0, 3))]);
    if (damage == 2)
      victim.datatype = static_cast<std::uint8_t>(uniform(0, 1) ? 0 : uniform(9, 255));
    if (damage == 3) victim.offset = msg.point_step - static_cast<std::uint32_t>(uniform(0, 1));
    if (damage == 4) victim.count = 0;
    if (damage == 5) msg.point_step = static_cast<std::uint32_t>(uniform(0, 8));
    msg.is_bigendian = uniform(0, 1) == 1;
    msg.point_step = static_cast<std::uint32_t>(uniform(0, 48));
    msg.width = static_cast<std::uint32_t>(uniform(0, 6));
    msg.height = static_cast<std::uint32_t>(uniform(0, 3));
    msg.row_step = static_cast<std::uint32_t>(
        std::max(0, static_cast<int>(msg.width * msg.point_step) +
                        (uniform(0, 3) ? uniform(0, 8) : -uniform(1, 4))));
    const int size = static_cast<int>(msg.row_step * msg.height) +
                     (uniform(0, 3) ? uniform(0, 6) : -uniform(1, 6));
    msg.data.resize(static_cast<std::size_t>(std::max(0, size)));
    for (std::uint8_t& b : msg.data) b = static_cast<std::uint8_t>(uniform(0, 255));
    vote3deep_ros::DetectorCloud out;
    try {
      out = toDetectorCloud(msg);
    } catch (const vote3deep_ros::PointCloud2Error&) {
      ++refused;
      continue;
    }
    ++converted;
    ASSERT_EQ(out.cloud->size(), std::size_t(msg.width) * msg.height);
    // The plain reading: the named fields (each name once, else refused above), 1-8 only.
    auto value = [&](const std::string& name, std::size_t point) {
      for (const sensor_msgs::PointField& f : msg.fields)
        if (f.name == name) {
          const std::size_t r = point / msg.width, c = point % msg.width;
          const std::uint8_t* p =
              msg.data.data() + r * msg.row_step + c * msg.point_step + f.offset;
          std::uint8_t bytes[8];
          const std::size_t n = sizeOf(f.datatype);
          EXPECT_LE(r * msg.row_step + c * msg.point_step + f.offset + n, msg.data.size());
          std::memcpy(bytes, p, n);
          if (msg.is_bigendian) std::reverse(bytes, bytes + n);
          switch (f.datatype) {
            case PointField::INT8:
              return double(*reinterpret_cast<std::int8_t*>(bytes));
            case PointField::UINT8:
              return double(bytes[0]);
            case PointField::INT16: {
              std::int16_t v;
              std::memcpy(&v, bytes, 2);
              return double(v);
            }
            case PointField::UINT16: {
              std::uint16_t v;
              std::memcpy(&v, bytes, 2);
              return double(v);
            }
            case PointField::INT32: {
              std::int32_t v;
              std::memcpy(&v, bytes, 4);
              return double(v);
            }
            case PointField::UINT32: {
              std::uint32_t v;
              std::memcpy(&v, bytes, 4);
              return double(v);
            }
            case PointField::FLOAT32: {
              float v;
              std::memcpy(&v, bytes, 4);
              return double(v);
            }
            default: {
              double v;
              std::memcpy(&v, bytes, 8);
              return v;
            }
          }
        }
      ADD_FAILURE() << "no field " << name;
      return 0.0;
    };
    auto same = [](float a, double b) {
      return (std::isnan(a) && std::isnan(static_cast<float>(b))) || a == static_cast<float>(b);
    };
    for (std::size_t i = 0; i < out.cloud->size(); ++i) {
      const pcl::PointXYZI& q = (*out.cloud)[i];
      EXPECT_TRUE(same(q.x, value("x", i)));
      EXPECT_TRUE(same(q.y, value("y", i)));
      EXPECT_TRUE(same(q.z, value("z", i)));
      EXPECT_TRUE(same(q.intensity, value(out.intensity_field, i)));
    }
  }
  // Both outcomes occur often enough for the test to mean something.
  EXPECT_GT(converted, 300);
  EXPECT_GT(refused, 500);
}

}  // namespace
