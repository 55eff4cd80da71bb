// Dense reference convolution; see dense_reference_conv.h.  The inner loop runs along z with
// unit stride, so the compiler vectorises it; target_clones gives an AVX-512 variant picked at
// load time on CPUs that have it (the default clone runs everywhere).
#include "dense_reference_conv.h"

#include <omp.h>

#include <stdexcept>

namespace pcl_vote3deep {
namespace bench {
namespace {

__attribute__((target_clones("avx512f", "avx2", "default"))) void convRow(
    const float* in, const DenseBox& in_box, int cin, const float* w, int kx, int ky, int kz,
    int cout, int o, std::int32_t x, std::int32_t y, const DenseBox& out_box, float* acc) {
  const int I = kx / 2, J = ky / 2, K = kz / 2;
  const int nz = out_box.nz;
  const std::size_t plane = in_box.volume();
  for (int dx = 0; dx < kx; ++dx) {
    for (int dy = 0; dy < ky; ++dy) {
      for (int c = 0; c < cin; ++c) {
        // Input row at (x + dx - I, y + dy - J, out_box.z0 - K ...).
        const float* row = in + static_cast<std::size_t>(c) * plane +
                           in_box.offset(x + dx - I, y + dy - J, out_box.z0 - K);
        const float* wt = w + ((static_cast<std::size_t>(dx) * ky + dy) * kz) * cin * cout +
                          static_cast<std::size_t>(c) * cout + o;
        for (int dz = 0; dz < kz; ++dz) {
          const float wv = wt[static_cast<std::size_t>(dz) * cin * cout];
          const float* r = row + dz;
          for (int z = 0; z < nz; ++z) acc[z] += wv * r[z];
        }
      }
    }
  }
}

}  // namespace

void denseConvolution(const float* in, const DenseBox& in_box, int cin, const float* w,
                      const float* bias, int kx, int ky, int kz, int cout, float* out,
                      const DenseBox& out_box, int threads) {
  const int I = kx / 2, J = ky / 2, K = kz / 2;
  if (!in_box.contains(out_box.x0 - I, out_box.y0 - J, out_box.z0 - K) ||
      !in_box.contains(out_box.x0 + out_box.nx - 1 + I, out_box.y0 + out_box.ny - 1 + J,
                       out_box.z0 + out_box.nz - 1 + K))
    throw std::invalid_argument("denseConvolution: input box does not cover the output box");
  const std::size_t ovol = out_box.volume();
  const long jobs = static_cast<long>(cout) * out_box.nx;
#pragma omp parallel for num_threads(threads) schedule(dynamic, 1)
  for (long job = 0; job < jobs; ++job) {
    const int o = static_cast<int>(job / out_box.nx);
    const std::int32_t x = out_box.x0 + static_cast<std::int32_t>(job % out_box.nx);
    for (std::int32_t y = out_box.y0; y < out_box.y0 + out_box.ny; ++y) {
      float* acc = out + static_cast<std::size_t>(o) * ovol + out_box.offset(x, y, out_box.z0);
      const float b = bias ? bias[o] : 0.0f;
      for (int z = 0; z < out_box.nz; ++z) acc[z] = b;
      convRow(in, in_box, cin, w, kx, ky, kz, cout, o, x, y, out_box, acc);
    }
  }
}

}  // namespace bench
}  // namespace pcl_vote3deep
