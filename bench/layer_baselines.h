// The baselines vote3deep_bench runs beside one SparseVotingConvolution layer: the dense
// reference convolution, libtorch's Conv3d and Open3D's CPU SparseConv, each given exactly the
// layer's input cells and weights, each checked against the engine's output before it is
// timed.  Big cases are timed on a sub-box of the output volume (dense, torch) or on the
// output cells of a sub-box (Open3D) and extrapolated by work (volume, resp. input-output
// pairs); every figure says whether it was extrapolated and from which fraction.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "pcl_vote3deep/engine/sparse_feature_grid.h"
#include "pcl_vote3deep/engine/sparse_voting_convolution.h"

namespace pcl_vote3deep {
namespace bench {

/// How long one timed baseline run may take.  A pilot run on a small sub-box measures the
/// baseline's rate; the timed sub-box is then sized to take about this long (whole layer if
/// that is cheaper).
struct BaselineBudget {
  double dense_seconds = 0.25;
  double torch_seconds = 0.25;
  double open3d_seconds = 0.25;
  double pilot_macs = 2e7;  ///< work of the pilot run
  int repeats = 5;
  std::vector<int> threads{1, 2};
  /// Test hook for the output checks: the baselines get every weight scaled by (1 + this), so
  /// a non-zero value must make runLayerBaselines throw.
  float weight_perturbation = 0.0f;
};

/// One baseline's result for one thread count.
struct BaselineTiming {
  std::string implementation;  ///< "dense", "libtorch", "open3d", "open3d+neighbours"
  int threads = 1;
  double median_seconds = 0.0;      ///< for the whole layer (extrapolated if fraction < 1)
  double measured_fraction = 1.0;   ///< share of the work actually run and timed
  std::uint64_t multiply_adds = 0;  ///< multiply-adds the implementation does for the whole layer
  std::string note;
};

/// Results for one layer.  available[i] false + why[i] when a baseline is not built/usable.
struct LayerBaselineResult {
  std::vector<BaselineTiming> timings;
  std::vector<std::string> unavailable;  ///< "open3d: not built (...)" etc.
  std::vector<std::string> checks;       ///< "dense: 1234 cells compared, max rel err 3e-7"
};

/// Bounding box of the occupied cells of `in` grown by the kernel radius: the volume a dense
/// convolution must cover to produce every voted output cell.
void denseOutputBox(const SparseFeatureGrid& in, const KernelSize& k, std::int32_t box[6]);

/// Runs every available baseline on layer(in) and compares it with engine_out (the engine's
/// result for in).  Throws std::runtime_error naming the baseline if any output differs by
/// more than 1e-4 relative.  cells_voted: the engine's voted-cell count (for extrapolating
/// the neighbour search).
LayerBaselineResult runLayerBaselines(const SparseVotingConvolution& layer,
                                      const SparseFeatureGrid& in,
                                      const SparseFeatureGrid& engine_out, std::size_t cells_voted,
                                      const BaselineBudget& budget);

/// Which optional baselines this binary was built with, and why not, for the report.
std::vector<std::string> baselineBuildStatus();

}  // namespace bench
}  // namespace pcl_vote3deep
