// Open3D SparseConv baseline; see open3d_baseline.h.  Only this TU includes Open3D/TBB.
#include "open3d_baseline.h"

#include <open3d/ml/impl/sparse_conv/SparseConv.h>
#include <tbb/global_control.h>

#include <cstring>
#include <vector>

namespace pcl_vote3deep {
namespace bench {

const char* open3dBaselineIsa() {
#if defined(__AVX512F__)
  return "avx512f";
#elif defined(__AVX2__)
  return "avx2";
#else
  return "x86-64";
#endif
}

void open3dSparseConv(float* out, std::size_t num_out, const float* in, std::size_t num_in, int cin,
                      int cout, int kvol, const float* w, std::size_t neighbors_size,
                      const std::int32_t* neighbors_index,
                      const std::int16_t* neighbors_kernel_index,
                      const std::int64_t* neighbors_row_splits, int threads) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                            static_cast<std::size_t>(threads));
  const std::vector<int> filter_dims{kvol, cin, cout};
  open3d::ml::impl::SparseConvComputeFeaturesCPU<float, float, std::int32_t, std::int16_t>(
      out, filter_dims, w, num_out, num_in, in, nullptr, neighbors_size, neighbors_index,
      neighbors_kernel_index, nullptr, neighbors_row_splits, false);
}

}  // namespace bench
}  // namespace pcl_vote3deep
