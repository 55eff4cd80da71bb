// Test helpers for the engine suite: random sparse grids and a plain dense reference of eq. 1.
#pragma once

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <tuple>
#include <vector>

#include "pcl_vote3deep/engine/sparse_voting_convolution.h"

namespace v3dtest {

using pcl_vote3deep::CellCoord;
using pcl_vote3deep::KernelSize;
using pcl_vote3deep::SparseFeatureGrid;
using pcl_vote3deep::SparseVotingConvolution;

inline std::tuple<int, int, int> key(const CellCoord& c) { return {c.x, c.y, c.z}; }

/// n random distinct cells in [lo, hi]^3 (per axis), features uniform in [-1, 1] (or [0, 1] when
/// positive), some rows all-zero if zero_rows.
inline SparseFeatureGrid randomGrid(std::mt19937& rng, int channels, int n, CellCoord lo,
                                    CellCoord hi, bool positive = false, bool zero_rows = false) {
  SparseFeatureGrid g(channels, 0.2f);
  std::uniform_int_distribution<int> dx(lo.x, hi.x), dy(lo.y, hi.y), dz(lo.z, hi.z);
  std::uniform_real_distribution<float> val(positive ? 0.05f : -1.0f, 1.0f);
  std::uniform_int_distribution<int> coin(0, 9);
  for (int i = 0, tries = 0; i < n && tries < 100 * n; ++tries) {
    CellCoord c{dx(rng), dy(rng), dz(rng)};
    if (g.contains(c)) continue;
    const std::size_t r = g.addCell(c);
    const bool zero = zero_rows && coin(rng) == 0;
    for (int k = 0; k < channels; ++k) g.row(r)[k] = zero ? 0.0f : val(rng);
    ++i;
  }
  return g;
}

inline void randomizeLayer(SparseVotingConvolution& L, std::mt19937& rng, float bias_scale = 0.3f) {
  std::uniform_real_distribution<float> w(-1.0f, 1.0f), b(-bias_scale, 0.0f);
  for (float& v : L.weights()) v = w(rng);
  for (float& v : L.biases()) v = b(rng);
}

/// Dense reference: eq. 1 evaluated over the bounding volume, restricted to cells whose
/// receptive field contains an occupied (non-zero) input cell; bias, ReLU and pruning.
inline std::map<std::tuple<int, int, int>, std::vector<double>> denseReference(
    const SparseVotingConvolution& L, const SparseFeatureGrid& in) {
  std::map<std::tuple<int, int, int>, std::vector<double>> out;
  const KernelSize k = L.kernel();
  const int I = k.x / 2, J = k.y / 2, K = k.z / 2, cin = L.inChannels(), cout = L.outChannels();
  // occupied (non-zero) inputs
  std::vector<int> act;
  for (std::size_t r = 0; r < in.size(); ++r) {
    bool nz = false;
    for (int c = 0; c < cin; ++c) nz |= in.row(r)[c] != 0.0f;
    if (nz) act.push_back(static_cast<int>(r));
  }
  if (act.empty()) return out;
  CellCoord lo = in.coord(act[0]), hi = lo;
  for (int r : act) {
    const CellCoord& c = in.coord(r);
    lo.x = std::min(lo.x, c.x), lo.y = std::min(lo.y, c.y), lo.z = std::min(lo.z, c.z);
    hi.x = std::max(hi.x, c.x), hi.y = std::max(hi.y, c.y), hi.z = std::max(hi.z, c.z);
  }
  const int X = hi.x - lo.x + 1 + 2 * I, Y = hi.y - lo.y + 1 + 2 * J, Z = hi.z - lo.z + 1 + 2 * K;
  // dense input over the padded volume (origin lo - (I, J, K))
  std::vector<double> dense(static_cast<std::size_t>(X) * Y * Z * cin, 0.0);
  std::vector<char> occ(static_cast<std::size_t>(X) * Y * Z, 0);
  auto idx = [&](int x, int y, int z) { return (static_cast<std::size_t>(x) * Y + y) * Z + z; };
  for (int r : act) {
    const CellCoord& c = in.coord(r);
    const std::size_t i = idx(c.x - lo.x + I, c.y - lo.y + J, c.z - lo.z + K);
    occ[i] = 1;
    for (int ch = 0; ch < cin; ++ch) dense[i * cin + ch] = in.row(r)[ch];
  }
  const auto& w = L.weights();
  for (int x = 0; x < X; ++x)
    for (int y = 0; y < Y; ++y)
      for (int z = 0; z < Z; ++z) {
        bool voted = false;
        std::vector<double> acc(cout, 0.0);
        for (int dx = 0; dx < k.x; ++dx)
          for (int dy = 0; dy < k.y; ++dy)
            for (int dz = 0; dz < k.z; ++dz) {
              const int px = x + dx - I, py = y + dy - J, pz = z + dz - K;
              if (px < 0 || py < 0 || pz < 0 || px >= X || py >= Y || pz >= Z) continue;
              const std::size_t i = idx(px, py, pz);
              if (!occ[i]) continue;
              voted = true;
              for (int c = 0; c < cin; ++c)
                for (int o = 0; o < cout; ++o)
                  acc[o] +=
                      static_cast<double>(
                          w[((static_cast<std::size_t>(dx) * k.y + dy) * k.z + dz) * cin * cout +
                            c * cout + o]) *
                      dense[i * cin + c];
            }
        if (!voted) continue;
        bool keep = !L.relu();
        for (int o = 0; o < cout; ++o) {
          acc[o] += L.biases()[o];
          if (L.relu()) acc[o] = std::max(acc[o], 0.0);
          keep |= acc[o] != 0.0;
        }
        if (keep) out[{x + lo.x - I, y + lo.y - J, z + lo.z - K}] = acc;
      }
  return out;
}

/// Clusters of cells (objects) on a sparse background: scores are high near a few cells only,
/// like the detector's score layers.  Some channels are zero (ReLU output).
inline SparseFeatureGrid clusteredGrid(std::mt19937& rng, int channels, bool positive) {
  SparseFeatureGrid g(channels, 0.2f);
  std::uniform_real_distribution<float> val(positive ? 0.0f : -1.0f, 1.0f);
  std::uniform_int_distribution<int> coin(0, 2), pos(-40, 40), zpos(-6, 6), off(-3, 3);
  auto add = [&](const CellCoord& c) {
    if (g.contains(c)) return;
    const std::size_t r = g.addCell(c);
    bool any = false;
    for (int k = 0; k < channels; ++k) {
      const float v = coin(rng) == 0 ? 0.0f : val(rng);
      g.row(r)[k] = v;
      any |= v != 0.0f;
    }
    if (!any) g.row(r)[0] = 0.5f;
  };
  for (int i = 0; i < 400; ++i) add(CellCoord{pos(rng), pos(rng), zpos(rng)});
  for (int k = 0; k < 6; ++k) {
    const CellCoord centre{pos(rng), pos(rng), zpos(rng) / 2};
    for (int i = 0; i < 60; ++i)
      add(CellCoord{centre.x + off(rng), centre.y + off(rng), centre.z + off(rng)});
  }
  return g;
}

/// Weights mostly negative, positive in the kernel's centre: a detector-like template.
inline void templateWeights(SparseVotingConvolution& L, std::mt19937& rng, float bias) {
  const KernelSize k = L.kernel();
  std::uniform_real_distribution<float> w(-1.0f, 0.2f), inner(0.0f, 1.0f);
  const int cin = L.inChannels(), cout = L.outChannels();
  for (int dx = 0; dx < k.x; ++dx)
    for (int dy = 0; dy < k.y; ++dy)
      for (int dz = 0; dz < k.z; ++dz) {
        const bool centre = std::abs(dx - k.x / 2) <= 1 && std::abs(dy - k.y / 2) <= 1;
        for (int c = 0; c < cin * cout; ++c)
          L.weights()[((static_cast<std::size_t>(dx) * k.y + dy) * k.z + dz) * cin * cout + c] =
              centre ? inner(rng) : w(rng);
      }
  for (float& b : L.biases()) b = bias;
}

}  // namespace v3dtest
