// Straightforward dense 3D convolution (paper eq. 1) over a box of the grid -- the
// "no sparsity" baseline of vote3deep_bench and the cross-check of every sparse result.
// Plain pointers only (no Eigen/PCL), so it may carry its own ISA clones.
#pragma once

#include <cstddef>
#include <cstdint>

namespace pcl_vote3deep {
namespace bench {

/// An axis-aligned box of cells: [x0, x0+nx) x [y0, y0+ny) x [z0, z0+nz).
struct DenseBox {
  std::int32_t x0 = 0, y0 = 0, z0 = 0;
  std::int32_t nx = 0, ny = 0, nz = 0;
  std::size_t volume() const {
    return static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny) *
           static_cast<std::size_t>(nz);
  }
  bool contains(std::int32_t x, std::int32_t y, std::int32_t z) const {
    return x >= x0 && x < x0 + nx && y >= y0 && y < y0 + ny && z >= z0 && z < z0 + nz;
  }
  /// Linear index of a cell inside the box (x slowest, z fastest).
  std::size_t offset(std::int32_t x, std::int32_t y, std::int32_t z) const {
    return (static_cast<std::size_t>(x - x0) * static_cast<std::size_t>(ny) +
            static_cast<std::size_t>(y - y0)) *
               static_cast<std::size_t>(nz) +
           static_cast<std::size_t>(z - z0);
  }
};

/// Dense convolution with the layer's weight layout
///   w[((dx * ky + dy) * kz + dz) * cin * cout + c * cout + o],  tap offset (dx-I, dy-J, dz-K):
///   out(p, o) = sum_{tap, c} w(tap, c, o) * in(p + offset(tap), c) + bias[o]   (no ReLU)
/// for every cell p of out_box.  `in` is channel-planar [c][x][y][z] over in_box, which must
/// contain out_box grown by the kernel radius (cells outside the grid are simply zero);
/// `out` is [o][x][y][z] over out_box.  bias may be null.  OpenMP over (o, x).
void denseConvolution(const float* in, const DenseBox& in_box, int cin, const float* w,
                      const float* bias, int kx, int ky, int kz, int cout, float* out,
                      const DenseBox& out_box, int threads);

}  // namespace bench
}  // namespace pcl_vote3deep
