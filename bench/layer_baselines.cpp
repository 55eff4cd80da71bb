// Baselines beside one layer; see layer_baselines.h.
#include "layer_baselines.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "dense_reference_conv.h"
#include "pcl_vote3deep/common/order_statistics.h"
#ifdef VOTE3DEEP_BENCH_HAVE_TORCH
#include "torch_baseline.h"
#endif
#ifdef VOTE3DEEP_BENCH_HAVE_OPEN3D
#include "open3d_baseline.h"
#endif

namespace pcl_vote3deep {
namespace bench {
namespace {

using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

DenseBox grow(const DenseBox& b, int I, int J, int K) {
  DenseBox g = b;
  g.x0 -= I;
  g.y0 -= J;
  g.z0 -= K;
  g.nx += 2 * I;
  g.ny += 2 * J;
  g.nz += 2 * K;
  return g;
}

DenseBox fullOutputBox(const SparseFeatureGrid& in, const KernelSize& k) {
  std::int32_t b[6];
  denseOutputBox(in, k, b);
  DenseBox box;
  box.x0 = b[0];
  box.y0 = b[1];
  box.z0 = b[2];
  box.nx = b[3] - b[0] + 1;
  box.ny = b[4] - b[1] + 1;
  box.nz = b[5] - b[2] + 1;
  return box;
}

/// Square (in x, y) sub-box of `full`, full height, centred at (cx, cy), side s.
DenseBox squareSubBox(const DenseBox& full, std::int32_t cx, std::int32_t cy, std::int32_t s) {
  DenseBox b = full;
  auto clampAxis = [](std::int32_t c, std::int32_t side, std::int32_t lo, std::int32_t n,
                      std::int32_t& o0, std::int32_t& on) {
    side = std::min(side, n);
    std::int32_t start = c - side / 2;
    start = std::max(lo, std::min(start, lo + n - side));
    o0 = start;
    on = side;
  };
  clampAxis(cx, s, full.x0, full.nx, b.x0, b.nx);
  clampAxis(cy, s, full.y0, full.ny, b.y0, b.ny);
  return b;
}

/// Largest square sub-box whose cost stays within budget (at least side 1).
template <typename Cost>
DenseBox chooseSubBox(const DenseBox& full, std::int32_t cx, std::int32_t cy, double budget,
                      Cost cost) {
  const std::int32_t smax = std::max(full.nx, full.ny);
  if (cost(full) <= budget) return full;
  std::int32_t lo = 1, hi = smax;  // cost(lo) assumed ok, cost(hi) too big
  while (hi - lo > 1) {
    const std::int32_t mid = lo + (hi - lo) / 2;
    if (cost(squareSubBox(full, cx, cy, mid)) <= budget)
      lo = mid;
    else
      hi = mid;
  }
  return squareSubBox(full, cx, cy, lo);
}

/// Sub-box sized by time: a pilot run of `trial` (returns one run's seconds) on a box of about
/// pilot_cost gives the rate; the result is the box that takes about target_seconds.
template <typename Cost, typename Trial>
DenseBox timedSubBox(const DenseBox& full, std::int32_t cx, std::int32_t cy, Cost cost, Trial trial,
                     double pilot_cost, double target_seconds) {
  const DenseBox pilot = chooseSubBox(full, cx, cy, pilot_cost, cost);
  if (pilot.volume() == full.volume()) return full;
  const double t = std::max(trial(pilot), 1e-6);
  const double rate = std::max(cost(pilot), 1.0) / t;
  return chooseSubBox(full, cx, cy, rate * target_seconds, cost);
}

/// Centre of the sub-boxes: the occupied column nearest the median x and y of the input cells.
void dataCentre(const SparseFeatureGrid& in, std::int32_t& cx, std::int32_t& cy) {
  cx = cy = 0;
  if (in.empty()) return;
  std::vector<std::int32_t> xs, ys;
  xs.reserve(in.size());
  ys.reserve(in.size());
  for (const auto& c : in.coords()) {
    xs.push_back(c.x);
    ys.push_back(c.y);
  }
  const std::int32_t mx = medianElementInPlace(xs.begin(), xs.end()),
                     my = medianElementInPlace(ys.begin(), ys.end());
  // Snap to the occupied column nearest the medians: every box holding it has voted cells.
  std::int64_t best = -1;
  for (const auto& c : in.coords()) {
    const std::int64_t d = std::abs(static_cast<std::int64_t>(c.x) - mx) +
                           std::abs(static_cast<std::int64_t>(c.y) - my);
    if (best < 0 || d < best) {
      best = d;
      cx = c.x;
      cy = c.y;
    }
  }
}

/// Exact number of (input cell, output cell of box) pairs linked by a kernel tap: the work of
/// an output-centric sparse convolution restricted to the voted cells of box.
[[maybe_unused]] double pairsInBox(const SparseFeatureGrid& in, const KernelSize& k,
                                   const DenseBox& b) {
  const int I = k.x / 2, J = k.y / 2, K = k.z / 2;
  double n = 0.0;
  for (const auto& q : in.coords()) {
    const std::int64_t ox = std::min(q.x + I, b.x0 + b.nx - 1) - std::max(q.x - I, b.x0) + 1;
    if (ox <= 0) continue;
    const std::int64_t oy = std::min(q.y + J, b.y0 + b.ny - 1) - std::max(q.y - J, b.y0) + 1;
    if (oy <= 0) continue;
    const std::int64_t oz = std::min(q.z + K, b.z0 + b.nz - 1) - std::max(q.z - K, b.z0) + 1;
    if (oz <= 0) continue;
    n += static_cast<double>(ox * oy * oz);
  }
  return n;
}

/// Channel-planar dense copy [c][box] of the input cells inside box.
std::vector<float> denseInput(const SparseFeatureGrid& in, const DenseBox& box) {
  const int C = in.channels();
  std::vector<float> d(static_cast<std::size_t>(C) * box.volume(), 0.0f);
  const std::size_t plane = box.volume();
  for (std::size_t r = 0; r < in.size(); ++r) {
    const CellCoord& c = in.coord(r);
    if (!box.contains(c.x, c.y, c.z)) continue;
    const std::size_t off = box.offset(c.x, c.y, c.z);
    const float* f = in.row(r);
    for (int ch = 0; ch < C; ++ch) d[static_cast<std::size_t>(ch) * plane + off] = f[ch];
  }
  return d;
}

/// 1 for every cell of box that receives at least one vote (an occupied input in its
/// receptive field): the set a dense convolution "restricted to non-empty cells" covers.
std::vector<std::uint8_t> votedMask(const SparseFeatureGrid& in, const KernelSize& k,
                                    const DenseBox& box) {
  const int I = k.x / 2, J = k.y / 2, K = k.z / 2;
  const DenseBox g = grow(box, I, J, K);
  std::vector<std::uint8_t> mask(box.volume(), 0);
  for (const auto& q : in.coords()) {
    if (!g.contains(q.x, q.y, q.z)) continue;
    // Output p receives a vote from q if q = p + d, d in [-I, I] x [-J, J] x [-K, K].
    const std::int32_t x0 = std::max(q.x - I, box.x0), x1 = std::min(q.x + I, box.x0 + box.nx - 1);
    const std::int32_t y0 = std::max(q.y - J, box.y0), y1 = std::min(q.y + J, box.y0 + box.ny - 1);
    const std::int32_t z0 = std::max(q.z - K, box.z0), z1 = std::min(q.z + K, box.z0 + box.nz - 1);
    for (std::int32_t x = x0; x <= x1; ++x)
      for (std::int32_t y = y0; y <= y1; ++y)
        for (std::int32_t z = z0; z <= z1; ++z) mask[box.offset(x, y, z)] = 1;
  }
  return mask;
}

/// Root mean square of the engine's output values: the floor of the relative tolerance, so
/// values that cancel to ~0 are compared against the layer's typical magnitude.
double outputScale(const SparseFeatureGrid& out) {
  double s = 0.0;
  const std::size_t n = out.size() * static_cast<std::size_t>(out.channels());
  const float* p = out.size() ? out.row(0) : nullptr;
  for (std::size_t i = 0; i < n; ++i) s += static_cast<double>(p[i]) * p[i];
  return n ? std::sqrt(s / static_cast<double>(n)) : 1.0;
}

/// Compares a baseline's pre-activation values (bias included) on the voted cells of box with
/// the engine's output.  get(i, o) = value of the i-th voted cell (cells[i]) for map o.
/// Throws std::runtime_error on any mismatch; returns a summary line.
template <typename Get>
std::string checkAgainstEngine(const char* who, const std::vector<CellCoord>& cells, Get get,
                               const DenseBox& box, const std::vector<std::uint8_t>& mask,
                               const SparseVotingConvolution& layer, const SparseFeatureGrid& eng,
                               double scale) {
  const int Co = layer.outChannels();
  constexpr double kTol = 1e-4;
  std::size_t compared = 0, pruned = 0;
  double max_rel = 0.0;
  auto fail = [&](const CellCoord& p, const std::string& what) {
    std::ostringstream s;
    s << who << " output differs from SparseVotingConvolution at cell (" << p.x << ", " << p.y
      << ", " << p.z << "): " << what;
    throw std::runtime_error(s.str());
  };
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const CellCoord& p = cells[i];
    const std::int64_t r = eng.find(p);
    if (r < 0) {
      // Absent from the engine's output: only allowed if ReLU zeroed every map.
      for (int o = 0; o < Co; ++o) {
        const double v = get(i, o);
        if (!layer.relu() || v > kTol * scale) {
          std::ostringstream s;
          s << "cell missing from the engine output, baseline map " << o << " = " << v;
          fail(p, s.str());
        }
      }
      ++pruned;
      continue;
    }
    const float* e = eng.row(static_cast<std::size_t>(r));
    for (int o = 0; o < Co; ++o) {
      double v = get(i, o);
      if (layer.relu()) v = std::max(v, 0.0);
      const double err = std::abs(v - static_cast<double>(e[o]));
      const double rel = err / std::max({std::abs(v), std::abs(static_cast<double>(e[o])), scale});
      max_rel = std::max(max_rel, rel);
      if (rel > kTol) {
        std::ostringstream s;
        s << "map " << o << ": baseline " << v << ", engine " << e[o] << " (relative error " << rel
          << " > 1e-4)";
        fail(p, s.str());
      }
    }
    ++compared;
  }
  // The engine must not produce cells that receive no votes.
  for (std::size_t r = 0; r < eng.size(); ++r) {
    const CellCoord& p = eng.coord(r);
    if (box.contains(p.x, p.y, p.z) && !mask[box.offset(p.x, p.y, p.z)])
      fail(p, "engine output cell receives no vote from any occupied input");
  }
  if (compared == 0 && pruned == 0)
    throw std::runtime_error(std::string(who) + " check covered no voted cell (sub-box empty)");
  std::ostringstream s;
  s << who << ": " << compared << " output cells equal (max rel. err " << max_rel << "), " << pruned
    << " ReLU-pruned cells confirmed zero";
  return s.str();
}

/// Voted cells of box in box order.
std::vector<CellCoord> votedCells(const DenseBox& box, const std::vector<std::uint8_t>& mask) {
  std::vector<CellCoord> cells;
  for (std::int32_t x = box.x0; x < box.x0 + box.nx; ++x)
    for (std::int32_t y = box.y0; y < box.y0 + box.ny; ++y)
      for (std::int32_t z = box.z0; z < box.z0 + box.nz; ++z)
        if (mask[box.offset(x, y, z)]) cells.push_back(CellCoord{x, y, z});
  return cells;
}

std::string fractionNote(double f) {
  if (f >= 1.0) return "whole layer";
  std::ostringstream s;
  s.precision(3);
  s << "timed on " << 100.0 * f << "% of the work, extrapolated";
  return s.str();
}

}  // namespace

void denseOutputBox(const SparseFeatureGrid& in, const KernelSize& k, std::int32_t box[6]) {
  CellCoord lo, hi;
  in.bounds(lo, hi);
  box[0] = lo.x - k.x / 2;
  box[1] = lo.y - k.y / 2;
  box[2] = lo.z - k.z / 2;
  box[3] = hi.x + k.x / 2;
  box[4] = hi.y + k.y / 2;
  box[5] = hi.z + k.z / 2;
}

std::vector<std::string> baselineBuildStatus() {
  std::vector<std::string> s;
  s.push_back("dense: straightforward direct convolution (bench/dense_reference_conv.cpp)");
#ifdef VOTE3DEEP_BENCH_HAVE_TORCH
  s.push_back("libtorch: built, " + torchDescription());
#else
  s.push_back(std::string("libtorch: not built (") + VOTE3DEEP_BENCH_TORCH_MISSING + ")");
#endif
#ifdef VOTE3DEEP_BENCH_HAVE_OPEN3D
  s.push_back(std::string("open3d: built from ") + VOTE3DEEP_BENCH_OPEN3D_HEADER +
              " (SparseConvComputeFeaturesCPU, TBB), compiled for " + open3dBaselineIsa());
#else
  s.push_back(std::string("open3d: not built (") + VOTE3DEEP_BENCH_OPEN3D_MISSING + ")");
#endif
  return s;
}

LayerBaselineResult runLayerBaselines(const SparseVotingConvolution& layer,
                                      const SparseFeatureGrid& in,
                                      const SparseFeatureGrid& engine_out,
                                      [[maybe_unused]] std::size_t cells_voted,
                                      const BaselineBudget& budget) {
  LayerBaselineResult res;
  if (in.empty()) {
    res.unavailable.push_back("all baselines: empty input grid");
    return res;
  }
  const KernelSize k = layer.kernel();
  const int I = k.x / 2, J = k.y / 2, K = k.z / 2;
  const int Ci = layer.inChannels(), Co = layer.outChannels();
  const double taps = k.volume();
  const DenseBox full = fullOutputBox(in, k);
  const double dense_macs_full = static_cast<double>(full.volume()) * taps * Ci * Co;
  std::int32_t cx = 0, cy = 0;
  dataCentre(in, cx, cy);
  const double scale = outputScale(engine_out);
  std::vector<float> weights = layer.weights();
  for (float& v : weights) v *= 1.0f + budget.weight_perturbation;
  const float* w = weights.data();
  const float* b = layer.biases().data();

  // ---- dense baselines over the bounding volume (reference convolution, libtorch) ----------
  // run(din, box, dout, threads) computes box's outputs from din (box grown by the kernel
  // half-widths) and returns its own seconds.  warm_trial: the pilot runs twice and times the
  // second call (libtorch's first call sets up its kernels).
  auto denseVolumeBaseline = [&](const char* impl, const char* check_name, double seconds_budget,
                                 bool warm_trial, int check_threads, auto&& run) {
    auto cost = [&](const DenseBox& bx) {
      return static_cast<double>(bx.volume()) * taps * Ci * Co;
    };
    auto trial = [&](const DenseBox& bx) {
      const std::vector<float> din = denseInput(in, grow(bx, I, J, K));
      std::vector<float> dout(static_cast<std::size_t>(Co) * bx.volume());
      if (warm_trial) run(din, bx, dout, 1);
      return run(din, bx, dout, 1);
    };
    const DenseBox box = timedSubBox(full, cx, cy, cost, trial, budget.pilot_macs, seconds_budget);
    const std::vector<float> din = denseInput(in, grow(box, I, J, K));
    std::vector<float> dout(static_cast<std::size_t>(Co) * box.volume());
    const auto mask = votedMask(in, k, box);
    const auto cells = votedCells(box, mask);
    run(din, box, dout, check_threads);
    res.checks.push_back(checkAgainstEngine(
        check_name, cells,
        [&](std::size_t i, int o) {
          const CellCoord& p = cells[i];
          return static_cast<double>(
              dout[static_cast<std::size_t>(o) * box.volume() + box.offset(p.x, p.y, p.z)]);
        },
        box, mask, layer, engine_out, scale));
    const double frac = static_cast<double>(box.volume()) / static_cast<double>(full.volume());
    for (int t : budget.threads) {
      std::vector<double> ts;
      run(din, box, dout, t);  // warm-up
      for (int r = 0; r < budget.repeats; ++r) ts.push_back(run(din, box, dout, t));
      BaselineTiming bt;
      bt.implementation = impl;
      bt.threads = t;
      bt.measured_fraction = frac;
      bt.median_seconds = median(ts) / frac;
      bt.multiply_adds = static_cast<std::uint64_t>(dense_macs_full);
      bt.note = fractionNote(frac) + " (by volume)";
      res.timings.push_back(bt);
    }
  };

  denseVolumeBaseline("dense", "dense reference", budget.dense_seconds, false, 1,
                      [&](const std::vector<float>& din, const DenseBox& bx,
                          std::vector<float>& dout, int threads) {
                        const auto t0 = Clock::now();
                        denseConvolution(din.data(), grow(bx, I, J, K), Ci, w, b, k.x, k.y, k.z, Co,
                                         dout.data(), bx, threads);
                        return seconds(t0);
                      });

#ifdef VOTE3DEEP_BENCH_HAVE_TORCH
  {
    TorchConv3d conv(w, b, k.x, k.y, k.z, Ci, Co);
    denseVolumeBaseline("libtorch", "libtorch conv3d", budget.torch_seconds, true,
                        budget.threads.front(),
                        [&](const std::vector<float>& din, const DenseBox& bx,
                            std::vector<float>& dout, int threads) {
                          return conv.run(din.data(), bx.nx, bx.ny, bx.nz, dout.data(), threads);
                        });
    omp_set_num_threads(budget.threads.back());
  }
#else
  res.unavailable.push_back(std::string("libtorch: ") + VOTE3DEEP_BENCH_TORCH_MISSING);
#endif

  // ---- Open3D SparseConv -------------------------------------------------------------------
#ifdef VOTE3DEEP_BENCH_HAVE_OPEN3D
  if (k.volume() > 32767) {
    res.unavailable.push_back("open3d: kernel has more than 32767 taps (int16 kernel index)");
  } else if (std::string(open3dBaselineIsa()) == "avx512f" && !__builtin_cpu_supports("avx512f")) {
    res.unavailable.push_back("open3d: baseline compiled for AVX-512, this CPU lacks it");
  } else {
    const double pair_macs = static_cast<double>(Ci) * Co;
    auto cost = [&](const DenseBox& bx) { return pairsInBox(in, k, bx) * pair_macs; };
    // Neighbour lists in Open3D's CSR format: for output p, every occupied q = p + d_t with
    // its tap index t (the engine's tap numbering = Open3D's kernel element index).
    std::vector<std::int32_t> nidx;
    std::vector<std::int16_t> nker;
    std::vector<std::int64_t> splits;
    std::vector<CellCoord> cells;
    auto buildNeighbours = [&]() {
      nidx.clear();
      nker.clear();
      splits.assign(1, 0);
      const CellHashMap& index = in.index();
      for (const CellCoord& p : cells) {
        int t = 0;
        for (int dx = -I; dx <= I; ++dx)
          for (int dy = -J; dy <= J; ++dy)
            for (int dz = -K; dz <= K; ++dz, ++t) {
              const std::int64_t r =
                  index.find(packCellCoord(CellCoord{p.x + dx, p.y + dy, p.z + dz}));
              if (r >= 0) {
                nidx.push_back(static_cast<std::int32_t>(r));
                nker.push_back(static_cast<std::int16_t>(t));
              }
            }
        splits.push_back(static_cast<std::int64_t>(nidx.size()));
      }
    };
    std::vector<float> out;
    auto run = [&](int threads) {
      out.resize(cells.size() * static_cast<std::size_t>(Co));
      open3dSparseConv(out.data(), cells.size(), in.row(0), in.size(), Ci, Co, k.volume(), w,
                       nidx.size(), nidx.data(), nker.data(), splits.data(), threads);
    };
    auto trial = [&](const DenseBox& bx) {
      cells = votedCells(bx, votedMask(in, k, bx));
      buildNeighbours();
      run(1);
      const auto t0 = Clock::now();
      run(1);
      return seconds(t0);
    };
    const DenseBox box =
        timedSubBox(full, cx, cy, cost, trial, budget.pilot_macs, budget.open3d_seconds);
    const auto mask = votedMask(in, k, box);
    cells = votedCells(box, mask);
    std::vector<double> tn;
    buildNeighbours();
    for (int r = 0; r < budget.repeats; ++r) {
      const auto t0 = Clock::now();
      buildNeighbours();
      tn.push_back(seconds(t0));
    }
    const double neighbour_seconds = median(tn);
    run(budget.threads.front());
    res.checks.push_back(checkAgainstEngine(
        "open3d SparseConv", cells,
        [&](std::size_t i, int o) {
          return static_cast<double>(out[i * static_cast<std::size_t>(Co) + o]) + b[o];
        },
        box, mask, layer, engine_out, scale));
    const double pairs_total = static_cast<double>(in.size()) * taps;
    const double frac = static_cast<double>(nidx.size()) / pairs_total;
    const double frac_n =
        cells_voted ? static_cast<double>(cells.size()) / static_cast<double>(cells_voted) : frac;
    for (int t : budget.threads) {
      std::vector<double> ts;
      run(t);
      for (int r = 0; r < budget.repeats; ++r) {
        const auto t0 = Clock::now();
        run(t);
        ts.push_back(seconds(t0));
      }
      BaselineTiming bt;
      bt.implementation = "open3d";
      bt.threads = t;
      bt.measured_fraction = frac;
      bt.median_seconds = median(ts) / frac;
      bt.multiply_adds = static_cast<std::uint64_t>(pairs_total * pair_macs);
      bt.note = fractionNote(frac) + " (by input-output pairs); neighbour lists prebuilt";
      res.timings.push_back(bt);
      BaselineTiming bn = bt;
      bn.implementation = "open3d+neighbours";
      bn.median_seconds = bt.median_seconds + neighbour_seconds / frac_n;
      bn.note = "plus the bench's single-threaded hash neighbour search, " + fractionNote(frac_n) +
                " (by output cells)";
      res.timings.push_back(bn);
    }
  }
#else
  res.unavailable.push_back(std::string("open3d: ") + VOTE3DEEP_BENCH_OPEN3D_MISSING);
#endif
  return res;
}

}  // namespace bench
}  // namespace pcl_vote3deep
