// Portable (baseline x86-64 / any CPU) voting kernels and the run-time kernel selection.
#include <atomic>
#include <cstdlib>
#include <cstring>

#include "voting_kernels.h"
#include "voting_tile_loop.h"

namespace pcl_vote3deep {
namespace detail {

void voteTileGeneric(const TileJob& j) {
  const int lanes = j.lanes, cin = j.cin, tap_stride = cin * lanes;
  float v[512];  // lanes <= 512 is checked by the layer (falls back to chunks otherwise)
  traverseTile(
      j, [&](std::int32_t r, const float* wp_dx, int dy0, int dy1, float* const* col_row, int off) {
        const float* h = j.in_f + static_cast<std::size_t>(r) * cin;
        for (int dy = dy0; dy <= dy1; ++dy) {
          const float* w = wp_dx + static_cast<std::size_t>(dy) * tap_stride;
          float* a = col_row[-dy] + off;
          for (int base = 0; base < lanes; base += 512) {
            const int n = std::min(512, lanes - base);
            for (int l = 0; l < n; ++l) v[l] = 0.0f;
            for (int c = 0; c < cin; ++c) {
              const float hc = h[c];
              const float* wc = w + static_cast<std::size_t>(c) * lanes + base;
              for (int l = 0; l < n; ++l) v[l] += hc * wc[l];
            }
            for (int l = 0; l < n; ++l) a[base + l] += v[l];
          }
        }
      });
}

void backTileGeneric(const TileJob& j) {
  const int lanes = j.lanes, cin = j.cin, tap_stride = cin * lanes;
  traverseTile(
      j, [&](std::int32_t r, const float* wp_dx, int dy0, int dy1, float* const* col_row, int off) {
        const float* h = j.in_f + static_cast<std::size_t>(r) * cin;
        float* gh = j.grad_in + static_cast<std::size_t>(r) * cin;
        const std::size_t dx_off = static_cast<std::size_t>(wp_dx - j.wp);
        for (int dy = dy0; dy <= dy1; ++dy) {
          const float* w = wp_dx + static_cast<std::size_t>(dy) * tap_stride;
          float* gw = j.grad_wp + dx_off + static_cast<std::size_t>(dy) * tap_stride;
          const float* g = col_row[-dy] + off;
          for (int c = 0; c < cin; ++c) {
            const float* wc = w + static_cast<std::size_t>(c) * lanes;
            float* gwc = gw + static_cast<std::size_t>(c) * lanes;
            const float hc = h[c];
            float s = 0.0f;
            for (int l = 0; l < lanes; ++l) {
              s += wc[l] * g[l];
              gwc[l] += hc * g[l];
            }
            gh[c] += s;
          }
        }
      });
}

namespace {
std::atomic<int> g_force_generic{0};

bool cpuHasAvx512() {
#if defined(VOTE3DEEP_HAVE_AVX512_KERNELS) && (defined(__GNUC__) || defined(__clang__))
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
         __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512bw");
#else
  return false;
#endif
}

bool simdAllowed() {
  static const bool allowed = [] {
    const char* e = std::getenv("VOTE3DEEP_DISABLE_SIMD");
    return !(e && *e && std::strcmp(e, "0") != 0) && cpuHasAvx512();
  }();
  return allowed;
}
}  // namespace

VoteTileFn selectVoteTile() {
#if defined(VOTE3DEEP_HAVE_AVX512_KERNELS)
  if (!g_force_generic.load(std::memory_order_relaxed) && simdAllowed()) return &voteTileAvx512;
#endif
  return &voteTileGeneric;
}

bool readsNonzeroLists(VoteTileFn fn, int vote_lanes) {
#if defined(VOTE3DEEP_HAVE_AVX512_KERNELS)
  return fn == &voteTileAvx512 &&
         shortVoteKernel(paddedLanes(vote_lanes), vote_lanes) != ShortVoteKernel::kNone;
#else
  (void)fn, (void)vote_lanes;
  return false;
#endif
}

const char* voteKernelName() { return selectVoteTile() == &voteTileGeneric ? "generic" : "avx512"; }

void forceGenericKernel(bool force) { g_force_generic.store(force ? 1 : 0); }

}  // namespace detail
}  // namespace pcl_vote3deep
