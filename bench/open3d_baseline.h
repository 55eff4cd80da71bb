// Open3D's CPU sparse convolution (open3d/ml/impl/sparse_conv/SparseConv.h, header-only,
// TBB-parallel) as a vote3deep_bench baseline, behind a plain-pointer API.  The Open3D TU is
// compiled into its own shared library with AVX-512 flags and hidden symbols (so its Eigen
// instantiations cannot leak into the baseline-ISA code that shares Eigen types with PCL).
// Built only when CMake finds the header and TBB (VOTE3DEEP_BENCH_HAVE_OPEN3D).
#pragma once

#include <cstddef>
#include <cstdint>

#if defined(_WIN32)
#define VOTE3DEEP_OPEN3D_API
#else
#define VOTE3DEEP_OPEN3D_API __attribute__((visibility("default")))
#endif

namespace pcl_vote3deep {
namespace bench {

/// ISA flags this baseline was compiled with (e.g. "x86-64-v4"); the caller checks the CPU.
VOTE3DEEP_OPEN3D_API const char* open3dBaselineIsa();

/// Calls open3d::ml::impl::SparseConvComputeFeaturesCPU<float, float, int32_t, int16_t> with
/// filter_dims {kvol, cin, cout}, no importance, no normalisation, under a
/// tbb::global_control limiting it to `threads` threads.  Open3D's filter layout
/// [kernel element][cin][cout] (an out x in column-major matrix per element) equals the
/// engine's weight layout, so w is passed unchanged.  out is [num_out][cout] (no bias).
VOTE3DEEP_OPEN3D_API void open3dSparseConv(float* out, std::size_t num_out, const float* in,
                                           std::size_t num_in, int cin, int cout, int kvol,
                                           const float* w, std::size_t neighbors_size,
                                           const std::int32_t* neighbors_index,
                                           const std::int16_t* neighbors_kernel_index,
                                           const std::int64_t* neighbors_row_splits, int threads);

}  // namespace bench
}  // namespace pcl_vote3deep
