#include "pcl_vote3deep/detection/centre_refinement.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "pcl_vote3deep/common/order_statistics.h"

namespace pcl_vote3deep {

Eigen::Vector2f refineCentreAcrossRay(const std::vector<Eigen::Vector2f>& points,
                                      const Eigen::Vector2f& centre, const Eigen::Vector2f& sensor,
                                      int min_points) {
  if (!centre.allFinite() || !sensor.allFinite())
    throw std::invalid_argument("refineCentreAcrossRay: non-finite centre or sensor");
  const Eigen::Vector2f ray = centre - sensor;
  const float range = ray.norm();
  if (!(range > 1e-6f)) return centre;
  const Eigen::Vector2f across(-ray.y() / range, ray.x() / range);
  double sum = 0.0;
  int n = 0;
  for (const Eigen::Vector2f& p : points) {
    if (!p.allFinite()) continue;
    sum += static_cast<double>(across.dot(p - centre));
    ++n;
  }
  if (n == 0 || n < min_points) return centre;
  return centre + static_cast<float>(sum / n) * across;
}

std::optional<float> groundHeight(std::vector<float> heights, int min_points) {
  heights.erase(
      std::remove_if(heights.begin(), heights.end(), [](float h) { return !std::isfinite(h); }),
      heights.end());
  if (heights.empty() || heights.size() < static_cast<std::size_t>(std::max(1, min_points)))
    return std::nullopt;
  return static_cast<float>(median(std::move(heights)));
}

}  // namespace pcl_vote3deep
