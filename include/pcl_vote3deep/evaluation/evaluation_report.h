// Evaluation reports: a KittiEvaluationResult as a text table per metric, as JSON
// {metric: {class: {difficulty: {"AP_11", "AP_40", "AP_11_recall", "AP_40_recall", "P_at_R50",
// "P_at_R80", "n_gt"}}}} (AP and precision at recall in percent, null where a class has neither
// ground truth nor detections; with a "bootstrap" object {resamples, valid, confidence, AP_11:
// [lower, upper], AP_11_std, ...} where evaluate() computed the intervals), and as precision-recall
// curve files and PNG plots.
#pragma once

#include <string>
#include <vector>

#include "pcl_vote3deep/evaluation/kitti_evaluator.h"
#include "pcl_vote3deep/evaluation/range_bins.h"
#include "pcl_vote3deep/evaluation/score_separation.h"

namespace pcl_vote3deep {

/// A table of one metric: rows Car / Pedestrian / Cyclist, columns easy / moderate / hard for
/// the 11-point and the 40-point AP, plus the ground-truth counts ("-" for null).
/// recall_sampled prints KittiApResult::ap_11_recall / ap_40_recall instead of the benchmark's.
std::string formatKittiResultTable(const KittiEvaluationResult& result, KittiMetric metric,
                                   bool recall_sampled = false);

/// A table of one metric's precision at 50 % and 80 % recall (KittiApResult::
/// precision_at_recall_50 / _80): rows Car / Pedestrian / Cyclist, two columns per difficulty
/// ("-" where the class has no ground truth counted).
std::string formatKittiPrecisionAtRecallTable(const KittiEvaluationResult& result,
                                              KittiMetric metric);

/// Where evaluate() computed bootstrap intervals (KittiEvaluator::Options::bootstrap): a table of
/// one metric's 11-point AP with its interval, "AP [lower, upper]" per class and difficulty;
/// empty otherwise.
std::string formatKittiIntervalTable(const KittiEvaluationResult& result, KittiMetric metric,
                                     bool recall_sampled = false);

/// The comparisons as text, entries grouped by metric then class in their order: a title line
/// per metric, then per class "  Class:  easy +d [lower, upper] (led a % / b %)  moderate ..."
/// (11-point AP, or at actual recall levels with recall_sampled; "-" where no resample had both
/// APs).
std::string formatKittiComparisonTable(const std::vector<KittiComparisonEntry>& entries,
                                       bool recall_sampled = false);

/// {metric: {class: {difficulty: {"a": {AP_11, AP_40, AP_11_recall, AP_40_recall}, "b": {...},
/// "difference": {resamples, valid, confidence, AP_11: [lower, upper], AP_11_std, ...},
/// "share_a_better", "share_b_better"}}}}: APs in percent, differences in percentage points,
/// null where undefined.
std::string kittiComparisonToJson(const std::vector<KittiComparisonEntry>& entries, int indent = 2);

/// One metric by range (evaluateByRange): a row per class and bin with the 11-point AP of the
/// three difficulties (at actual recall levels with recall_sampled), the moderate 40-point AP,
/// the highest recall any threshold reaches on hard ground truth (the share of the bin's hard
/// objects found at all) and the ground-truth counts; "-" where undefined.
std::string formatKittiRangeTable(const std::vector<KittiRangeEvaluation>& ranges,
                                  KittiMetric metric, bool recall_sampled = false);

/// The separations as text: per metric a title line, then a row per class with the counts of
/// true and false detections, the 10 / 50 / 90 % score quantiles of each and the AUC ("-" where
/// undefined).
std::string formatScoreSeparationTable(const std::vector<KittiScoreSeparationEntry>& entries);

/// The JSON text of every computed metric (keys image, bev, 3d, aos; car, pedestrian, cyclist;
/// easy, moderate, hard).  With ranges, a key "range" holds per bin (its key, e.g. "0-20")
/// {"range_m": [min, max or null], metric: {class: {difficulty: {AP_11, AP_40, AP_11_recall,
/// AP_40_recall, n_gt, recall_max}}}}, recall_max the highest recall of any threshold (null
/// without ground truth).
/// With separations, a key "score_separation" holds {metric: {class: {difficulty: {n_true,
/// n_false, true_quantiles, false_quantiles (at quantiles), quantiles: [0.1, ...], auc}}}}
/// (null for undefined values).
std::string kittiResultToJson(const KittiEvaluationResult& result, int indent = 2,
                              const std::vector<KittiRangeEvaluation>& ranges = {},
                              const std::vector<KittiScoreSeparationEntry>& separations = {});
/// Writes kittiResultToJson to a file; throws IoError if it cannot be written.
void writeKittiResultJson(const KittiEvaluationResult& result, const std::string& path,
                          const std::vector<KittiRangeEvaluation>& ranges = {},
                          const std::vector<KittiScoreSeparationEntry>& separations = {});

/// For every computed metric and class, writes <dir>/<metric>_<class>.png -- the curves of the
/// three difficulties drawn as KITTI draws them, the 41 interpolated precisions (orientation
/// similarities for aos) at recall 0, 1/40, ..., 1 -- and <dir>/<metric>_<class>.csv with the
/// data per score threshold (difficulty, index, score threshold, actual recall, precision,
/// interpolated precision, tp, fp, fn).  Creates dir.  Returns the files written.
std::vector<std::string> saveKittiPrCurves(const KittiEvaluationResult& result,
                                           const std::string& dir);

}  // namespace pcl_vote3deep
