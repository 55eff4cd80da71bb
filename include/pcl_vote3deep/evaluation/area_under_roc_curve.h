// The area under a ROC curve: how well a score separates two kinds of samples -- true from false
// detections (evaluation/score_separation.h), simulated from real cells (the realism
// classifier, realism/sim_to_real_statistics.h).
#pragma once

#include <vector>

namespace pcl_vote3deep {

/// Area under the ROC curve of scores for binary labels (1 = positive): the probability that a
/// random positive scores above a random negative, ties counted half (Mann-Whitney U / n1 n0).
/// Throws std::invalid_argument on mismatched sizes or when either class is absent.
double areaUnderRocCurve(const std::vector<double>& scores, const std::vector<int>& labels);

}  // namespace pcl_vote3deep
