#include "sim/measurement_noise.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace subfdc::sim {

MeasurementNoise::MeasurementNoise(std::vector<NoiseSpec> specs, std::uint64_t seed)
    : specs_(std::move(specs)), stream_(seed) {
  std::array<bool, kMeasuredVariableCount> seen{};
  for (const auto& spec : specs_) {
    const int i = Index(spec.variable);
    if (i < 0 || i >= kMeasuredVariableCount) {
      throw std::invalid_argument("noise variable index " + std::to_string(i) + " is out of range");
    }
    if (!(spec.amplitude >= 0.0) || !std::isfinite(spec.amplitude)) {
      throw std::invalid_argument("noise amplitude on " + std::string(kMeasuredVariableKeys[i]) +
                                  " is " + std::to_string(spec.amplitude) +
                                  ": it must be finite and >= 0");
    }
    if (seen[i]) {
      throw std::invalid_argument("noise on " + std::string(kMeasuredVariableKeys[i]) +
                                  " is given more than once");
    }
    seen[i] = true;
  }
  std::sort(specs_.begin(), specs_.end(), [](const NoiseSpec& a, const NoiseSpec& b) {
    return Index(a.variable) < Index(b.variable);
  });
}

Measurement MeasurementNoise::Next() {
  Measurement noise = Measurement::Zero();
  for (const auto& spec : specs_) {
    const double draw = spec.distribution == NoiseDistribution::kUniform
                            ? 2.0 * stream_.NextUniform() - 1.0
                            : rng::StandardNormal(stream_);
    noise(Index(spec.variable)) = spec.amplitude * draw;
  }
  return noise;
}

}  // namespace subfdc::sim
