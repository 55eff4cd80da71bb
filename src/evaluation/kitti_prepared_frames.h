// The evaluator's prepared frames, shared by evaluate() (kitti_evaluator.cpp) and the bootstrap
// over frames (kitti_bootstrap.cpp): the labels converted once, their overlaps for one metric,
// and one class's curves over any draw of the frames.  Private to the evaluation module.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "pcl_vote3deep/evaluation/box_overlap.h"
#include "pcl_vote3deep/evaluation/kitti_evaluator.h"

namespace pcl_vote3deep {
namespace kitti_eval {

struct EvalObject {
  std::string type;
  ImageBox box2d;
  CameraBox3D box3d;
  double truncation = 0.0;
  int occlusion = 0;
  double alpha = 0.0;
  double score = 0.0;
};

struct FrameData {
  std::vector<EvalObject> gt;
  std::vector<EvalObject> det;
  std::vector<std::size_t> dontcare;  // indices into gt
};

/// Overlaps of every detection with every ground truth (row-major by detection), and with
/// every DontCare region (intersection over the detection's area; image metric only).
struct FrameOverlaps {
  std::size_t n_gt = 0, n_dc = 0;
  std::vector<double> det_gt;
  std::vector<double> det_dc;
  double gt(std::size_t det, std::size_t g) const { return det_gt[det * n_gt + g]; }
  double dc(std::size_t det, std::size_t k) const { return det_dc[det * n_dc + k]; }
};

struct ClassCurves {
  KittiApResult ap;
  KittiApResult aos;
};

/// The frames, converted once, and their overlaps for one metric (AOS uses the image overlaps).
struct PreparedFrames {
  std::vector<FrameData> frames;
  std::vector<char> oriented;  // per frame: frameHasOrientation
  std::vector<FrameOverlaps> overlaps;
};

/// 0, 1, ..., n - 1: every frame once.
std::vector<std::size_t> allFrames(std::size_t n);

/// The frames converted (and checked against each other), without overlaps ...
PreparedFrames prepareFrames(const std::vector<FrameLabels>& gt,
                             const std::vector<FrameLabels>& res);
/// ... with the overlaps of metric.
PreparedFrames prepareFrames(const std::vector<FrameLabels>& gt,
                             const std::vector<FrameLabels>& res, KittiMetric metric);
/// Fills p.overlaps for metric (the image overlaps for AOS).
void computeMetricOverlaps(PreparedFrames& p, KittiMetric metric);

/// One class's curves over the frames order draws; with aos, the orientation similarity is
/// valid only where every drawn frame's detections carry an orientation.
ClassCurves drawnCurves(const PreparedFrames& p, const std::vector<std::size_t>& order,
                        KittiClass cls, KittiDifficulty difficulty, double min_overlap, bool aos);

/// The geometric metrics the options enable, in evaluate()'s order (AOS rides on the image one).
std::vector<KittiMetric> geometricMetrics(const KittiEvaluator::Options& o);

}  // namespace kitti_eval
}  // namespace pcl_vote3deep
