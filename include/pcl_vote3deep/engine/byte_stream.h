// ByteWriter / ByteReader: the little-endian binary encoding of model files and training
// checkpoints -- integers and floats, length-prefixed float arrays and strings -- written and
// read in one place, whatever the host's byte order.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace pcl_vote3deep {

namespace detail {
/// The unsigned integer of a type's size (the carrier of its bytes).
template <std::size_t N>
using UnsignedOfSize = std::conditional_t<
    N == 1, std::uint8_t,
    std::conditional_t<N == 2, std::uint16_t,
                       std::conditional_t<N == 4, std::uint32_t, std::uint64_t>>>;
}  // namespace detail

/// Appends values to a byte buffer, little-endian.
class ByteWriter {
 public:
  /// An integer or floating-point value, sizeof(T) bytes.
  template <typename T>
  void put(T v) {
    static_assert(std::is_arithmetic<T>::value && sizeof(T) <= 8, "put needs a number");
    detail::UnsignedOfSize<sizeof(T)> u;
    std::memcpy(&u, &v, sizeof(T));
    for (std::size_t i = 0; i < sizeof(T); ++i)
      bytes_.push_back(static_cast<std::uint8_t>(static_cast<std::uint64_t>(u) >> (8 * i)));
  }
  /// Raw bytes (a magic number).
  void putBytes(const void* data, std::size_t n) {
    const auto* p = static_cast<const std::uint8_t*>(data);
    bytes_.insert(bytes_.end(), p, p + n);
  }
  /// uint64 count, then the floats.
  void putFloats(const std::vector<float>& v) {
    put<std::uint64_t>(v.size());
    for (float x : v) put(x);
  }
  /// uint64 length, then the characters.
  void putString(const std::string& s) {
    put<std::uint64_t>(s.size());
    putBytes(s.data(), s.size());
  }

  const std::vector<std::uint8_t>& bytes() const { return bytes_; }
  std::vector<std::uint8_t> release() { return std::move(bytes_); }

 private:
  std::vector<std::uint8_t> bytes_;
};

/// Reads what ByteWriter wrote from a buffer it does not own.  Reading past the end throws
/// Error("SOURCE: truncated"), so every caller names its file in its own error type.
template <typename Error = std::runtime_error>
class ByteReader {
 public:
  ByteReader(const std::vector<std::uint8_t>& bytes, std::size_t pos, std::string source)
      : bytes_(bytes), pos_(pos), source_(std::move(source)) {}

  template <typename T>
  T get() {
    static_assert(std::is_arithmetic<T>::value && sizeof(T) <= 8, "get needs a number");
    need(sizeof(T));
    std::uint64_t u = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i)
      u |= static_cast<std::uint64_t>(bytes_[pos_ + i]) << (8 * i);
    pos_ += sizeof(T);
    const auto carrier = static_cast<detail::UnsignedOfSize<sizeof(T)>>(u);
    T v;
    std::memcpy(&v, &carrier, sizeof(T));
    return v;
  }
  std::vector<float> getFloats() {
    const auto n = get<std::uint64_t>();
    if (n > remaining() / sizeof(float)) truncated();
    std::vector<float> v(static_cast<std::size_t>(n));
    for (float& x : v) x = get<float>();
    return v;
  }
  std::string getString() {
    const auto n = get<std::uint64_t>();
    need(n);
    std::string s(bytes_.begin() + static_cast<std::ptrdiff_t>(pos_),
                  bytes_.begin() + static_cast<std::ptrdiff_t>(pos_ + n));
    pos_ += static_cast<std::size_t>(n);
    return s;
  }

  std::size_t position() const { return pos_; }
  std::size_t remaining() const { return pos_ < bytes_.size() ? bytes_.size() - pos_ : 0; }

 private:
  void need(std::uint64_t n) const {
    if (n > remaining()) truncated();
  }
  [[noreturn]] void truncated() const { throw Error(source_ + ": truncated"); }

  const std::vector<std::uint8_t>& bytes_;
  std::size_t pos_;
  std::string source_;
};

}  // namespace pcl_vote3deep
