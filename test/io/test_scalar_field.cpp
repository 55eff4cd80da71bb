// readScalar: every scalar type, read back from its bytes in both byte orders, is the value
// written -- random values, random bit patterns and each type's extremes, at unaligned
// addresses -- against a plain reference encoder (the value's bytes as a little-endian host
// holds them, reversed for big-endian); scalarSize and the PCLPointField datatype codes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <type_traits>
#include <vector>

#include "pcl_vote3deep/io/scalar_field.h"

using namespace pcl_vote3deep;

namespace {

bool hostIsLittleEndian() {
  const std::uint16_t one = 1;
  unsigned char first = 0;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

/// Random values of T: uniform over its range for integers, random bit patterns and values of
/// ordinary size for floats, and the extremes.
template <typename T>
std::vector<T> samples(std::mt19937_64& rng) {
  using L = std::numeric_limits<T>;
  std::vector<T> v = {L::lowest(), L::max(), L::min(), T(0), T(1)};
  if constexpr (std::is_floating_point_v<T>) {
    v.insert(v.end(), {T(-0.0), L::infinity(), -L::infinity(), L::quiet_NaN(), L::denorm_min(),
                       T(0.25), T(-1e6)});
    std::uniform_real_distribution<T> ordinary(T(-1e4), T(1e4));
    using Bits = std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>;
    for (int i = 0; i < 500; ++i) {
      v.push_back(ordinary(rng));
      const Bits bits = static_cast<Bits>(rng());
      T x;
      std::memcpy(&x, &bits, sizeof(T));
      v.push_back(x);
    }
  } else {
    // uniform_int_distribution takes no 8-bit types: draw wider, keep T's range.
    using Wide = std::conditional_t<std::is_signed_v<T>, std::int64_t, std::uint64_t>;
    std::uniform_int_distribution<Wide> any(static_cast<Wide>(L::lowest()),
                                            static_cast<Wide>(L::max()));
    for (int i = 0; i < 1000; ++i) v.push_back(static_cast<T>(any(rng)));
  }
  return v;
}

/// Every sample of T written at offsets 0..7 of a buffer in both byte orders and read back.
template <typename T>
void expectRoundTrips(ScalarType type, std::mt19937_64& rng) {
  ASSERT_EQ(scalarSize(type), sizeof(T));
  EXPECT_EQ(isIntegerType(type), std::is_integral_v<T>);
  for (const T value : samples<T>(rng)) {
    unsigned char little[sizeof(T)];
    std::memcpy(little, &value, sizeof(T));  // the host is little-endian (checked)
    unsigned char big[sizeof(T)];
    std::reverse_copy(little, little + sizeof(T), big);
    const double want = static_cast<double>(value);
    for (std::size_t offset = 0; offset < 8; ++offset) {
      unsigned char buffer[16] = {0xAB, 0xAB, 0xAB, 0xAB, 0xAB, 0xAB, 0xAB, 0xAB,
                                  0xAB, 0xAB, 0xAB, 0xAB, 0xAB, 0xAB, 0xAB, 0xAB};
      for (const ByteOrder order : {ByteOrder::kLittleEndian, ByteOrder::kBigEndian}) {
        std::memcpy(buffer + offset, order == ByteOrder::kLittleEndian ? little : big, sizeof(T));
        const double got = readScalar(buffer + offset, type, order);
        if (std::isnan(want)) {
          EXPECT_TRUE(std::isnan(got));
        } else {
          EXPECT_EQ(got, want) << "type " << static_cast<int>(type) << " offset " << offset
                               << (order == ByteOrder::kBigEndian ? " big" : " little");
          EXPECT_EQ(std::signbit(got), std::signbit(want));
        }
      }
    }
  }
}

}  // namespace

TEST(ScalarField, EveryTypeRoundTripsInBothByteOrders) {
  ASSERT_TRUE(hostIsLittleEndian()) << "the reference encoder assumes a little-endian host";
  std::mt19937_64 rng(25);
  expectRoundTrips<std::int8_t>(ScalarType::kInt8, rng);
  expectRoundTrips<std::uint8_t>(ScalarType::kUInt8, rng);
  expectRoundTrips<std::int16_t>(ScalarType::kInt16, rng);
  expectRoundTrips<std::uint16_t>(ScalarType::kUInt16, rng);
  expectRoundTrips<std::int32_t>(ScalarType::kInt32, rng);
  expectRoundTrips<std::uint32_t>(ScalarType::kUInt32, rng);
  expectRoundTrips<std::int64_t>(ScalarType::kInt64, rng);
  expectRoundTrips<std::uint64_t>(ScalarType::kUInt64, rng);
  expectRoundTrips<float>(ScalarType::kFloat32, rng);
  expectRoundTrips<double>(ScalarType::kFloat64, rng);
}

TEST(ScalarField, ByteOrdersOfKnownBytes) {
  const unsigned char two[2] = {0x01, 0x02};
  EXPECT_EQ(readScalar(two, ScalarType::kUInt16, ByteOrder::kLittleEndian), 0x0201);
  EXPECT_EQ(readScalar(two, ScalarType::kUInt16, ByteOrder::kBigEndian), 0x0102);
  const unsigned char minus_two[2] = {0xFF, 0xFE};  // -2 big-endian, -257 little-endian
  EXPECT_EQ(readScalar(minus_two, ScalarType::kInt16, ByteOrder::kBigEndian), -2.0);
  EXPECT_EQ(readScalar(minus_two, ScalarType::kInt16, ByteOrder::kLittleEndian), -257.0);
  const unsigned char one_big[4] = {0x3F, 0x80, 0x00, 0x00};  // 1.0f, IEEE 754 big-endian
  EXPECT_EQ(readScalar(one_big, ScalarType::kFloat32, ByteOrder::kBigEndian), 1.0);
  const unsigned char half_little[8] = {0, 0, 0, 0, 0, 0, 0xE0, 0x3F};  // 0.5, little-endian
  EXPECT_EQ(readScalar(half_little, ScalarType::kFloat64, ByteOrder::kLittleEndian), 0.5);
}

TEST(ScalarField, PointFieldDatatypeCodes) {
  using F = pcl::PCLPointField;
  const std::pair<std::uint8_t, ScalarType> codes[] = {
      {F::INT8, ScalarType::kInt8},       {F::UINT8, ScalarType::kUInt8},
      {F::INT16, ScalarType::kInt16},     {F::UINT16, ScalarType::kUInt16},
      {F::INT32, ScalarType::kInt32},     {F::UINT32, ScalarType::kUInt32},
      {F::INT64, ScalarType::kInt64},     {F::UINT64, ScalarType::kUInt64},
      {F::FLOAT32, ScalarType::kFloat32}, {F::FLOAT64, ScalarType::kFloat64}};
  for (const auto& [code, type] : codes) {
    ASSERT_TRUE(pointFieldScalarType(code).has_value()) << int(code);
    EXPECT_EQ(*pointFieldScalarType(code), type) << int(code);
  }
  // sensor_msgs/PointField's codes (1 to 8) are PCL's.
  EXPECT_EQ(F::INT8, 1);
  EXPECT_EQ(F::FLOAT64, 8);
  for (const std::uint8_t unknown : {0, 11, 12, 255})
    EXPECT_FALSE(pointFieldScalarType(unknown).has_value()) << int(unknown);
}
