// KittiEvaluator: average precision of detections against KITTI ground truth, computed by the
// rules of the KITTI object benchmark -- difficulty filters, ignored and neutral ground truth,
// DontCare regions, the 41 score thresholds sampled by recall steps, 11-point and 40-point
// interpolated AP -- for the image-plane, bird's-eye-view and 3D overlaps and for AOS.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "pcl_vote3deep/kitti/kitti_benchmark.h"
#include "pcl_vote3deep/kitti/kitti_label.h"

namespace pcl_vote3deep {

/// The labels (ground truth) or results (detections with scores) of one frame.
struct FrameLabels {
  std::string id;                    ///< frame id, e.g. "000042"
  std::vector<KittiObject> objects;  ///< in file order
};

/// Settings of a bootstrap over frames (KittiEvaluator::bootstrap).
struct KittiBootstrapOptions {
  int resamples = 1000;     ///< resamples drawn, >= 1 (0 in Options: no bootstrap)
  double confidence = 0.9;  ///< central coverage of the interval, in (0, 1)
  std::uint64_t seed = 1;   ///< resample b draws from a generator seeded with seed + b
};

/// A percentile interval of an AP (percent) and the standard deviation of its resampled values.
struct KittiApInterval {
  double lower = 0.0;
  double upper = 0.0;
  double std_error = 0.0;
};

/// How far an AP can move with the frames: the spread of the AP over resamples of the frames
/// (drawn with replacement, as many as the set holds).  Frames are the unit because detections
/// and ground truth are matched within a frame, and a scene's objects are not independent.
struct KittiApBootstrap {
  int resamples = 0;  ///< resamples drawn
  int valid = 0;      ///< resamples whose AP was valid (the class had ground truth or detections)
  double confidence = 0.0;
  KittiApInterval ap_11, ap_40, ap_11_recall, ap_40_recall;
};

/// AP of one metric, class and difficulty, with the precision-recall curve behind it.
struct KittiApResult {
  /// False where the class has neither ground truth (counted in this difficulty) nor detections
  /// ("null" in the JSON), or for AOS when some Car/Pedestrian/Cyclist detection carries no
  /// orientation (alpha -10), as the benchmark then skips orientation.
  bool valid = false;
  int n_gt = 0;          ///< ground-truth objects counted for recall (neither ignored nor neutral)
  int n_detections = 0;  ///< result objects of the class, any size
  double ap_11 = 0.0;    ///< 11-point interpolated AP, percent (recall 0, 0.1, ..., 1)
  double ap_40 = 0.0;    ///< 40-point interpolated AP, percent (recall 1/40, ..., 1)
  /// The same APs sampled at actual recall levels: precision at recall r = the best raw
  /// precision of any threshold whose recall is >= r.  The benchmark (ap_11, ap_40) reads the
  /// interpolated precision at threshold *index* i as if it were recall i/40, which holds for
  /// n_gt >= 40 but caps small sets: with n_gt ground-truth objects a perfect detector scores
  /// ap_11 = ceil(n_gt / 4) / 11 (n_gt = 7: 18.2 %).  For large sets both agree.
  double ap_11_recall = 0.0;
  double ap_40_recall = 0.0;
  /// Precision (percent) at recall 50 % and 80 %, read from the same per-threshold curve as
  /// ap_11_recall (precisionAtRecall): the best raw precision of any threshold whose recall is
  /// >= r, 0 where no threshold reaches r.  How many false detections rank among the true ones
  /// at a useful operating point, which an AP averages away.  For AOS, the orientation
  /// similarity at that recall.
  double precision_at_recall_50 = 0.0;
  double precision_at_recall_80 = 0.0;
  /// Score thresholds chosen by recall steps (at most 41), highest first.
  std::vector<double> thresholds;
  /// Per threshold: recall, uninterpolated precision (orientation similarity for AOS), counts.
  std::vector<double> recall;
  std::vector<double> raw_precision;
  std::vector<int> tp, fp, fn;
  /// The 41 interpolated values the AP is read from: entry i is the maximum of the raw values
  /// at thresholds i, i+1, ...; 0 past the last threshold.
  std::vector<double> precision;
  /// The AP's bootstrap interval over frames; resamples == 0 where it was not computed
  /// (KittiEvaluator::Options::bootstrap).
  KittiApBootstrap bootstrap;
};

/// Two detectors' results on the same frames: their APs and the bootstrap interval of the
/// difference a - b, each resample drawing the same frames for both (a paired bootstrap).
struct KittiApComparison {
  KittiApResult a, b;           ///< on all frames
  KittiApBootstrap difference;  ///< intervals of AP(a) - AP(b), percentage points
  double share_a_better = 0.0;  ///< share of valid resamples where AP_11(a) > AP_11(b)
  double share_b_better = 0.0;  ///< ... and AP_11(a) < AP_11(b) (the rest are ties)
};

/// A paired comparison of one metric, class and difficulty (KittiEvaluator::compare).
struct KittiComparisonEntry {
  KittiMetric metric = KittiMetric::kImage;
  KittiClass cls = KittiClass::kCar;
  KittiDifficulty difficulty = KittiDifficulty::kModerate;
  KittiApComparison comparison;
};

/// Results of all computed metrics, classes and difficulties.
class KittiEvaluationResult {
 public:
  const KittiApResult& get(KittiMetric metric, KittiClass cls, KittiDifficulty difficulty) const;
  KittiApResult& get(KittiMetric metric, KittiClass cls, KittiDifficulty difficulty);
  /// Whether a metric was computed.
  bool hasMetric(KittiMetric metric) const { return computed_[static_cast<int>(metric)]; }
  void setMetricComputed(KittiMetric metric, bool computed = true) {
    computed_[static_cast<int>(metric)] = computed;
  }
  /// Computed metrics in the order image, bev, 3d, aos.
  std::vector<KittiMetric> metrics() const;
  /// Number of frames evaluated.
  std::size_t num_frames = 0;

 private:
  std::array<bool, 4> computed_{{false, false, false, false}};
  std::array<std::array<std::array<KittiApResult, 3>, 3>, 4> results_;
};

/// The scores of one class's true and false detections when every detection is taken (the
/// benchmark's lowest threshold): true = matched to counted ground truth by the benchmark's
/// counting pass (the best overlap; of equal overlaps the first in the file), false = counted and
/// matched to nothing (neither ignored, nor matched to ignored ground truth, nor in a DontCare
/// region), by the benchmark's matching at the metric's minimum overlap.
struct KittiScoreSamples {
  std::vector<double> true_scores;
  std::vector<double> false_scores;
  int n_gt = 0;  ///< ground truth counted
};

class KittiEvaluator {
 public:
  using Ptr = std::shared_ptr<KittiEvaluator>;
  using ConstPtr = std::shared_ptr<const KittiEvaluator>;

  struct Options {
    bool loose_overlap = false;  ///< 0.5 / 0.25 / 0.25 instead of 0.7 / 0.5 / 0.5
    bool image = true;           ///< 2D image-box AP (uses each result's bbox fields)
    bool orientation = true;     ///< AOS (computed on the image matches; needs `image`)
    bool bev = true;             ///< bird's-eye-view AP
    bool box3d = true;           ///< 3D AP
    /// Resamples > 0: every KittiApResult of evaluate() also carries its bootstrap interval.
    KittiBootstrapOptions bootstrap{0, 0.9, 1};
    /// Enables the metrics one name selects: "image" (2D AP and AOS), "bev", "3d" or "all", as
    /// vote3deep_eval --metric and the Python evaluate() spell them.  Throws
    /// std::invalid_argument naming the name for anything else.
    void selectMetrics(const std::string& name);
  };

  KittiEvaluator() = default;
  explicit KittiEvaluator(const Options& options) : options_(options) {}

  void setOptions(const Options& options) { options_ = options; }
  const Options& getOptions() const { return options_; }

  /// Evaluates every enabled metric for Car, Pedestrian and Cyclist at all difficulties.
  /// ground_truth[i] and results[i] must be the same frame (same id, or both ids empty); throws
  /// std::invalid_argument otherwise.  A frame without detections has an empty results entry.
  KittiEvaluationResult evaluate(const std::vector<FrameLabels>& ground_truth,
                                 const std::vector<FrameLabels>& results) const;

  /// One metric, class and difficulty (kAos gives the orientation similarity curve).
  KittiApResult evaluate(const std::vector<FrameLabels>& ground_truth,
                         const std::vector<FrameLabels>& results, KittiMetric metric,
                         KittiClass cls, KittiDifficulty difficulty) const;

  /// The true and false detections' scores of one metric (not kAos), class and difficulty
  /// (KittiScoreSamples).  Throws std::invalid_argument for misaligned frames or kAos.
  KittiScoreSamples scoreSamples(const std::vector<FrameLabels>& ground_truth,
                                 const std::vector<FrameLabels>& results, KittiMetric metric,
                                 KittiClass cls, KittiDifficulty difficulty) const;

  /// Percentile-bootstrap interval of one metric, class and difficulty over the frames: each
  /// resample evaluates ground_truth.size() frames drawn with replacement (overlaps computed
  /// once).  Throws std::invalid_argument for mismatched or no frames, resamples < 1, or a
  /// confidence outside (0, 1).
  KittiApBootstrap bootstrap(const std::vector<FrameLabels>& ground_truth,
                             const std::vector<FrameLabels>& results, KittiMetric metric,
                             KittiClass cls, KittiDifficulty difficulty,
                             const KittiBootstrapOptions& options = KittiBootstrapOptions()) const;

  /// Paired bootstrap of two result sets on the same ground truth: whether a difference in AP
  /// holds beyond the frames drawn.  Throws like bootstrap(), and for results_b misaligned with
  /// ground_truth.
  KittiApComparison compare(const std::vector<FrameLabels>& ground_truth,
                            const std::vector<FrameLabels>& results_a,
                            const std::vector<FrameLabels>& results_b, KittiMetric metric,
                            KittiClass cls, KittiDifficulty difficulty,
                            const KittiBootstrapOptions& options = KittiBootstrapOptions()) const;

  /// compare() for every metric evaluate() computes (Options: image, bev, box3d, orientation),
  /// class and difficulty, in evaluate()'s metric order (KittiEvaluationResult::metrics()), then
  /// class, then difficulty: the frames are converted once, their overlaps computed once per
  /// metric, and AOS comes from the image metric's resamples (one pass of the curves for both).
  /// The same figures as the single calls.  Throws like compare().
  std::vector<KittiComparisonEntry> compare(
      const std::vector<FrameLabels>& ground_truth, const std::vector<FrameLabels>& results_a,
      const std::vector<FrameLabels>& results_b,
      const KittiBootstrapOptions& options = KittiBootstrapOptions()) const;

 private:
  Options options_;
};

/// The benchmark's score thresholds: sorts the true-positive scores (highest first) and keeps
/// the score at which recall (over n_gt objects) is nearest each of the steps 0, 1/40, 2/40, ...
/// (the last score is always kept).  With fewer than 41 objects every object's score is kept,
/// so a perfect detector reaches only n_gt of the 41 samples.
std::vector<double> kittiScoreThresholds(std::vector<double> tp_scores, int n_gt);

/// 11-point AP in percent from the 41 interpolated values: mean of entries 0, 4, ..., 40.
double kittiAp11(const std::vector<double>& precision41);
/// 40-point AP in percent: mean of entries 1, 2, ..., 40.
double kittiAp40(const std::vector<double>& precision41);
/// AP sampled at actual recall levels (points 11: recall 0, 0.1, ..., 1; 40: 1/40, ..., 1) from
/// per-threshold recall and raw precision: the precision at r is the best raw value of any
/// threshold with recall >= r (KittiApResult::ap_11_recall).  Throws std::invalid_argument for
/// other point counts.
double recallSampledAp(const std::vector<double>& recall, const std::vector<double>& raw,
                       int points);
/// The precision at recall r (a fraction in [0, 1]) from per-threshold recall and raw precision:
/// the best raw value of any threshold with recall >= r (up to 1e-12), 0 where none reaches r.
/// recallSampledAp averages it over its recall points.
double precisionAtRecall(const std::vector<double>& recall, const std::vector<double>& raw,
                         double r);

}  // namespace pcl_vote3deep
