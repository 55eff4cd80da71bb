// Range bins of the KITTI evaluation (see range_bins.h).
#include "pcl_vote3deep/evaluation/range_bins.h"

#include <cmath>
#include <stdexcept>

#include "pcl_vote3deep/common/number_text.h"

namespace pcl_vote3deep {

std::string KittiRangeBin::key() const {
  if (std::isinf(max_m)) return numberText(min_m) + "+";
  return numberText(min_m) + "-" + numberText(max_m);
}

std::vector<KittiRangeBin> kittiDefaultRangeBins() {
  return {{0.0, 20.0}, {20.0, 40.0}, {40.0, std::numeric_limits<double>::infinity()}};
}

double kittiObjectRange(const KittiObject& object) {
  // The box centre and its bottom centre (KittiObject::location) share the ground-plane position.
  const double dx = static_cast<double>(object.location.x()) - kKittiLidarOriginX;
  const double dz = static_cast<double>(object.location.z()) - kKittiLidarOriginZ;
  return std::hypot(dx, dz);
}

std::vector<FrameLabels> selectRangeBin(const std::vector<FrameLabels>& frames,
                                        const KittiRangeBin& bin) {
  std::vector<FrameLabels> out(frames.size());
  for (std::size_t f = 0; f < frames.size(); ++f) {
    out[f].id = frames[f].id;
    for (const KittiObject& o : frames[f].objects)
      if (o.isDontCare() || bin.contains(kittiObjectRange(o))) out[f].objects.push_back(o);
  }
  return out;
}

std::vector<KittiRangeEvaluation> evaluateByRange(const KittiEvaluator& evaluator,
                                                  const std::vector<FrameLabels>& ground_truth,
                                                  const std::vector<FrameLabels>& results,
                                                  const std::vector<KittiRangeBin>& bins) {
  for (std::size_t b = 0; b < bins.size(); ++b) {
    if (!(bins[b].min_m < bins[b].max_m) || bins[b].min_m < 0.0)
      throw std::invalid_argument("evaluateByRange: bin " + bins[b].key() +
                                  " is empty or starts below 0");
    if (b > 0 && bins[b].min_m < bins[b - 1].max_m)
      throw std::invalid_argument("evaluateByRange: bin " + bins[b].key() + " overlaps bin " +
                                  bins[b - 1].key());
  }
  std::vector<KittiRangeEvaluation> out;
  out.reserve(bins.size());
  for (const KittiRangeBin& bin : bins)
    out.push_back(
        {bin, evaluator.evaluate(selectRangeBin(ground_truth, bin), selectRangeBin(results, bin))});
  return out;
}

}  // namespace pcl_vote3deep
