// Bootstrap intervals over frames for the evaluator (KittiEvaluator::bootstrap, compare, and
// evaluate() with Options::bootstrap).  Private to the evaluation module.
#pragma once

#include <array>

#include "kitti_prepared_frames.h"

namespace pcl_vote3deep {
namespace kitti_eval {

/// Throws std::invalid_argument for fewer than 1 resample or a confidence outside (0, 1).
void checkBootstrapOptions(const KittiBootstrapOptions& options);

/// Bootstrap intervals of one class and difficulty for the prepared frames' metric (index 0) and,
/// with aos (image overlaps only), its orientation similarity (index 1), from the same resamples,
/// on the OpenMP threads.
std::array<KittiApBootstrap, 2> bootstrapPrepared(const PreparedFrames& p, bool aos, KittiClass cls,
                                                  KittiDifficulty difficulty, bool loose,
                                                  const KittiBootstrapOptions& options);

}  // namespace kitti_eval
}  // namespace pcl_vote3deep
