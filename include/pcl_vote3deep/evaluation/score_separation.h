// ScoreSeparation: how well a detector's scores tell its true detections from its false ones --
// the quantiles of both score distributions and the AUC of true against false.  An AP mixes
// finding objects with ranking them; on real scans a detector can find most cars and still rank
// many of them under its false detections (issue 25), which these figures isolate, for real and
// simulated frames alike.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "pcl_vote3deep/evaluation/kitti_evaluator.h"

namespace pcl_vote3deep {

/// The quantiles ScoreSeparation reports: 10, 25, 50, 75 and 90 %.
constexpr std::array<double, 5> kScoreQuantiles{{0.1, 0.25, 0.5, 0.75, 0.9}};

struct ScoreSeparation {
  std::size_t n_true = 0, n_false = 0;
  /// Nearest-rank quantiles (kScoreQuantiles; nearestRankPercentile, common/order_statistics.h)
  /// of the true and the false detections' scores; NaN where there are none.
  std::array<double, 5> true_quantiles{}, false_quantiles{};
  /// The probability that a random true detection scores above a random false one (ties half;
  /// areaUnderRocCurve); NaN unless both kinds are present.
  double auc = 0.0;
};

/// The separation of a class's true and false detections (KittiEvaluator::scoreSamples).
ScoreSeparation scoreSeparation(const KittiScoreSamples& samples);

/// One metric's, class's and difficulty's separation.
struct KittiScoreSeparationEntry {
  KittiMetric metric = KittiMetric::kImage;
  KittiClass cls = KittiClass::kCar;
  KittiDifficulty difficulty = KittiDifficulty::kModerate;
  ScoreSeparation separation;
};

/// scoreSeparation for every metric of `metrics` (kAos skipped) and class at `difficulty`, in
/// that order (metric, then class).
std::vector<KittiScoreSeparationEntry> kittiScoreSeparations(
    const KittiEvaluator& evaluator, const std::vector<FrameLabels>& ground_truth,
    const std::vector<FrameLabels>& results, const std::vector<KittiMetric>& metrics,
    KittiDifficulty difficulty = KittiDifficulty::kModerate);

}  // namespace pcl_vote3deep
