// KITTI object benchmark evaluation (see kitti_evaluator.h).  Written from the benchmark's
// published rules; the comments name each rule where it is applied.
#include "pcl_vote3deep/evaluation/kitti_evaluator.h"

#include <strings.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

#include "decimal_value.h"
#include "kitti_bootstrap.h"
#include "kitti_prepared_frames.h"
#include "pcl_vote3deep/evaluation/box_overlap.h"

namespace pcl_vote3deep {

// ---- result container ---------------------------------------------------------------------

const KittiApResult& KittiEvaluationResult::get(KittiMetric metric, KittiClass cls,
                                                KittiDifficulty difficulty) const {
  return results_[static_cast<int>(metric)][static_cast<int>(cls)][static_cast<int>(difficulty)];
}

KittiApResult& KittiEvaluationResult::get(KittiMetric metric, KittiClass cls,
                                          KittiDifficulty difficulty) {
  return results_[static_cast<int>(metric)][static_cast<int>(cls)][static_cast<int>(difficulty)];
}

std::vector<KittiMetric> KittiEvaluationResult::metrics() const {
  std::vector<KittiMetric> out;
  for (KittiMetric m : kKittiMetrics)
    if (hasMetric(m)) out.push_back(m);
  return out;
}

// ---- thresholds and AP -----------------------------------------------------------------------

std::vector<double> kittiScoreThresholds(std::vector<double> scores, int n_gt) {
  std::sort(scores.begin(), scores.end(), std::greater<double>());
  std::vector<double> thresholds;
  const double n = static_cast<double>(n_gt);
  const double step = 1.0 / (kKittiRecallSamples - 1.0);
  double target = 0.0;  // the recall step to approximate next
  for (std::size_t i = 0; i < scores.size(); ++i) {
    const bool last = i + 1 == scores.size();
    const double recall_here = static_cast<double>(i + 1) / n;
    const double recall_next = last ? recall_here : static_cast<double>(i + 2) / n;
    // Skip this score when the next one's recall is closer to the target step.
    if (!last && (recall_next - target) < (target - recall_here)) continue;
    thresholds.push_back(scores[i]);
    target += step;
  }
  if (thresholds.size() > static_cast<std::size_t>(kKittiRecallSamples))
    thresholds.resize(kKittiRecallSamples);
  return thresholds;
}

double kittiAp11(const std::vector<double>& p) {
  double sum = 0.0;
  for (std::size_t i = 0; i < p.size() && i < static_cast<std::size_t>(kKittiRecallSamples); i += 4)
    sum += p[i];
  return sum / 11.0 * 100.0;
}

double kittiAp40(const std::vector<double>& p) {
  double sum = 0.0;
  for (std::size_t i = 1; i < p.size() && i < static_cast<std::size_t>(kKittiRecallSamples); ++i)
    sum += p[i];
  return sum / 40.0 * 100.0;
}

double recallSampledAp(const std::vector<double>& recall, const std::vector<double>& raw,
                       int points) {
  if (points != 11 && points != 40)
    throw std::invalid_argument("recallSampledAp: points must be 11 or 40");
  double sum = 0.0;
  const int first = points == 11 ? 0 : 1, last = points == 11 ? 10 : 40;
  for (int i = first; i <= last; ++i)
    sum += precisionAtRecall(recall, raw, static_cast<double>(i) / last);
  return sum / points * 100.0;
}

double precisionAtRecall(const std::vector<double>& recall, const std::vector<double>& raw,
                         double r) {
  double best = 0.0;
  for (std::size_t t = 0; t < recall.size() && t < raw.size(); ++t)
    if (recall[t] >= r - 1e-12) best = std::max(best, raw[t]);
  return best;
}

namespace kitti_eval {
namespace {

// ---- per-frame data --------------------------------------------------------------------------

EvalObject toEvalObject(const KittiObject& o) {
  EvalObject e;
  e.type = o.type;
  e.box2d = imageBoxOf(o);
  e.box3d = cameraBoxOf(o);
  e.truncation = detail::decimalValue(o.truncation);
  e.occlusion = o.occlusion;
  e.alpha = detail::decimalValue(o.alpha);
  e.score = detail::decimalValue(o.score);
  return e;
}

bool sameType(const std::string& a, const std::string& b) {
  return strcasecmp(a.c_str(), b.c_str()) == 0;
}

FrameData toFrameData(const FrameLabels& gt, const FrameLabels& res) {
  FrameData f;
  f.gt.reserve(gt.objects.size());
  for (const auto& o : gt.objects) f.gt.push_back(toEvalObject(o));
  f.det.reserve(res.objects.size());
  for (const auto& o : res.objects) f.det.push_back(toEvalObject(o));
  for (std::size_t i = 0; i < f.gt.size(); ++i)
    if (sameType(f.gt[i].type, "DontCare")) f.dontcare.push_back(i);
  return f;
}

/// Ground truth that can take part in some class's evaluation (class or neutral type).
bool isEvaluatedGtType(const std::string& type) {
  for (KittiClass c : kKittiClasses) {
    if (sameType(type, kittiClassName(c))) return true;
    const std::string neutral = kittiNeutralClassName(c);
    if (!neutral.empty() && sameType(type, neutral)) return true;
  }
  return false;
}

double overlap(KittiMetric metric, const EvalObject& det, const EvalObject& gt,
               OverlapCriterion criterion) {
  switch (metric) {
    case KittiMetric::kImage:
    case KittiMetric::kAos:
      return imageBoxOverlap(det.box2d, gt.box2d, criterion);
    case KittiMetric::kBev:
      return rotatedBoxIouBev(det.box3d, gt.box3d, criterion);
    case KittiMetric::k3d:
      return rotatedBoxIou3d(det.box3d, gt.box3d, criterion);
  }
  return 0.0;
}

FrameOverlaps computeOverlaps(const FrameData& f, KittiMetric metric) {
  FrameOverlaps ov;
  ov.n_gt = f.gt.size();
  ov.det_gt.assign(f.det.size() * f.gt.size(), 0.0);
  for (std::size_t g = 0; g < f.gt.size(); ++g) {
    if (!isEvaluatedGtType(f.gt[g].type)) continue;  // never looked up
    for (std::size_t d = 0; d < f.det.size(); ++d)
      ov.det_gt[d * ov.n_gt + g] = overlap(metric, f.det[d], f.gt[g], OverlapCriterion::kUnion);
  }
  // DontCare regions are image boxes without a 3D box: they only apply to the image metric.
  if (metric == KittiMetric::kImage) {
    ov.n_dc = f.dontcare.size();
    ov.det_dc.assign(f.det.size() * ov.n_dc, 0.0);
    for (std::size_t k = 0; k < ov.n_dc; ++k)
      for (std::size_t d = 0; d < f.det.size(); ++d)
        ov.det_dc[d * ov.n_dc + k] =
            imageBoxOverlap(f.det[d].box2d, f.gt[f.dontcare[k]].box2d, OverlapCriterion::kFirst);
  }
  return ov;
}

// ---- the benchmark's per-frame rules ---------------------------------------------------------

// ignored_gt: 0 counted, 1 ignored (neutral class, or outside the difficulty), -1 other class.
// ignored_det: 0 counted, 1 ignored (under the minimum height), -1 other class.
struct CleanedFrame {
  std::vector<int> ignored_gt;
  std::vector<int> ignored_det;
};

CleanedFrame cleanFrame(const FrameData& f, KittiClass cls, KittiDifficulty difficulty, int& n_gt) {
  const int d = static_cast<int>(difficulty);
  const std::string name = kittiClassName(cls);
  const std::string neutral = kittiNeutralClassName(cls);
  CleanedFrame c;
  c.ignored_gt.reserve(f.gt.size());
  for (const EvalObject& g : f.gt) {
    int valid_class = -1;
    if (sameType(g.type, name))
      valid_class = 1;
    else if (!neutral.empty() && sameType(g.type, neutral))
      valid_class = 0;
    // Outside the difficulty: too occluded, too truncated, or not taller than the minimum.
    const double height = g.box2d.bottom - g.box2d.top;
    const bool outside = !kittiWithinDifficulty(height, g.occlusion, g.truncation, difficulty);
    if (valid_class == 1 && !outside) {
      c.ignored_gt.push_back(0);
      ++n_gt;
    } else if (valid_class == 0 || valid_class == 1) {
      c.ignored_gt.push_back(1);
    } else {
      c.ignored_gt.push_back(-1);
    }
  }
  c.ignored_det.reserve(f.det.size());
  for (const EvalObject& det : f.det) {
    // The benchmark takes the detection's box height as a whole number of pixels (truncated)
    // and marks any detection under the minimum height as ignored -- of whatever type.
    const int height = static_cast<int>(std::fabs(det.box2d.top - det.box2d.bottom));
    if (height < static_cast<int>(kKittiMinHeight[d]))
      c.ignored_det.push_back(1);
    else if (sameType(det.type, name))
      c.ignored_det.push_back(0);
    else
      c.ignored_det.push_back(-1);
  }
  return c;
}

struct FrameStats {
  int tp = 0, fp = 0, fn = 0;
  double similarity = -1.0;  // sum over TP and FP, -1 where there are neither
  std::vector<double> tp_scores;
};

// The benchmark's "no detection" sentinel (also the lowest score a match can have in the
// threshold pass).
constexpr double kNoDetection = -10000000.0;

// With `labels` (counting pass only): per detection 1 true, 0 false, -1 neither.
FrameStats frameStatistics(const FrameData& f, const FrameOverlaps& ov, const CleanedFrame& c,
                           double min_overlap, bool compute_fp, bool compute_aos, double threshold,
                           std::vector<signed char>* labels = nullptr) {
  FrameStats s;
  if (labels) labels->assign(f.det.size(), -1);
  const std::size_t nd = f.det.size();
  std::vector<char> assigned(nd, 0);
  std::vector<char> below(nd, 0);
  if (compute_fp)
    for (std::size_t j = 0; j < nd; ++j) below[j] = f.det[j].score < threshold;
  std::vector<double> delta;

  for (std::size_t i = 0; i < f.gt.size(); ++i) {
    if (c.ignored_gt[i] == -1) continue;
    long det_idx = -1;
    double valid = kNoDetection;
    double max_overlap = 0.0;
    bool matched_ignored_det = false;
    for (std::size_t j = 0; j < nd; ++j) {
      if (c.ignored_det[j] == -1 || assigned[j] || below[j]) continue;
      const double o = ov.gt(j, i);
      if (!(o > min_overlap)) continue;
      if (!compute_fp) {
        // Threshold pass: the highest-scoring candidate.
        if (f.det[j].score > valid) {
          det_idx = static_cast<long>(j);
          valid = f.det[j].score;
        }
      } else if (c.ignored_det[j] == 0 && (o > max_overlap || matched_ignored_det)) {
        // Counting pass: the best-overlapping counted detection, preferred over ignored ones.
        max_overlap = o;
        det_idx = static_cast<long>(j);
        valid = 1.0;
        matched_ignored_det = false;
      } else if (valid == kNoDetection && c.ignored_det[j] == 1) {
        det_idx = static_cast<long>(j);
        valid = 1.0;
        matched_ignored_det = true;
      }
    }

    if (valid == kNoDetection) {
      if (c.ignored_gt[i] == 0) ++s.fn;  // a missed object
    } else if (c.ignored_gt[i] == 1 || c.ignored_det[det_idx] == 1) {
      assigned[det_idx] = 1;  // matched to ignored ground truth or by an ignored detection
    } else {
      ++s.tp;
      s.tp_scores.push_back(f.det[det_idx].score);
      if (labels) (*labels)[det_idx] = 1;
      if (compute_aos) delta.push_back(f.gt[i].alpha - f.det[det_idx].alpha);
      assigned[det_idx] = 1;
    }
  }

  if (compute_fp) {
    for (std::size_t j = 0; j < nd; ++j)
      if (!assigned[j] && c.ignored_det[j] == 0 && !below[j]) {
        ++s.fp;
        if (labels) (*labels)[j] = 0;
      }
    // Unmatched counted detections mostly inside a DontCare region are not false positives.
    int in_dontcare = 0;
    for (std::size_t k = 0; k < ov.n_dc; ++k)
      for (std::size_t j = 0; j < nd; ++j) {
        if (assigned[j] || c.ignored_det[j] != 0 || below[j]) continue;
        if (ov.dc(j, k) > min_overlap) {
          assigned[j] = 1;
          ++in_dontcare;
          if (labels) (*labels)[j] = -1;
        }
      }
    s.fp -= in_dontcare;
    if (compute_aos) {
      if (s.tp > 0 || s.fp > 0) {
        double sum = 0.0;  // false positives have similarity 0
        for (double dlt : delta) sum += (1.0 + std::cos(dlt)) / 2.0;
        s.similarity = sum;
      } else {
        s.similarity = -1.0;
      }
    }
  }
  return s;
}

/// The figures of one curve from its recall and raw precision at each threshold (r.recall,
/// r.raw_precision; for AOS the orientation similarity in place of precision): the interpolated
/// curve (each sample the best value at its own or any lower threshold), AP_11, AP_40, the
/// recall-sampled APs and the precision at 50 % and 80 % recall.  The one home of the AP
/// computation, for AP and AOS alike.
void apFromCurve(KittiApResult& r) {
  const std::size_t nt = r.raw_precision.size();
  r.precision.assign(kKittiRecallSamples, 0.0);
  double best = 0.0;
  for (std::size_t t = nt; t-- > 0;) {
    best = std::max(best, r.raw_precision[t]);
    r.precision[t] = best;
  }
  r.ap_11 = kittiAp11(r.precision);
  r.ap_40 = kittiAp40(r.precision);
  r.ap_11_recall = recallSampledAp(r.recall, r.raw_precision, 11);
  r.ap_40_recall = recallSampledAp(r.recall, r.raw_precision, 40);
  r.precision_at_recall_50 = 100.0 * precisionAtRecall(r.recall, r.raw_precision, 0.5);
  r.precision_at_recall_80 = 100.0 * precisionAtRecall(r.recall, r.raw_precision, 0.8);
}

/// Curves of one class and difficulty over the frames order lists (indices into frames and
/// overlaps; a frame listed twice counts twice, as a bootstrap resample draws it).
ClassCurves evaluateClass(const std::vector<FrameData>& frames,
                          const std::vector<FrameOverlaps>& overlaps,
                          const std::vector<std::size_t>& order, KittiClass cls,
                          KittiDifficulty difficulty, double min_overlap, bool compute_aos) {
  ClassCurves out;
  const std::size_t nf = order.size();
  std::vector<CleanedFrame> cleaned(nf);
  int n_gt = 0, n_det = 0;
  std::vector<double> scores;
  for (std::size_t f = 0; f < nf; ++f) {
    const FrameData& frame = frames[order[f]];
    cleaned[f] = cleanFrame(frame, cls, difficulty, n_gt);
    for (const EvalObject& d : frame.det)
      if (sameType(d.type, kittiClassName(cls))) ++n_det;
    const FrameStats s =
        frameStatistics(frame, overlaps[order[f]], cleaned[f], min_overlap, false, false, 0.0);
    scores.insert(scores.end(), s.tp_scores.begin(), s.tp_scores.end());
  }
  const std::vector<double> thresholds = kittiScoreThresholds(scores, n_gt);
  const std::size_t nt = thresholds.size();
  std::vector<int> tp(nt, 0), fp(nt, 0), fn(nt, 0);
  std::vector<double> similarity(nt, 0.0);
  for (std::size_t f = 0; f < nf; ++f)
    for (std::size_t t = 0; t < nt; ++t) {
      const FrameStats s = frameStatistics(frames[order[f]], overlaps[order[f]], cleaned[f],
                                           min_overlap, true, compute_aos, thresholds[t]);
      tp[t] += s.tp;
      fp[t] += s.fp;
      fn[t] += s.fn;
      if (s.similarity != -1.0) similarity[t] += s.similarity;
    }

  KittiApResult& r = out.ap;
  r.valid = n_gt > 0 || n_det > 0;
  r.n_gt = n_gt;
  r.n_detections = n_det;
  r.thresholds = thresholds;
  r.tp = tp;
  r.fp = fp;
  r.fn = fn;
  r.recall.resize(nt);
  r.raw_precision.resize(nt);
  std::vector<double> raw_aos(nt, 0.0);
  for (std::size_t t = 0; t < nt; ++t) {
    r.recall[t] = tp[t] + fn[t] > 0 ? tp[t] / static_cast<double>(tp[t] + fn[t]) : 0.0;
    r.raw_precision[t] = tp[t] + fp[t] > 0 ? tp[t] / static_cast<double>(tp[t] + fp[t]) : 0.0;
    raw_aos[t] = tp[t] + fp[t] > 0 ? similarity[t] / static_cast<double>(tp[t] + fp[t]) : 0.0;
  }
  apFromCurve(r);
  if (compute_aos) {
    KittiApResult& a = out.aos;
    a = r;  // AOS: the same counts and recall, orientation similarity in place of precision
    a.raw_precision = raw_aos;
    apFromCurve(a);
  }
  return out;
}

void checkFrames(const std::vector<FrameLabels>& gt, const std::vector<FrameLabels>& res) {
  if (gt.size() != res.size())
    throw std::invalid_argument("KittiEvaluator: " + std::to_string(gt.size()) +
                                " ground-truth frames but " + std::to_string(res.size()) +
                                " result frames");
  for (std::size_t i = 0; i < gt.size(); ++i)
    if (gt[i].id != res[i].id)
      throw std::invalid_argument("KittiEvaluator: frame " + std::to_string(i) +
                                  " is ground-truth id '" + gt[i].id + "' but result id '" +
                                  res[i].id + "'");
}

/// The benchmark evaluates orientation only if every detection has one (alpha != -10): whether
/// this frame's do (a set has orientation where every frame has, drawnOriented).  Only
/// detections of the evaluated classes are looked at, so that label files (whose DontCare
/// lines carry alpha -10) can serve as results.
bool frameHasOrientation(const FrameData& f) {
  for (const auto& d : f.det) {
    if (d.alpha != -10.0) continue;
    for (KittiClass c : kKittiClasses)
      if (sameType(d.type, kittiClassName(c))) return false;
  }
  return true;
}

}  // namespace

std::vector<std::size_t> allFrames(std::size_t n) {
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  return order;
}

PreparedFrames prepareFrames(const std::vector<FrameLabels>& gt,
                             const std::vector<FrameLabels>& res) {
  checkFrames(gt, res);
  PreparedFrames p;
  p.frames.resize(gt.size());
  p.oriented.resize(gt.size());
  for (std::size_t i = 0; i < gt.size(); ++i) {
    p.frames[i] = toFrameData(gt[i], res[i]);
    p.oriented[i] = frameHasOrientation(p.frames[i]);
  }
  return p;
}

/// Fills p.overlaps for metric (the image overlaps for AOS).
void computeMetricOverlaps(PreparedFrames& p, KittiMetric metric) {
  const KittiMetric geometry = metric == KittiMetric::kAos ? KittiMetric::kImage : metric;
  p.overlaps.resize(p.frames.size());
  for (std::size_t i = 0; i < p.frames.size(); ++i)
    p.overlaps[i] = computeOverlaps(p.frames[i], geometry);
}

PreparedFrames prepareFrames(const std::vector<FrameLabels>& gt,
                             const std::vector<FrameLabels>& res, KittiMetric metric) {
  PreparedFrames p = prepareFrames(gt, res);
  computeMetricOverlaps(p, metric);
  return p;
}

/// The benchmark's orientation rule (frameHasOrientation) over the frames order draws.
bool drawnOriented(const PreparedFrames& p, const std::vector<std::size_t>& order) {
  return std::all_of(order.begin(), order.end(),
                     [&p](std::size_t f) { return p.oriented[f] != 0; });
}

/// One class's curves over the frames order draws; with aos, the orientation similarity is
/// valid only where every drawn frame's detections carry an orientation (drawnOriented).
ClassCurves drawnCurves(const PreparedFrames& p, const std::vector<std::size_t>& order,
                        KittiClass cls, KittiDifficulty difficulty, double min_overlap, bool aos) {
  ClassCurves c = evaluateClass(p.frames, p.overlaps, order, cls, difficulty, min_overlap, aos);
  if (aos) c.aos.valid = c.aos.valid && drawnOriented(p, order);
  return c;
}

/// The geometric metrics the options enable, in evaluate()'s order (AOS rides on the image one).
std::vector<KittiMetric> geometricMetrics(const KittiEvaluator::Options& o) {
  std::vector<KittiMetric> out;
  if (o.image) out.push_back(KittiMetric::kImage);
  if (o.bev) out.push_back(KittiMetric::kBev);
  if (o.box3d) out.push_back(KittiMetric::k3d);
  return out;
}

namespace {

KittiApResult evaluatePrepared(const PreparedFrames& p, const std::vector<std::size_t>& order,
                               KittiMetric metric, KittiClass cls, KittiDifficulty difficulty,
                               bool loose) {
  const bool aos = metric == KittiMetric::kAos;
  ClassCurves c = drawnCurves(p, order, cls, difficulty, kittiMinOverlap(cls, loose), aos);
  return aos ? std::move(c.aos) : std::move(c.ap);
}

KittiScoreSamples scoreSamplesPrepared(const PreparedFrames& p, KittiClass cls,
                                       KittiDifficulty difficulty, double min_overlap) {
  KittiScoreSamples out;
  std::vector<signed char> labels;
  for (std::size_t f = 0; f < p.frames.size(); ++f) {
    const FrameData& frame = p.frames[f];
    const CleanedFrame cleaned = cleanFrame(frame, cls, difficulty, out.n_gt);
    frameStatistics(frame, p.overlaps[f], cleaned, min_overlap, true, false, kNoDetection, &labels);
    for (std::size_t j = 0; j < labels.size(); ++j) {
      if (labels[j] == 1) out.true_scores.push_back(frame.det[j].score);
      if (labels[j] == 0) out.false_scores.push_back(frame.det[j].score);
    }
  }
  return out;
}

}  // namespace
}  // namespace kitti_eval

using namespace kitti_eval;

KittiScoreSamples KittiEvaluator::scoreSamples(const std::vector<FrameLabels>& ground_truth,
                                               const std::vector<FrameLabels>& results,
                                               KittiMetric metric, KittiClass cls,
                                               KittiDifficulty difficulty) const {
  if (metric == KittiMetric::kAos)
    throw std::invalid_argument("KittiEvaluator::scoreSamples: AOS has no matching of its own");
  const PreparedFrames p = prepareFrames(ground_truth, results, metric);
  return scoreSamplesPrepared(p, cls, difficulty, kittiMinOverlap(cls, options_.loose_overlap));
}

KittiEvaluationResult KittiEvaluator::evaluate(const std::vector<FrameLabels>& ground_truth,
                                               const std::vector<FrameLabels>& results) const {
  const bool with_bootstrap = options_.bootstrap.resamples > 0 && !ground_truth.empty();
  if (with_bootstrap) checkBootstrapOptions(options_.bootstrap);
  KittiEvaluationResult out;
  out.num_frames = ground_truth.size();
  PreparedFrames p = prepareFrames(ground_truth, results);
  const std::vector<std::size_t> all = allFrames(p.frames.size());
  for (KittiMetric metric : geometricMetrics(options_)) {
    computeMetricOverlaps(p, metric);
    const bool with_aos = metric == KittiMetric::kImage && options_.orientation;
    out.setMetricComputed(metric);
    if (with_aos) out.setMetricComputed(KittiMetric::kAos);
    for (KittiClass cls : kKittiClasses)
      for (KittiDifficulty diff : kKittiDifficulties) {
        ClassCurves c =
            drawnCurves(p, all, cls, diff, kittiMinOverlap(cls, options_.loose_overlap), with_aos);
        KittiApResult& ap = out.get(metric, cls, diff);
        ap = std::move(c.ap);
        std::array<KittiApBootstrap, 2> intervals;
        if (with_bootstrap)
          intervals =
              bootstrapPrepared(p, with_aos, cls, diff, options_.loose_overlap, options_.bootstrap);
        ap.bootstrap = intervals[0];
        if (with_aos) {
          KittiApResult& aos = out.get(KittiMetric::kAos, cls, diff);
          aos = std::move(c.aos);
          aos.bootstrap = intervals[1];
        }
      }
  }
  return out;
}

KittiApResult KittiEvaluator::evaluate(const std::vector<FrameLabels>& ground_truth,
                                       const std::vector<FrameLabels>& results, KittiMetric metric,
                                       KittiClass cls, KittiDifficulty difficulty) const {
  const PreparedFrames p = prepareFrames(ground_truth, results, metric);
  return evaluatePrepared(p, allFrames(p.frames.size()), metric, cls, difficulty,
                          options_.loose_overlap);
}

void KittiEvaluator::Options::selectMetrics(const std::string& name) {
  if (name != "image" && name != "bev" && name != "3d" && name != "all")
    throw std::invalid_argument("metric '" + name + "' is none of image, bev, 3d, all");
  image = orientation = name == "image" || name == "all";
  bev = name == "bev" || name == "all";
  box3d = name == "3d" || name == "all";
}

}  // namespace pcl_vote3deep
