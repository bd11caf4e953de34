#pragma once
// Additive measurement noise on the eight measured variables (the paper's Section 3.C adds uniform
// noise of +-0.224 ft to depth, and the noisy value drives the controller). One value is drawn per
// variable with noise, per sample, in the order of MeasuredVariable, from one seeded stream.

#include <cstdint>
#include <vector>

#include "rng/xoshiro256.h"
#include "sim/measured_variables.h"

namespace subfdc::sim {

enum class NoiseDistribution { kUniform, kGaussian };

/// Noise on one variable: uniform on [-amplitude, +amplitude], or Gaussian with standard
/// deviation `amplitude`, in the variable's SI unit. Invariant: amplitude finite and >= 0.
struct NoiseSpec {
  MeasuredVariable variable = MeasuredVariable::kDepth;
  NoiseDistribution distribution = NoiseDistribution::kUniform;
  double amplitude = 0.0;
};

class MeasurementNoise {
 public:
  /// Throws std::invalid_argument for a negative or non-finite amplitude or a repeated variable.
  MeasurementNoise(std::vector<NoiseSpec> specs, std::uint64_t seed);

  bool empty() const { return specs_.empty(); }
  /// The noise to add at the next sample.
  Measurement Next();

  /// Hook (issue 6): the stream's position, so a vehicle loop can be snapshotted at a sample and
  /// resumed from it (sim/vehicle_loop.h). Restoring a stream replays the same draws from there.
  const rng::Xoshiro256StarStar& stream() const { return stream_; }
  void set_stream(const rng::Xoshiro256StarStar& stream) { stream_ = stream; }

 private:
  std::vector<NoiseSpec> specs_;
  rng::Xoshiro256StarStar stream_;
};

}  // namespace subfdc::sim
