// Register-only FMA loops for measuring peak throughput; see peak_flops.h.  Each ISA variant
// is a separate function with a target attribute, chosen at run time (__builtin_cpu_supports),
// so this TU is safe on any x86-64.
#include "peak_flops.h"

#include <immintrin.h>
#include <omp.h>

#include <chrono>

namespace pcl_vote3deep {
namespace bench {
namespace {

// 16 independent accumulator chains hide the 4-cycle FMA latency on two FMA ports.
__attribute__((target("avx512f"))) float fmaLoopAvx512(long iters) {
  __m512 a[16];
  for (int i = 0; i < 16; ++i) a[i] = _mm512_set1_ps(0.001f * static_cast<float>(i));
  const __m512 m = _mm512_set1_ps(0.999999f), c = _mm512_set1_ps(1e-7f);
  for (long it = 0; it < iters; ++it) {
#pragma GCC unroll 16
    for (int i = 0; i < 16; ++i) a[i] = _mm512_fmadd_ps(a[i], m, c);
  }
  __m512 s = a[0];
  for (int i = 1; i < 16; ++i) s = _mm512_add_ps(s, a[i]);
  alignas(64) float lanes[16];  // (_mm512_reduce_add_ps trips a GCC 12 -Wuninitialized bug)
  _mm512_store_ps(lanes, s);
  float sum = 0.0f;
  for (float v : lanes) sum += v;
  return sum;
}

__attribute__((target("avx2,fma"))) float fmaLoopAvx2(long iters) {
  __m256 a[16];
  for (int i = 0; i < 16; ++i) a[i] = _mm256_set1_ps(0.001f * static_cast<float>(i));
  const __m256 m = _mm256_set1_ps(0.999999f), c = _mm256_set1_ps(1e-7f);
  for (long it = 0; it < iters; ++it) {
#pragma GCC unroll 16
    for (int i = 0; i < 16; ++i) a[i] = _mm256_fmadd_ps(a[i], m, c);
  }
  float out[8];
  __m256 s = a[0];
  for (int i = 1; i < 16; ++i) s = _mm256_add_ps(s, a[i]);
  _mm256_storeu_ps(out, s);
  return out[0] + out[7];
}

float fmaLoopScalar(long iters) {
  float a[16];
  for (int i = 0; i < 16; ++i) a[i] = 0.001f * static_cast<float>(i);
  for (long it = 0; it < iters; ++it)
    for (int i = 0; i < 16; ++i) a[i] = a[i] * 0.999999f + 1e-7f;
  float s = 0;
  for (float v : a) s += v;
  return s;
}

}  // namespace

PeakFlops measurePeakFlops(int threads, double seconds) {
  PeakFlops r;
  r.threads = threads;
  int lanes = 1;
  float (*fn)(long) = fmaLoopScalar;
  if (__builtin_cpu_supports("avx512f")) {
    fn = fmaLoopAvx512;
    lanes = 16;
    r.isa = "avx512f";
  } else if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) {
    fn = fmaLoopAvx2;
    lanes = 8;
    r.isa = "avx2+fma";
  } else {
    r.isa = "scalar";
  }
  volatile float sink = 0.0f;
  // Calibrate: a short run to find the iteration count that takes ~seconds.
  long iters = 1 << 16;
  for (;;) {
    auto t0 = std::chrono::steady_clock::now();
    sink = sink + fn(iters);
    double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (s > 0.02 || iters > (1L << 40)) {
      iters = static_cast<long>(static_cast<double>(iters) * seconds / s) + 1;
      break;
    }
    iters *= 4;
  }
  double best = 0.0;
  for (int rep = 0; rep < 3; ++rep) {
    auto t0 = std::chrono::steady_clock::now();
    float acc = 0.0f;
#pragma omp parallel num_threads(threads) reduction(+ : acc)
    acc += fn(iters);
    double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    sink = sink + acc;
    const double flops = 2.0 * 16.0 * lanes * static_cast<double>(iters) * threads;
    if (flops / s > best) best = flops / s;
  }
  r.gflops = best * 1e-9;
  return r;
}

}  // namespace bench
}  // namespace pcl_vote3deep
