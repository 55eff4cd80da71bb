// The annotators' boxes of simulated objects (see label_annotation.h).
#include "pcl_vote3deep/simulation/label_annotation.h"

#include <algorithm>

#include "pcl_vote3deep/kitti/kitti_label_convention.h"

namespace pcl_vote3deep {

namespace {

// A dimension drawn around the body: normal about `mean` with the labels' spread, at most 2.5
// spreads above the labels' mean, and never smaller than the body (`tight`).  `mean` sits below
// the labels' mean by what the floor at the body adds (fitted so that the simulated labels'
// mean matches KITTI's; test/simulation/test_label_annotation.cpp holds them to the real ones).
float drawnAround(float tight, float mean, const KittiLabelDimension& labels, SimRandom& rng) {
  const double cap = labels.mean + 2.5 * labels.sd;
  const double drawn = std::min(rng.normal(mean, labels.sd), cap);
  return std::max(tight, static_cast<float>(drawn));
}

// Where the draw is centred (m): the labels' mean less the floor's average lift, per class and
// dimension.
constexpr float kPedestrianLengthDraw = 0.83f;
constexpr float kPedestrianWidthDraw = 0.58f;
constexpr float kCyclistWidthDraw = 0.55f;

}  // namespace

OrientedBox annotatedLabelBox(const OrientedBox& tight, ObjectClass c, SimRandom& rng) {
  OrientedBox box = tight;
  if (c == ObjectClass::Pedestrian) {
    const KittiLabelConvention k = *kittiLabelConvention("Pedestrian");
    box.length = drawnAround(tight.length, kPedestrianLengthDraw, k.length, rng);
    box.width = drawnAround(tight.width, kPedestrianWidthDraw, k.width, rng);
  } else if (c == ObjectClass::Cyclist) {
    const KittiLabelConvention k = *kittiLabelConvention("Cyclist");
    box.width = drawnAround(tight.width, kCyclistWidthDraw, k.width, rng);
  }
  return box;
}

SimRandom annotationRandom(std::uint64_t seed, std::uint64_t index) {
  return SimRandom(seed, 0x414E4E4Full /* "ANNO" */, index);
}

}  // namespace pcl_vote3deep
