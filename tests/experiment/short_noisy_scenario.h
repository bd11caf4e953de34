#pragma once
// The scenario the calibration and evaluation tests run: short, so that many runs stay cheap.

#include "sim/scenario.h"

namespace subfdc::experiment::testing_scenarios {

/// The paper's maneuver cut to `duration_s`, with the paper's depth noise.
inline sim::Scenario ShortNoisyScenario(double duration_s = 200.0) {
  sim::Scenario s = sim::PaperScenario();
  s.maneuver.duration_s = duration_s;
  s.noise = {{sim::MeasuredVariable::kDepth, sim::NoiseDistribution::kUniform, 0.224 * 0.3048}};
  return s;
}

}  // namespace subfdc::experiment::testing_scenarios
