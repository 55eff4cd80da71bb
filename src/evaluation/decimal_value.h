// decimalValue: the double a label file's decimal text stands for, recovered from the float
// KittiObject stores it in (internal to the evaluation module).
//
// The benchmark reads label fields as doubles, so "0.15" compares equal to 0.15 and a box from
// 181.78 to 221.78 is exactly 40 px high.  KittiObject holds floats; widening float(0.15) gives
// 0.15000000596..., which would flip such comparisons.  The shortest decimal string that
// round-trips to the float (std::to_chars) is the text of the file for any field with at most 7
// significant digits, so parsing that string as a double restores the benchmark's value.
#pragma once

#include <charconv>
#include <cstdlib>
#include <string>

namespace pcl_vote3deep {
namespace detail {

inline double decimalValue(float value) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof(buf) - 1, value);
  if (res.ec != std::errc()) return static_cast<double>(value);
  *res.ptr = '\0';
  return std::strtod(buf, nullptr);
}

}  // namespace detail
}  // namespace pcl_vote3deep
