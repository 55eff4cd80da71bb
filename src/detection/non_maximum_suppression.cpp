// Greedy 3D non-maximum suppression (see non_maximum_suppression.h).
#include "pcl_vote3deep/detection/non_maximum_suppression.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>
#include <unordered_map>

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
  return nonMaximumSuppression(std::move(detections), {}, overlap_threshold, overlap, max_kept);
}

std::vector<Detection> nonMaximumSuppression(
    std::vector<Detection> detections, const std::map<std::string, double>& overlap_thresholds,
    double default_threshold, NmsOverlap overlap, int max_kept) {
  // NaN scores never win: they are removed first.
  detections.erase(std::remove_if(detections.begin(), detections.end(),
                                  [](const Detection& d) { return !std::isfinite(d.score); }),
                   detections.end());
  std::sort(detections.begin(), detections.end(), ranksBefore);
  // Kept boxes are bucketed by class and a 2 m ground grid, so each candidate is compared only
  // with kept boxes whose footprints can reach it (circumscribed circles within reach).
  constexpr double kBucket = 2.0;
  struct Kept {
    std::size_t index;
    double radius;
  };
  std::map<std::string, std::unordered_map<std::uint64_t, std::vector<Kept>>> buckets;
  std::map<std::string, int> kept_count;
  std::map<std::string, double> max_radius;
  auto bucketKey = [](std::int64_t bx, std::int64_t by) {
    return (static_cast<std::uint64_t>(bx) << 32) ^ static_cast<std::uint64_t>(by & 0xffffffff);
  };
  std::vector<Detection> kept;
  for (std::size_t i = 0; i < detections.size(); ++i) {
    const Detection& d = detections[i];
    int& count = kept_count[d.class_name];
    if (max_kept > 0 && count >= max_kept) continue;
    const auto own = overlap_thresholds.find(d.class_name);
    const double overlap_threshold =
        own != overlap_thresholds.end() ? own->second : default_threshold;
    auto& grid = buckets[d.class_name];
    const double r = 0.5 * std::hypot(d.box.length, d.box.width);
    const double cx = d.box.bottom_center.x(), cy = d.box.bottom_center.y();
    if (!std::isfinite(cx) || !std::isfinite(cy) || !std::isfinite(r)) continue;
    double& rmax = max_radius[d.class_name];
    const double reach = r + std::max(rmax, r);
    const auto b0x = static_cast<std::int64_t>(std::floor((cx - reach) / kBucket));
    const auto b1x = static_cast<std::int64_t>(std::floor((cx + reach) / kBucket));
    const auto b0y = static_cast<std::int64_t>(std::floor((cy - reach) / kBucket));
    const auto b1y = static_cast<std::int64_t>(std::floor((cy + reach) / kBucket));
    bool suppressed = false;
    for (std::int64_t bx = b0x; bx <= b1x && !suppressed; ++bx)
      for (std::int64_t by = b0y; by <= b1y && !suppressed; ++by) {
        const auto it = grid.find(bucketKey(bx, by));
        if (it == grid.end()) continue;
        for (const Kept& k : it->second) {
          const OrientedBox& o = kept[k.index].box;
          if (std::hypot(o.bottom_center.x() - cx, o.bottom_center.y() - cy) > r + k.radius)
            continue;  // footprints cannot meet
          const double ov = overlap == NmsOverlap::k3d ? overlap3d(d.box, o) : bevOverlap(d.box, o);
          if (ov > overlap_threshold) {
            suppressed = true;
            break;
          }
        }
      }
    if (suppressed) continue;
    grid[bucketKey(static_cast<std::int64_t>(std::floor(cx / kBucket)),
                   static_cast<std::int64_t>(std::floor(cy / kBucket)))]
        .push_back(Kept{kept.size(), r});
    rmax = std::max(rmax, r);
    ++count;
    kept.push_back(d);
  }
  return kept;
}

}  // namespace pcl_vote3deep
