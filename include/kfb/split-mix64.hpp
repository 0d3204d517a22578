// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_SPLIT_MIX64_HPP_
#define KFB_SPLIT_MIX64_HPP_

#include <cmath>
#include <cstdint>

namespace kfb {

/// \brief SplitMix64 (Steele, Lea & Flood 2014): a tiny full-period generator fixed by its
/// definition, so a seed gives the same numbers on every platform and compiler — unlike the
/// standard distributions, whose algorithms the C++ standard leaves open.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}

  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }

  /// Uniform on [0, 1) with 53 random bits.
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }

  /// Standard normal by the Box–Muller transform (one of each pair; simple and exact).
  double normal() {
    const double u1 = 1.0 - uniform();  // (0, 1]: log stays finite
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * 3.14159265358979323846 * u2);
  }

 private:
  std::uint64_t state_;
};

}  // namespace kfb

#endif  // KFB_SPLIT_MIX64_HPP_
