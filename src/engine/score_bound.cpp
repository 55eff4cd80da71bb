// ScoreBound: see score_bound.h.
#include "score_bound.h"

#include <algorithm>
#include <cmath>

namespace pcl_vote3deep {
namespace detail {

ScoreBound::ScoreBound(const float* weights, float bias, int kx, int ky, int kz, int cin, int cout,
                       int channel, int x_blocks)
    : kx_(kx), ky_(ky), kz_(kz), cin_(cin), nb_(std::max(1, std::min(kx, x_blocks))) {
  for (int b = 0; b < nb_; ++b) {
    block_lo_.push_back(b * kx / nb_);
    block_hi_.push_back((b + 1) * kx / nb_ - 1);
  }
  mmax_.assign(static_cast<std::size_t>(nb_) * kz * cin, -HUGE_VAL);
  mmin_.assign(mmax_.size(), HUGE_VAL);
  mabs_.assign(cin, 0.0);
  for (int b = 0; b < nb_; ++b)
    for (int dx = block_lo_[b]; dx <= block_hi_[b]; ++dx)
      for (int dy = 0; dy < ky; ++dy)
        for (int dz = 0; dz < kz; ++dz)
          for (int c = 0; c < cin; ++c) {
            const double w =
                weights[((static_cast<std::size_t>(dx) * ky + dy) * kz + dz) * cin * cout +
                        static_cast<std::size_t>(c) * cout + channel];
            const std::size_t i = (static_cast<std::size_t>(b) * kz + dz) * cin + c;
            mmax_[i] = std::max(mmax_[i], w);
            mmin_[i] = std::min(mmin_[i], w);
            mabs_[c] = std::max(mabs_[c], std::fabs(w));
          }
  const double terms = static_cast<double>(kx) * ky * kz * cin;
  gamma_ = 1.01 * (terms + 2.0) * std::ldexp(1.0, -24);
  bias_ = bias;
}

void ScoreBound::setScale(const float* max_abs_feature) {
  // The largest |value| of one cell at one tap offset, and a receptive field's worth of them,
  // stay below 2^30 units (sliding sums add one row before removing one: < 2^31).
  double largest = 0.0;
  for (int c = 0; c < cin_; ++c) {
    double m = 0.0;
    for (std::size_t i = static_cast<std::size_t>(c); i < mmax_.size(); i += cin_)
      m = std::max({m, std::fabs(mmax_[i]), std::fabs(mmin_[i])});
    largest += (m + gamma_ * mabs_[c]) * std::fabs(static_cast<double>(max_abs_feature[c]));
  }
  const double volume = static_cast<double>(kx_) * ky_ * kz_;
  unit_ = largest > 0.0 ? largest * (volume + 1.0) * 1.0000001 / std::ldexp(1.0, 30) : 1.0;
}

std::size_t ScoreBound::pruneTile(const TileJob& j, float** columns, const std::uint64_t* omask,
                                  int words, int zt, float threshold, bool use_nonzero_lists,
                                  Scratch& s) const {
  const int T = j.tile_x, WY = j.window_y, WX = T + kx_ - 1, nb = nb_, kz = kz_, cin = cin_;
  const int two_k = kz - 1;
  const std::int32_t ne = j.row_start[WX];
  // Per non-empty window column and block: the z-convolution of the cells' values.
  const std::size_t bstride = static_cast<std::size_t>(zt);
  s.b.assign(static_cast<std::size_t>(ne) * nb * bstride, 0);
  s.cell.resize(static_cast<std::size_t>(nb) * kz);
  const double inv_unit = 1.0 / unit_;
  for (std::int32_t k = 0; k < ne; ++k) {
    const std::int32_t col = j.row_col[k];
    for (std::int32_t r = j.col_start[col], r1 = r + j.col_count[col]; r < r1; ++r) {
      std::fill(s.cell.begin(), s.cell.end(), 0.0);
      double margin = 0.0;
      auto add = [&](int c, double h) {
        margin += mabs_[c] * std::fabs(h);
        const std::vector<double>& m = h >= 0.0 ? mmax_ : mmin_;
        for (int bz = 0; bz < nb * kz; ++bz)
          s.cell[bz] += m[static_cast<std::size_t>(bz) * cin + c] * h;
      };
      if (use_nonzero_lists) {
        for (std::int32_t e = j.nz_start[r]; e < j.nz_start[r + 1]; ++e) add(j.nz_c[e], j.nz_v[e]);
      } else {
        const float* h = j.in_f + static_cast<std::size_t>(r) * cin;
        for (int c = 0; c < cin; ++c)
          if (h[c] != 0.0f) add(c, h[c]);
      }
      margin *= gamma_;
      const int iz = j.in_z[r] - j.zlo;
      for (int b = 0; b < nb; ++b) {
        std::int32_t* dst = &s.b[(static_cast<std::size_t>(k) * nb + b) * bstride];
        for (int dz = 0; dz < kz; ++dz) {
          // Rounded up; the relative 1e-12 covers the double arithmetic above.
          const double v = s.cell[static_cast<std::size_t>(b) * kz + dz] + margin;
          dst[iz + two_k - dz] +=
              static_cast<std::int32_t>(std::ceil((v + 1e-12 * std::fabs(v)) * inv_unit));
        }
      }
    }
  }
  // Per non-empty window column and block: the largest z-window sum (any output z).
  s.y.assign(static_cast<std::size_t>(WX) * WY * nb, 0);  // [(wx * WY + wy) * nb + b]
  for (int wx = 0; wx < WX; ++wx)
    for (std::int32_t k = j.row_start[wx]; k < j.row_start[wx + 1]; ++k) {
      const std::size_t cell = (static_cast<std::size_t>(wx) * WY + j.row_wy[k]) * nb;
      for (int b = 0; b < nb; ++b) {
        const std::int32_t* src = &s.b[(static_cast<std::size_t>(k) * nb + b) * bstride];
        s.y[cell + b] = *std::max_element(src, src + bstride);
      }
    }
  const double base = bias_ + gamma_ * std::fabs(bias_);
  const double limit = static_cast<double>(threshold) - 1e-9 * (1.0 + std::fabs(threshold));
  std::size_t live = 0;
  for (int tx = 0; tx < T; ++tx)
    for (int ty = 0; ty < T; ++ty) {
      const std::size_t c = static_cast<std::size_t>(tx) * T + ty;
      if (!columns[c]) continue;
      std::int64_t sum = 0;
      for (int b = 0; b < nb; ++b)
        for (int dx = block_lo_[b]; dx <= block_hi_[b]; ++dx) {
          const std::int32_t* row = &s.y[(static_cast<std::size_t>(tx + dx) * WY + ty) * nb + b];
          for (int dy = 0; dy < ky_; ++dy) sum += row[static_cast<std::size_t>(dy) * nb];
        }
      std::size_t bits = 0;
      for (int w = 0; w < words; ++w)
        bits += static_cast<std::size_t>(__builtin_popcountll(omask[c * words + w]));
      if (base + unit_ * static_cast<double>(sum) <= limit)
        columns[c] = nullptr;
      else
        live += bits;
    }
  return live;
}

}  // namespace detail
}  // namespace pcl_vote3deep
