#include "pcl_vote3deep/training/class_box.h"

#include <stdexcept>
#include <utility>

#include "pcl_vote3deep/common/order_statistics.h"

namespace pcl_vote3deep {

ObjectBox percentileClassBox(const std::vector<OrientedBox>& boxes, double percentile) {
  if (boxes.empty()) throw std::invalid_argument("percentileClassBox: no boxes");
  if (!(percentile > 0.0 && percentile <= 100.0))
    throw std::invalid_argument("percentileClassBox: percentile must be in (0, 100]");
  auto pick = [&](float OrientedBox::*field) {
    std::vector<float> v;
    v.reserve(boxes.size());
    for (const OrientedBox& b : boxes) v.push_back(b.*field);
    return nearestRankPercentile(std::move(v), percentile);
  };
  return ObjectBox{pick(&OrientedBox::length), pick(&OrientedBox::width),
                   pick(&OrientedBox::height)};
}

}  // namespace pcl_vote3deep
