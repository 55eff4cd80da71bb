#include "pcl_vote3deep/training/class_box.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pcl_vote3deep {

ObjectBox percentileClassBox(const std::vector<OrientedBox>& boxes, double percentile) {
  if (boxes.empty()) throw std::invalid_argument("percentileClassBox: no boxes");
  if (!(percentile > 0.0 && percentile <= 100.0))
    throw std::invalid_argument("percentileClassBox: percentile must be in (0, 100]");
  const std::size_t n = boxes.size();
  std::size_t rank = static_cast<std::size_t>(std::ceil(percentile / 100.0 * n - 1e-9));
  rank = std::min(std::max<std::size_t>(rank, 1), n);
  auto pick = [&](float OrientedBox::*field) {
    std::vector<float> v;
    v.reserve(n);
    for (const OrientedBox& b : boxes) v.push_back(b.*field);
    std::nth_element(v.begin(), v.begin() + (rank - 1), v.end());
    return v[rank - 1];
  };
  return ObjectBox{pick(&OrientedBox::length), pick(&OrientedBox::width),
                   pick(&OrientedBox::height)};
}

}  // namespace pcl_vote3deep
