#include "detect/random_matrix.h"

#include <cmath>
#include <numbers>

namespace subfdc::detect {
namespace {

std::uint64_t SplitMix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

std::uint64_t Rotl(std::uint64_t x, int k) {
  return (x << k) | (x >> (64 - k));
}

constexpr double kTwoToMinus53 = 1.0 / 9007199254740992.0;

}  // namespace

Xoshiro256StarStar::Xoshiro256StarStar(std::uint64_t seed) {
  std::uint64_t state = seed;
  for (auto& word : s_) word = SplitMix64(state);
}

std::uint64_t Xoshiro256StarStar::Next() {
  const std::uint64_t result = Rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = Rotl(s_[3], 45);
  return result;
}

double Xoshiro256StarStar::NextUniform() {
  return static_cast<double>(Next() >> 11) * kTwoToMinus53;
}

double StandardNormal(Xoshiro256StarStar& rng) {
  const double u1 = static_cast<double>((rng.Next() >> 11) + 1) * kTwoToMinus53;  // (0, 1]
  const double u2 = rng.NextUniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

Eigen::MatrixXd RandomNormalMatrix(Eigen::Index rows, Eigen::Index cols, Xoshiro256StarStar& rng) {
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < rows; ++i) {
    for (Eigen::Index j = 0; j < cols; ++j) m(i, j) = StandardNormal(rng);
  }
  return m;
}

}  // namespace subfdc::detect
