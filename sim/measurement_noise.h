#pragma once
// The sensor model of the real vehicle's eight measured variables. The paper's Section 3.C adds
// uniform noise of +-0.224 ft to depth, and the noisy value drives the controller; beyond the
// paper, a channel may also carry a constant bias and quantization to a step:
//
//   measured_i = q_i round((true_i + noise_i + bias_i) / q_i)      (q_i = 0: no quantization)
//
// noise_i is drawn per sample, one value per variable with a spec, in the order of
// MeasuredVariable, from the stream seeded by the run's seed (one draw per spec and sample, even
// at amplitude 0, so a stream's position is its count of samples). bias_i is drawn once per run,
// uniformly on [-b_i, +b_i], from a separate stream derived from the same seed
// (rng::DeriveSeed, tag kSensorBiasStreamTag): adding biases leaves every noise draw as it was,
// and with no bias and no quantization the measurement is true + noise exactly as before.
// docs/sensor-models.md gives the levels of the "realistic" preset and their sources.

#include <cstdint>
#include <vector>

#include "rng/xoshiro256.h"
#include "sim/measured_variables.h"

namespace subfdc::sim {

enum class NoiseDistribution { kUniform, kGaussian };

/// The tag of the sensor-bias stream within a run's seed (rng::DeriveSeed).
inline constexpr std::uint64_t kSensorBiasStreamTag = 1;

/// The sensor of one variable, in the variable's SI unit. Noise: uniform on [-amplitude,
/// +amplitude], or Gaussian with standard deviation `amplitude`. `quantization`: the output step
/// q (0: none). `bias_bound`: half-width b of the uniform law of the run's constant bias (0: none).
/// Invariant: every field finite and >= 0.
struct NoiseSpec {
  MeasuredVariable variable = MeasuredVariable::kDepth;
  NoiseDistribution distribution = NoiseDistribution::kUniform;
  double amplitude = 0.0;
  double quantization = 0.0;
  double bias_bound = 0.0;

  bool operator==(const NoiseSpec&) const = default;
};

class MeasurementNoise {
 public:
  /// Draws the run's biases from DeriveSeed(seed, kSensorBiasStreamTag): the k-th uniform of that
  /// stream gives variable k's bias, whether or not the other variables have specs. Throws
  /// FieldError (path {k, member}, k the spec's index in `specs`) for a negative or non-finite
  /// amplitude, quantization or bias bound, or a repeated variable.
  MeasurementNoise(std::vector<NoiseSpec> specs, std::uint64_t seed);

  bool empty() const { return specs_.empty(); }
  /// What the sensors report for the true values `truth` at the next sample (formula above).
  Measurement Measure(const Measurement& truth);
  /// The run's constant biases, SI, zero on channels without a bias.
  const Measurement& biases() const { return biases_; }

  /// The stream's position, so a vehicle loop can be snapshotted at a sample and
  /// resumed from it (sim/vehicle_loop.h). Restoring a stream replays the same draws from there;
  /// the biases are constant, a function of the specs and the seed alone.
  const rng::Xoshiro256StarStar& stream() const { return stream_; }
  void set_stream(const rng::Xoshiro256StarStar& stream) { stream_ = stream; }

 private:
  std::vector<NoiseSpec> specs_;
  rng::Xoshiro256StarStar stream_;
  Measurement biases_ = Measurement::Zero();
};

}  // namespace subfdc::sim
