// Peak single-precision FMA throughput of this machine, measured with a register-only AVX-512
// (or AVX2/SSE fallback) kernel, the denominator of the "fraction of peak" column of
// vote3deep_bench.  Plain C++, no Eigen/PCL types: the wide code lives in its own TU.
#pragma once

#include <string>

namespace pcl_vote3deep {
namespace bench {

struct PeakFlops {
  double gflops = 0.0;  ///< measured GFLOP/s (1 FMA = 2 flops) with the given thread count
  int threads = 1;
  std::string isa;  ///< "avx512f", "avx2+fma" or "scalar"
};

/// Runs an FMA-bound loop on `threads` OpenMP threads for about `seconds` and returns the rate.
PeakFlops measurePeakFlops(int threads, double seconds = 0.2);

}  // namespace bench
}  // namespace pcl_vote3deep
