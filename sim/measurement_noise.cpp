#include "sim/measurement_noise.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "validation/field_error.h"

namespace subfdc::sim {

namespace {

// `spec` is the index of the NoiseSpec in the list given, `field` its member.
void RequireNonNegative(double value, const char* what, const char* field, std::size_t spec,
                        int variable) {
  if (!(value >= 0.0) || !std::isfinite(value)) {
    throw FieldError({spec, field}, "noise " + std::string(what) + " on " +
                                        std::string(kMeasuredVariableKeys[variable]) + " is " +
                                        std::to_string(value) + ": it must be finite and >= 0");
  }
}

}  // namespace

MeasurementNoise::MeasurementNoise(std::vector<NoiseSpec> specs, std::uint64_t seed)
    : specs_(std::move(specs)), stream_(seed) {
  std::array<bool, kMeasuredVariableCount> seen{};
  for (std::size_t k = 0; k < specs_.size(); ++k) {
    const NoiseSpec& spec = specs_[k];
    const int i = Index(spec.variable);
    if (i < 0 || i >= kMeasuredVariableCount) {
      throw FieldError({k, "variable"},
                       "noise variable index " + std::to_string(i) + " is out of range");
    }
    RequireNonNegative(spec.amplitude, "amplitude", "amplitude", k, i);
    RequireNonNegative(spec.quantization, "quantization", "quantization", k, i);
    RequireNonNegative(spec.bias_bound, "bias", "bias_bound", k, i);
    if (seen[i]) {
      throw FieldError({k, "variable"}, "noise on " + std::string(kMeasuredVariableKeys[i]) +
                                            " is given more than once");
    }
    seen[i] = true;
  }
  std::sort(specs_.begin(), specs_.end(), [](const NoiseSpec& a, const NoiseSpec& b) {
    return Index(a.variable) < Index(b.variable);
  });
  rng::Xoshiro256StarStar bias_stream(rng::DeriveSeed(seed, kSensorBiasStreamTag));
  Measurement unit_draws;
  for (int i = 0; i < kMeasuredVariableCount; ++i)
    unit_draws(i) = 2.0 * bias_stream.NextUniform() - 1.0;
  for (const auto& spec : specs_) {
    const int i = Index(spec.variable);
    biases_(i) = spec.bias_bound * unit_draws(i);
  }
}

Measurement MeasurementNoise::Measure(const Measurement& truth) {
  Measurement noise = Measurement::Zero();
  for (const auto& spec : specs_) {
    const double draw = spec.distribution == NoiseDistribution::kUniform
                            ? 2.0 * stream_.NextUniform() - 1.0
                            : rng::StandardNormal(stream_);
    noise(Index(spec.variable)) = spec.amplitude * draw;
  }
  // The sum first, as a whole vector: without biases and steps, exactly the paper-era arithmetic.
  Measurement measured = truth + noise;
  for (const auto& spec : specs_) {
    const int i = Index(spec.variable);
    if (spec.bias_bound > 0.0) measured(i) += biases_(i);
    if (spec.quantization > 0.0) {
      measured(i) = spec.quantization * std::round(measured(i) / spec.quantization);
    }
  }
  return measured;
}

}  // namespace subfdc::sim
