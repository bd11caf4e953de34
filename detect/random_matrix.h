#pragma once

#include <Eigen/Dense>
#include <cstdint>

namespace subfdc::detect {

/// xoshiro256** (Blackman & Vigna, 2018), seeded through splitmix64. Implemented here rather than
/// taken from <random> because the standard distributions' output is implementation-defined:
/// parallel analysis must give the same numbers for the same seed on every platform.
class Xoshiro256StarStar {
 public:
  explicit Xoshiro256StarStar(std::uint64_t seed);
  std::uint64_t Next();
  /// Uniform on [0, 1): the top 53 bits of Next() times 2^-53.
  double NextUniform();

 private:
  std::uint64_t s_[4];
};

/// One standard normal draw by the Box-Muller transform, from two consecutive uniforms u1 (mapped
/// to (0, 1] so that ln u1 is finite) and u2: sqrt(-2 ln u1) cos(2 pi u2). The sine partner is
/// discarded so that each draw consumes exactly two generator outputs.
double StandardNormal(Xoshiro256StarStar& rng);

/// A rows x cols matrix of independent standard normal draws, filled row by row.
Eigen::MatrixXd RandomNormalMatrix(Eigen::Index rows, Eigen::Index cols, Xoshiro256StarStar& rng);

}  // namespace subfdc::detect
