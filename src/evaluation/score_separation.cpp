// The separation of true and false detections' scores (see score_separation.h).
#include "pcl_vote3deep/evaluation/score_separation.h"

#include <limits>

#include "pcl_vote3deep/common/order_statistics.h"
#include "pcl_vote3deep/evaluation/area_under_roc_curve.h"

namespace pcl_vote3deep {

namespace {

/// The nearest-rank quantile q of a sample; NaN for an empty one.
double quantileOf(const std::vector<double>& values, double q) {
  return values.empty() ? std::numeric_limits<double>::quiet_NaN()
                        : nearestRankPercentile(values, 100.0 * q);
}

}  // namespace

ScoreSeparation scoreSeparation(const KittiScoreSamples& samples) {
  ScoreSeparation s;
  s.n_true = samples.true_scores.size();
  s.n_false = samples.false_scores.size();
  for (std::size_t i = 0; i < kScoreQuantiles.size(); ++i) {
    s.true_quantiles[i] = quantileOf(samples.true_scores, kScoreQuantiles[i]);
    s.false_quantiles[i] = quantileOf(samples.false_scores, kScoreQuantiles[i]);
  }
  if (s.n_true == 0 || s.n_false == 0) {
    s.auc = std::numeric_limits<double>::quiet_NaN();
    return s;
  }
  std::vector<double> scores = samples.true_scores;
  scores.insert(scores.end(), samples.false_scores.begin(), samples.false_scores.end());
  std::vector<int> labels(s.n_true, 1);
  labels.resize(scores.size(), 0);
  s.auc = areaUnderRocCurve(scores, labels);
  return s;
}

std::vector<KittiScoreSeparationEntry> kittiScoreSeparations(
    const KittiEvaluator& evaluator, const std::vector<FrameLabels>& ground_truth,
    const std::vector<FrameLabels>& results, const std::vector<KittiMetric>& metrics,
    KittiDifficulty difficulty) {
  std::vector<KittiScoreSeparationEntry> out;
  for (KittiMetric m : metrics) {
    if (m == KittiMetric::kAos) continue;
    for (KittiClass cls : kKittiClasses) {
      KittiScoreSeparationEntry e;
      e.metric = m;
      e.cls = cls;
      e.difficulty = difficulty;
      e.separation =
          scoreSeparation(evaluator.scoreSamples(ground_truth, results, m, cls, difficulty));
      out.push_back(e);
    }
  }
  return out;
}

}  // namespace pcl_vote3deep
