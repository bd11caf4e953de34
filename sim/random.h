#pragma once
// A seeded random stream whose output is fixed by this code alone (xoshiro256** seeded through
// splitmix64, Blackman & Vigna 2018), so the same seed gives the same noise bit for bit on any
// machine and standard library; std:: distributions leave their algorithms to the implementation.

#include <cstdint>

namespace subfdc::sim {

class RandomStream {
 public:
  explicit RandomStream(std::uint64_t seed);

  std::uint64_t NextBits();
  /// Uniform on [0, 1) with 53 random bits.
  double NextUniform();
  /// Standard normal by the Box-Muller transform (both values of a pair are used).
  double NextGaussian();

 private:
  std::uint64_t s_[4];
  double spare_gaussian_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace subfdc::sim
