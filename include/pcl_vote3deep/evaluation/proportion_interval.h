// ProportionInterval: a confidence interval for a share k of n (a recall, a precision) from the
// binomial distribution: Wilson's score interval, which stays inside [0, 1] and is honest at
// k = 0 and k = n where the normal approximation collapses to a point.  For the small real
// judging sets, where a bootstrap over three scans cannot resample anything useful, the objects
// are the unit (they are not independent within a scan: the interval is a lower bound on the
// uncertainty).
#pragma once

namespace pcl_vote3deep {

struct ProportionInterval {
  double estimate = 0.0;  ///< k / n (0 for n = 0)
  double lower = 0.0;
  double upper = 1.0;
};

/// Wilson's score interval of k successes in n trials at two-sided confidence `confidence`
/// (0.9: 90 %).  n = 0 gives [0, 1].  Throws std::invalid_argument for k < 0, k > n or a
/// confidence outside (0, 1).
ProportionInterval wilsonInterval(int k, int n, double confidence = 0.9);

}  // namespace pcl_vote3deep
