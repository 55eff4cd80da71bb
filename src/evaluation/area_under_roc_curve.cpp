// The area under a ROC curve (see area_under_roc_curve.h).
#include "pcl_vote3deep/evaluation/area_under_roc_curve.h"

#include <algorithm>
#include <cstddef>
#include <numeric>
#include <stdexcept>

namespace pcl_vote3deep {

double areaUnderRocCurve(const std::vector<double>& scores, const std::vector<int>& labels) {
  if (scores.size() != labels.size())
    throw std::invalid_argument("areaUnderRocCurve: one label per score expected");
  std::vector<std::size_t> order(scores.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return scores[a] < scores[b]; });
  // Sum of the positives' mid-ranks (1-based), ties sharing their average rank.
  double rank_sum = 0;
  std::size_t n1 = 0;
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j < order.size() && scores[order[j]] == scores[order[i]]) ++j;
    const double mid = 0.5 * static_cast<double>(i + 1 + j);
    for (std::size_t k = i; k < j; ++k)
      if (labels[order[k]] == 1) {
        rank_sum += mid;
        ++n1;
      }
    i = j;
  }
  const std::size_t n0 = scores.size() - n1;
  if (n1 == 0 || n0 == 0) throw std::invalid_argument("areaUnderRocCurve: both classes needed");
  const double u = rank_sum - 0.5 * static_cast<double>(n1) * static_cast<double>(n1 + 1);
  return u / (static_cast<double>(n1) * static_cast<double>(n0));
}

}  // namespace pcl_vote3deep
