// Wilson's score interval (see proportion_interval.h).
#include "pcl_vote3deep/evaluation/proportion_interval.h"

#include <algorithm>
#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <stdexcept>

namespace pcl_vote3deep {

ProportionInterval wilsonInterval(int k, int n, double confidence) {
  if (k < 0 || k > n) throw std::invalid_argument("wilsonInterval: k must lie in [0, n]");
  if (!(confidence > 0.0 && confidence < 1.0))
    throw std::invalid_argument("wilsonInterval: confidence must lie in (0, 1)");
  ProportionInterval out;
  if (n == 0) return out;
  const double z =
      boost::math::quantile(boost::math::normal_distribution<double>(), 0.5 + 0.5 * confidence);
  const double p = static_cast<double>(k) / n, z2 = z * z / n;
  const double centre = (p + 0.5 * z2) / (1.0 + z2);
  const double half = z * std::sqrt(p * (1.0 - p) / n + 0.25 * z2 / n) / (1.0 + z2);
  out.estimate = p;
  out.lower = std::max(0.0, centre - half);
  out.upper = std::min(1.0, centre + half);
  if (k == 0) out.lower = 0.0;
  if (k == n) out.upper = 1.0;
  return out;
}

}  // namespace pcl_vote3deep
