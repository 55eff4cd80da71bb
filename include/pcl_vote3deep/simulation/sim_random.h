// SimRandom: the simulator's small, portable pseudo-random generator (splitmix64 seeding +
// xoshiro256**).  Unlike std:: distributions its output is identical on every platform and
// standard library, which is what makes a frame reproducible from (scene seed, frame index).
#pragma once

#include <cmath>
#include <cstdint>

#include "pcl_vote3deep/geometry/angle.h"

namespace pcl_vote3deep {

class SimRandom {
 public:
  /// Seeds from any number of 64-bit keys (e.g. seed, frame index, stream id).
  explicit SimRandom(std::uint64_t key0 = 0, std::uint64_t key1 = 0, std::uint64_t key2 = 0) {
    std::uint64_t x = splitmix(key0 ^ 0x9E3779B97F4A7C15ull);
    x = splitmix(x ^ key1);
    x = splitmix(x ^ (key2 * 0xD1B54A32D192ED03ull));
    for (auto& s : s_) s = x = splitmix(x);
  }

  /// Next raw 64-bit value.
  std::uint64_t next() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [lo, hi] (inclusive).
  int uniformInt(int lo, int hi) {
    if (hi <= lo) return lo;
    return lo + static_cast<int>(next() % static_cast<std::uint64_t>(hi - lo + 1));
  }
  /// True with probability p.
  bool bernoulli(double p) { return uniform() < p; }
  /// Standard normal (Box-Muller, one value per call).
  double normal() {
    double u1 = uniform();
    if (u1 < 1e-300) u1 = 1e-300;
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(kTwoPi * uniform());
  }
  double normal(double mean, double sigma) { return mean + sigma * normal(); }

  static std::uint64_t splitmix(std::uint64_t x) {
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
  }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4];
};

}  // namespace pcl_vote3deep
