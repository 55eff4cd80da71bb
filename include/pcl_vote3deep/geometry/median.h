// Median of a sample: the one definition the modules, apps and benchmarks share.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace pcl_vote3deep {

/// The element of rank n / 2 (0-based) of [first, last), which it reorders (no copy, for hot
/// loops over a buffer of their own): the median for an odd count, the upper of the two middle
/// values for an even one -- always one of the samples.  The range must not be empty.
template <typename RandomIt>
auto medianElementInPlace(RandomIt first, RandomIt last) {
  const RandomIt mid = first + (last - first) / 2;
  std::nth_element(first, mid, last);
  return *mid;
}

/// medianElementInPlace of a copy of `v` (a measured time, a ring's elevation); T() for an
/// empty sample.
template <typename T>
T medianElement(std::vector<T> v) {
  return v.empty() ? T() : medianElementInPlace(v.begin(), v.end());
}

/// The median of `v`: the middle value, or the mean of the two middle values for an even count.
/// 0 for an empty sample.
template <typename T>
double median(std::vector<T> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? static_cast<double>(v[m])
                      : 0.5 * (static_cast<double>(v[m - 1]) + static_cast<double>(v[m]));
}

}  // namespace pcl_vote3deep
