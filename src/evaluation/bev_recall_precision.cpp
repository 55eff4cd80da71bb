// Recall and precision by range in the bird's-eye view (see bev_recall_precision.h).
#include "pcl_vote3deep/evaluation/bev_recall_precision.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>

namespace pcl_vote3deep {

std::vector<std::size_t> rankedDetections(const BevFrame& f, const std::string& type,
                                          float threshold) {
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < f.detections.size(); ++i)
    if (f.detections[i].type == type && f.detections[i].score >= threshold) order.push_back(i);
  std::stable_sort(order.begin(), order.end(), [&f](std::size_t a, std::size_t b) {
    return f.detections[a].score > f.detections[b].score;
  });
  return order;
}

std::vector<BevRangeCounts> bevRecallPrecisionByRange(const std::vector<BevFrame>& frames,
                                                      const BevMatchParameters& params,
                                                      const std::vector<KittiRangeBin>& bins) {
  if (!(params.min_overlap > 0.0 && params.min_overlap <= 1.0))
    throw std::invalid_argument("bevRecallPrecisionByRange: min_overlap must lie in (0, 1]");
  if (bins.empty()) throw std::invalid_argument("bevRecallPrecisionByRange: no range bins");
  std::vector<BevRangeCounts> out(bins.size() + 1);
  for (std::size_t b = 0; b < bins.size(); ++b) out[b].bin = bins[b];
  out.back().bin = KittiRangeBin{};
  auto add = [&](const OrientedBox& box, auto&& count) {
    const double r = box.bottom_center.head<2>().norm();
    for (std::size_t b = 0; b < bins.size(); ++b)
      if (bins[b].contains(r)) count(out[b]);
    count(out.back());
  };
  for (const BevFrame& f : frames) {
    const std::vector<std::size_t> order = rankedDetections(f, params.type, params.threshold);
    std::vector<char> taken(f.truths.size(), 0);
    for (const std::size_t i : order) {
      const OrientedBox& d = f.detections[i].box;
      int best = -1;
      double best_overlap = params.min_overlap;
      bool on_neighbour = false;
      for (std::size_t t = 0; t < f.truths.size(); ++t) {
        const BevTruth& truth = f.truths[t];
        const bool same = truth.type == params.type;
        const bool neighbour =
            std::find(params.neighbour_types.begin(), params.neighbour_types.end(), truth.type) !=
            params.neighbour_types.end();
        if ((!same && !neighbour) || (same && taken[t])) continue;
        const double o = bevOverlap(d, truth.box);
        if (o < params.min_overlap) continue;
        if (neighbour) {
          on_neighbour = true;
        } else if (o >= best_overlap) {
          best = static_cast<int>(t), best_overlap = o;
        }
      }
      if (best >= 0) taken[static_cast<std::size_t>(best)] = 1;
      const bool counted_match = best >= 0 && f.truths[static_cast<std::size_t>(best)].counted;
      const bool ignored = !counted_match && (best >= 0 || on_neighbour);
      add(d, [&](BevRangeCounts& c) {
        if (ignored) {
          ++c.ignored_detections;
          return;
        }
        ++c.detections;
        if (counted_match) ++c.true_detections;
      });
    }
    for (std::size_t t = 0; t < f.truths.size(); ++t) {
      const BevTruth& truth = f.truths[t];
      if (truth.type != params.type || !truth.counted) continue;
      add(truth.box, [&](BevRangeCounts& c) {
        ++c.truths;
        if (taken[t]) ++c.found;
      });
    }
  }
  return out;
}

}  // namespace pcl_vote3deep
