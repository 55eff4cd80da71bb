// Bootstrap intervals over frames (see kitti_bootstrap.h and KittiEvaluator::bootstrap): each
// resample draws the frames with replacement from its own generator, evaluates the drawn set as
// the benchmark would, and the intervals are percentiles of the resampled APs.
#include "kitti_bootstrap.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <utility>

#include "pcl_vote3deep/common/order_statistics.h"

namespace pcl_vote3deep {
namespace kitti_eval {

namespace {

/// Percentile interval (linear interpolation between order statistics) and standard deviation.
KittiApInterval percentileInterval(std::vector<double> v, double confidence) {
  KittiApInterval out;
  if (v.empty()) return out;
  std::sort(v.begin(), v.end());
  const double tail = 0.5 * (1.0 - confidence);
  out.lower = interpolatedQuantile(v, tail);
  out.upper = interpolatedQuantile(v, 1.0 - tail);
  double mean = 0.0;
  for (double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  double ss = 0.0;
  for (double x : v) ss += (x - mean) * (x - mean);
  out.std_error = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0;
  return out;
}

/// What one resample gives: valid, ap_11, ap_40, ap_11_recall, ap_40_recall.
using Drawn = std::array<double, 5>;

Drawn drawnValues(const KittiApResult& r) {
  return {r.valid ? 1.0 : 0.0, r.ap_11, r.ap_40, r.ap_11_recall, r.ap_40_recall};
}

/// The frames resample b draws: nf indices with replacement, from its own generator (seed + b),
/// so a resample is the same whatever the thread that draws it.
std::vector<std::size_t> resampleOrder(std::size_t nf, const KittiBootstrapOptions& options,
                                       int b) {
  std::mt19937_64 rng(options.seed + static_cast<std::uint64_t>(b));
  std::vector<std::size_t> order(nf);
  for (std::size_t& f : order) f = static_cast<std::size_t>(rng() % nf);
  return order;
}

KittiApBootstrap summarise(const std::vector<Drawn>& drawn, const KittiBootstrapOptions& options) {
  std::array<std::vector<double>, 4> values;
  for (const Drawn& d : drawn)
    if (d[0] != 0.0)
      for (int v = 0; v < 4; ++v) values[v].push_back(d[v + 1]);
  KittiApBootstrap o;
  o.resamples = options.resamples;
  o.valid = static_cast<int>(values[0].size());
  o.confidence = options.confidence;
  KittiApInterval* intervals[4] = {&o.ap_11, &o.ap_40, &o.ap_11_recall, &o.ap_40_recall};
  for (int v = 0; v < 4; ++v) *intervals[v] = percentileInterval(values[v], options.confidence);
  return o;
}

/// The paired bootstrap of one class and difficulty for two prepared result sets (the same
/// frames, overlaps of one metric): index 0 the metric, index 1 (with aos, image overlaps only)
/// its orientation similarity, both from the same resamples and curves, on the OpenMP threads.
std::array<KittiApComparison, 2> comparePrepared(const PreparedFrames& pa, const PreparedFrames& pb,
                                                 bool aos, KittiClass cls,
                                                 KittiDifficulty difficulty, bool loose,
                                                 const KittiBootstrapOptions& options) {
  const std::size_t nf = pa.frames.size();
  const double min_overlap = kittiMinOverlap(cls, loose);
  auto curves = [&](const PreparedFrames& p, const std::vector<std::size_t>& order) {
    return drawnCurves(p, order, cls, difficulty, min_overlap, aos);
  };
  std::array<KittiApComparison, 2> out;
  {
    const std::vector<std::size_t> all = allFrames(nf);
    ClassCurves a = curves(pa, all), b = curves(pb, all);
    out[0].a = std::move(a.ap);
    out[0].b = std::move(b.ap);
    out[1].a = std::move(a.aos);
    out[1].b = std::move(b.aos);
  }
  const int n = options.resamples;
  std::array<std::vector<Drawn>, 2> drawn;
  for (auto& d : drawn) d.resize(static_cast<std::size_t>(n));
  auto difference = [](const KittiApResult& ra, const KittiApResult& rb) {
    const Drawn da = drawnValues(ra), db = drawnValues(rb);
    Drawn d;
    d[0] = da[0] != 0.0 && db[0] != 0.0 ? 1.0 : 0.0;
    for (int v = 1; v < 5; ++v) d[v] = da[v] - db[v];
    return d;
  };
#pragma omp parallel for schedule(dynamic, 8)
  for (int b = 0; b < n; ++b) {
    const std::vector<std::size_t> order = resampleOrder(nf, options, b);
    const ClassCurves ca = curves(pa, order), cb = curves(pb, order);
    drawn[0][static_cast<std::size_t>(b)] = difference(ca.ap, cb.ap);
    if (aos) drawn[1][static_cast<std::size_t>(b)] = difference(ca.aos, cb.aos);
  }
  for (int k = 0; k < (aos ? 2 : 1); ++k) {
    KittiApComparison& c = out[static_cast<std::size_t>(k)];
    c.difference = summarise(drawn[static_cast<std::size_t>(k)], options);
    int a_better = 0, b_better = 0;
    for (const Drawn& d : drawn[static_cast<std::size_t>(k)]) {
      if (d[0] == 0.0) continue;
      a_better += d[1] > 0.0;
      b_better += d[1] < 0.0;
    }
    if (c.difference.valid > 0) {
      c.share_a_better = a_better / static_cast<double>(c.difference.valid);
      c.share_b_better = b_better / static_cast<double>(c.difference.valid);
    }
  }
  return out;
}

/// Both result sets prepared on the same ground truth (compare()'s checks).
std::pair<PreparedFrames, PreparedFrames> preparePair(const std::vector<FrameLabels>& gt,
                                                      const std::vector<FrameLabels>& a,
                                                      const std::vector<FrameLabels>& b) {
  std::pair<PreparedFrames, PreparedFrames> p{prepareFrames(gt, a), prepareFrames(gt, b)};
  if (p.first.frames.empty()) throw std::invalid_argument("KittiEvaluator::compare: no frames");
  return p;
}

}  // namespace

void checkBootstrapOptions(const KittiBootstrapOptions& options) {
  if (options.resamples < 1)
    throw std::invalid_argument("KittiEvaluator::bootstrap: resamples must be >= 1");
  if (!(options.confidence > 0.0 && options.confidence < 1.0))
    throw std::invalid_argument("KittiEvaluator::bootstrap: confidence must be in (0, 1)");
}

std::array<KittiApBootstrap, 2> bootstrapPrepared(const PreparedFrames& p, bool aos, KittiClass cls,
                                                  KittiDifficulty difficulty, bool loose,
                                                  const KittiBootstrapOptions& options) {
  const int n = options.resamples;
  std::array<std::vector<Drawn>, 2> drawn;
  for (auto& d : drawn) d.resize(static_cast<std::size_t>(n));
  const double min_overlap = kittiMinOverlap(cls, loose);
#pragma omp parallel for schedule(dynamic, 8)
  for (int b = 0; b < n; ++b) {
    const std::vector<std::size_t> order = resampleOrder(p.frames.size(), options, b);
    const ClassCurves c = drawnCurves(p, order, cls, difficulty, min_overlap, aos);
    drawn[0][static_cast<std::size_t>(b)] = drawnValues(c.ap);
    drawn[1][static_cast<std::size_t>(b)] = drawnValues(c.aos);
  }
  std::array<KittiApBootstrap, 2> out;
  out[0] = summarise(drawn[0], options);
  if (aos) out[1] = summarise(drawn[1], options);
  return out;
}

}  // namespace kitti_eval

using namespace kitti_eval;

KittiApBootstrap KittiEvaluator::bootstrap(const std::vector<FrameLabels>& ground_truth,
                                           const std::vector<FrameLabels>& results,
                                           KittiMetric metric, KittiClass cls,
                                           KittiDifficulty difficulty,
                                           const KittiBootstrapOptions& options) const {
  checkBootstrapOptions(options);
  const PreparedFrames p = prepareFrames(ground_truth, results, metric);
  if (p.frames.empty()) throw std::invalid_argument("KittiEvaluator::bootstrap: no frames");
  const bool aos = metric == KittiMetric::kAos;
  return bootstrapPrepared(p, aos, cls, difficulty, options_.loose_overlap, options)[aos ? 1 : 0];
}

KittiApComparison KittiEvaluator::compare(const std::vector<FrameLabels>& ground_truth,
                                          const std::vector<FrameLabels>& results_a,
                                          const std::vector<FrameLabels>& results_b,
                                          KittiMetric metric, KittiClass cls,
                                          KittiDifficulty difficulty,
                                          const KittiBootstrapOptions& options) const {
  checkBootstrapOptions(options);
  auto [pa, pb] = preparePair(ground_truth, results_a, results_b);
  computeMetricOverlaps(pa, metric);
  computeMetricOverlaps(pb, metric);
  const bool aos = metric == KittiMetric::kAos;
  return comparePrepared(pa, pb, aos, cls, difficulty, options_.loose_overlap,
                         options)[aos ? 1 : 0];
}

std::vector<KittiComparisonEntry> KittiEvaluator::compare(
    const std::vector<FrameLabels>& ground_truth, const std::vector<FrameLabels>& results_a,
    const std::vector<FrameLabels>& results_b, const KittiBootstrapOptions& options) const {
  checkBootstrapOptions(options);
  auto [pa, pb] = preparePair(ground_truth, results_a, results_b);
  std::vector<KittiComparisonEntry> out, aos_entries;
  for (KittiMetric metric : geometricMetrics(options_)) {
    computeMetricOverlaps(pa, metric);
    computeMetricOverlaps(pb, metric);
    const bool with_aos = metric == KittiMetric::kImage && options_.orientation;
    for (KittiClass cls : kKittiClasses)
      for (KittiDifficulty diff : kKittiDifficulties) {
        std::array<KittiApComparison, 2> c =
            comparePrepared(pa, pb, with_aos, cls, diff, options_.loose_overlap, options);
        out.push_back({metric, cls, diff, std::move(c[0])});
        if (with_aos) aos_entries.push_back({KittiMetric::kAos, cls, diff, std::move(c[1])});
      }
  }
  // evaluate()'s metric order (kKittiMetrics): AOS last.
  out.insert(out.end(), aos_entries.begin(), aos_entries.end());
  return out;
}

}  // namespace pcl_vote3deep
