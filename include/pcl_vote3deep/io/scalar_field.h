// ScalarField: the scalar types of point cloud fields -- PCD's and PLY's, and the datatypes of
// pcl::PCLPointField and ROS's sensor_msgs/PointField (the same codes) -- their sizes, and one
// scalar read from a field's bytes in either byte order.  The one home of this for the PCD and
// PLY readers (io) and the ROS node's PointCloud2 conversion.
#pragma once

#include <pcl/PCLPointField.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>

namespace pcl_vote3deep {

/// A field's scalar type.
enum class ScalarType {
  kInt8,
  kUInt8,
  kInt16,
  kUInt16,
  kInt32,
  kUInt32,
  kInt64,
  kUInt64,
  kFloat32,
  kFloat64
};

/// Bytes of one scalar of type t.
inline std::size_t scalarSize(ScalarType t) {
  switch (t) {
    case ScalarType::kInt8:
    case ScalarType::kUInt8:
      return 1;
    case ScalarType::kInt16:
    case ScalarType::kUInt16:
      return 2;
    case ScalarType::kInt32:
    case ScalarType::kUInt32:
    case ScalarType::kFloat32:
      return 4;
    default:
      return 8;
  }
}

inline bool isIntegerType(ScalarType t) {
  return t != ScalarType::kFloat32 && t != ScalarType::kFloat64;
}

/// The full scale a field's type proves for intensities: 255 for unsigned 8-bit, 65535 for
/// unsigned 16-bit; 0 (none) for any other type, whose values decide (chooseIntensityScale,
/// detection/intensity_scale.h).
inline float typeFullScale(ScalarType t) {
  return t == ScalarType::kUInt8 ? 255.0f : t == ScalarType::kUInt16 ? 65535.0f : 0.0f;
}

/// The scalar type of a pcl::PCLPointField datatype (INT8 = 1 ... FLOAT64 = 8, INT64 = 9,
/// UINT64 = 10; sensor_msgs/PointField uses the codes 1 to 8 alike); nullopt for another code
/// (BOOL and unknown ones).
inline std::optional<ScalarType> pointFieldScalarType(std::uint8_t datatype) {
  using F = pcl::PCLPointField;
  switch (datatype) {
    case F::INT8:
      return ScalarType::kInt8;
    case F::UINT8:
      return ScalarType::kUInt8;
    case F::INT16:
      return ScalarType::kInt16;
    case F::UINT16:
      return ScalarType::kUInt16;
    case F::INT32:
      return ScalarType::kInt32;
    case F::UINT32:
      return ScalarType::kUInt32;
    case F::INT64:
      return ScalarType::kInt64;
    case F::UINT64:
      return ScalarType::kUInt64;
    case F::FLOAT32:
      return ScalarType::kFloat32;
    case F::FLOAT64:
      return ScalarType::kFloat64;
    default:
      return std::nullopt;
  }
}

/// The order of a scalar's bytes in a file or message.
enum class ByteOrder { kLittleEndian, kBigEndian };

namespace detail {
/// The value of type T whose bytes, as an unsigned integer of sizeof(T) bytes, are `bits`.
template <typename T, typename Bits>
double scalarFromBits(std::uint64_t bits) {
  static_assert(sizeof(T) == sizeof(Bits), "a carrier of T's size");
  const Bits b = static_cast<Bits>(bits);
  T v;
  std::memcpy(&v, &b, sizeof(T));
  return static_cast<double>(v);
}
}  // namespace detail

/// One scalar of type t at p (unaligned), its bytes in `order`, as double (64-bit integers
/// beyond 2^53 rounded to the nearest double).  Independent of the host's byte order.
inline double readScalar(const unsigned char* p, ScalarType t, ByteOrder order) {
  const std::size_t n = scalarSize(t);
  std::uint64_t bits = 0;  // the scalar's bytes, least significant first
  for (std::size_t i = 0; i < n; ++i)
    bits |= static_cast<std::uint64_t>(order == ByteOrder::kLittleEndian ? p[i] : p[n - 1 - i])
            << (8 * i);
  switch (t) {
    case ScalarType::kInt8:
      return detail::scalarFromBits<std::int8_t, std::uint8_t>(bits);
    case ScalarType::kUInt8:
      return detail::scalarFromBits<std::uint8_t, std::uint8_t>(bits);
    case ScalarType::kInt16:
      return detail::scalarFromBits<std::int16_t, std::uint16_t>(bits);
    case ScalarType::kUInt16:
      return detail::scalarFromBits<std::uint16_t, std::uint16_t>(bits);
    case ScalarType::kInt32:
      return detail::scalarFromBits<std::int32_t, std::uint32_t>(bits);
    case ScalarType::kUInt32:
      return detail::scalarFromBits<std::uint32_t, std::uint32_t>(bits);
    case ScalarType::kInt64:
      return detail::scalarFromBits<std::int64_t, std::uint64_t>(bits);
    case ScalarType::kUInt64:
      return detail::scalarFromBits<std::uint64_t, std::uint64_t>(bits);
    case ScalarType::kFloat32:
      return detail::scalarFromBits<float, std::uint32_t>(bits);
    default:
      return detail::scalarFromBits<double, std::uint64_t>(bits);
  }
}

}  // namespace pcl_vote3deep
