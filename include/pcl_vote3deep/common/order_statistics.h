// Order statistics of a sample -- medians, percentiles and quantiles: the one home of each
// definition the modules, apps and benchmarks use, so no module keeps a copy of its own.
#pragma once

#include <algorithm>
#include <cmath>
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

/// The nearest-rank percentile of `v` (p in (0, 100]): the element of rank ceil(p / 100 * n)
/// (1-based) of the sorted sample -- always one of the samples (the class box of the training
/// labels).  The sample must not be empty.
template <typename T>
T nearestRankPercentile(std::vector<T> v, double percentile) {
  const std::size_t n = v.size();
  std::size_t rank = static_cast<std::size_t>(std::ceil(percentile / 100.0 * n - 1e-9));
  rank = std::min(std::max<std::size_t>(rank, 1), n);
  std::nth_element(v.begin(), v.begin() + (rank - 1), v.end());
  return v[rank - 1];
}

/// The q-quantile (q in [0, 1]) of a sorted, non-empty sample by linear interpolation between
/// its order statistics (position q (n - 1); the bootstrap's percentile intervals).
inline double interpolatedQuantile(const std::vector<double>& sorted, double q) {
  const double pos = q * static_cast<double>(sorted.size() - 1);
  const std::size_t i = static_cast<std::size_t>(std::floor(pos));
  const std::size_t j = std::min(i + 1, sorted.size() - 1);
  return sorted[i] + (pos - static_cast<double>(i)) * (sorted[j] - sorted[i]);
}

}  // namespace pcl_vote3deep
