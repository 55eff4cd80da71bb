// Greedy 3D non-maximum suppression (see non_maximum_suppression.h).
#include "pcl_vote3deep/detection/non_maximum_suppression.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

namespace pcl_vote3deep {

namespace {
bool ranksBefore(const Detection& a, const Detection& b) {
  if (a.score != b.score) return a.score > b.score;
  if (a.orientation_bin != b.orientation_bin) return a.orientation_bin < b.orientation_bin;
  const Eigen::Vector3f& p = a.box.bottom_center;
  const Eigen::Vector3f& q = b.box.bottom_center;
  return std::make_tuple(p.x(), p.y(), p.z()) < std::make_tuple(q.x(), q.y(), q.z());
}
}  // namespace

std::vector<Detection> nonMaximumSuppression(std::vector<Detection> detections,
                                             double overlap_threshold, NmsOverlap overlap,
                                             int max_kept) {
  // NaN scores never win: they are removed first.
  detections.erase(std::remove_if(detections.begin(), detections.end(),
                                  [](const Detection& d) { return !std::isfinite(d.score); }),
                   detections.end());
  std::sort(detections.begin(), detections.end(), ranksBefore);
  std::map<std::string, std::vector<std::size_t>> kept_by_class;
  std::vector<Detection> kept;
  for (std::size_t i = 0; i < detections.size(); ++i) {
    const Detection& d = detections[i];
    std::vector<std::size_t>& same = kept_by_class[d.class_name];
    if (max_kept > 0 && static_cast<int>(same.size()) >= max_kept) continue;
    bool suppressed = false;
    for (std::size_t k : same) {
      const double o = overlap == NmsOverlap::k3d ? overlap3d(d.box, kept[k].box)
                                                  : bevOverlap(d.box, kept[k].box);
      if (o > overlap_threshold) {
        suppressed = true;
        break;
      }
    }
    if (suppressed) continue;
    same.push_back(kept.size());
    kept.push_back(d);
  }
  return kept;
}

}  // namespace pcl_vote3deep
