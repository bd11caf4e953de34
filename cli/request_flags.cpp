#include "cli/request_flags.h"

#include <fstream>
#include <sstream>

#include "api/problem.h"
#include "api/results_json.h"
#include "api/run_request_json.h"
#include "api/units.h"
#include "sim/environment.h"

namespace subfdc::cli {

namespace {

using sim::MeasuredVariable;

sim::FaultKind ParseFaultKind(const std::string& flag, const std::string& text) {
  if (const auto kind = sim::FaultKindFromName(text)) return *kind;
  flags::Reject(flag, text, "fault kind must be stern_plane_jam, rudder_jam or bow_plane_jam");
}

MeasuredVariable ParseVariable(const std::string& flag, const std::string& text) {
  if (const auto v = sim::MeasuredVariableFromKey(text)) return *v;
  flags::Reject(flag, text,
                "variable must be one of depth, pitch, depth_rate, pitch_rate, roll, yaw, "
                "roll_rate, yaw_rate");
}

// API unit of each measured variable -> SI: feet for depth, degrees for angles.
double ToSi(MeasuredVariable v, double value) {
  switch (v) {
    case MeasuredVariable::kDepth:
    case MeasuredVariable::kDepthRate:
      return value * sim::kFeetToMeters;
    default:
      return value * sim::kDegToRad;
  }
}

// KIND@TIME_S or KIND@TIME_S=ANGLE_DEG
sim::Fault ParseFault(const std::string& flag, const std::string& text) {
  const auto at = text.find('@');
  if (at == std::string::npos) flags::Reject(flag, text, "expected KIND@TIME_S[=ANGLE_DEG]");
  sim::Fault fault;
  fault.kind = ParseFaultKind(flag, text.substr(0, at));
  const std::string rest = text.substr(at + 1);
  const auto eq = rest.find('=');
  fault.time_s = flags::ParseNumber<double>(flag, rest.substr(0, eq));
  if (eq != std::string::npos) {
    fault.angle_rad = flags::ParseNumber<double>(flag, rest.substr(eq + 1)) * sim::kDegToRad;
  }
  return fault;
}

// VARIABLE:uniform|gaussian:AMPLITUDE[:STEP[:BIAS]] (in the variable's API unit)
sim::NoiseSpec ParseNoise(const std::string& flag, const std::string& text) {
  const auto parts = flags::SplitOn(text, ':');
  if (parts.size() < 3 || parts.size() > 5)
    flags::Reject(flag, text, "expected VARIABLE:DISTRIBUTION:AMPLITUDE[:STEP[:BIAS]]");
  sim::NoiseSpec spec;
  spec.variable = ParseVariable(flag, parts[0]);
  if (parts[1] == "uniform") {
    spec.distribution = sim::NoiseDistribution::kUniform;
  } else if (parts[1] == "gaussian") {
    spec.distribution = sim::NoiseDistribution::kGaussian;
  } else {
    flags::Reject(flag, text, "distribution must be uniform or gaussian");
  }
  spec.amplitude = ToSi(spec.variable, flags::ParseNumber<double>(flag, parts[2]));
  if (parts.size() > 3)
    spec.quantization = ToSi(spec.variable, flags::ParseNumber<double>(flag, parts[3]));
  if (parts.size() > 4)
    spec.bias_bound = ToSi(spec.variable, flags::ParseNumber<double>(flag, parts[4]));
  return spec;
}

experiment::GroupSpec ParseGroup(const std::string& flag, const std::string& text) {
  const auto eq = text.find('='), colon = text.find(':');
  if (eq == std::string::npos || colon == std::string::npos || colon < eq || eq == 0) {
    flags::Reject(flag, text, "expected NAME=CLASS:VARIABLE[,VARIABLE...]");
  }
  experiment::GroupSpec group{text.substr(0, eq), text.substr(eq + 1, colon - eq - 1), {}};
  for (const auto& v : flags::SplitOn(text.substr(colon + 1), ','))
    group.variables.push_back(ParseVariable(flag, v));
  return group;
}

experiment::RunRequest LoadRequest(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw flags::UsageError("--request " + path + ": cannot open file");
  std::stringstream text;
  text << in.rdbuf();
  const nlohmann::json doc = nlohmann::json::parse(text.str(), nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded()) throw flags::UsageError("--request " + path + ": not valid JSON");
  try {
    return api::ParseRunRequest(doc);
  } catch (const api::RequestError& e) {
    throw flags::UsageError("--request " + path + ": " + api::Describe(e.problems()));
  }
}

// VARIABLE=VALUE (in the variable's API unit) into the variable's entry of `target`, in SI.
void SetPerVariable(const std::string& flag, const std::string& text, sim::Measurement& target) {
  const auto eq = text.find('=');
  if (eq == std::string::npos) flags::Reject(flag, text, "expected VARIABLE=VALUE");
  const MeasuredVariable var = ParseVariable(flag, text.substr(0, eq));
  target(sim::Index(var)) = ToSi(var, flags::ParseNumber<double>(flag, text.substr(eq + 1)));
}

}  // namespace

bool ApplyRequestFlag(flags::FlagReader& r, experiment::RunRequest& request) {
  auto& s = request.scenario;
  auto& d = request.detector;
  const std::string& f = r.flag();
  if (f == "--request") {
    request = LoadRequest(r.Value());
  } else if (f == "--preset") {
    const std::string name = r.Value();
    if (name == "paper") {
      s = sim::PaperScenario();
    } else if (name == "realistic") {
      s = sim::RealisticScenario();
    } else {
      flags::Reject(f, name, "preset must be paper or realistic");
    }
  } else if (f == "--fault") {
    s.faults.push_back(ParseFault(f, r.Value()));
  } else if (f == "--no-faults") {
    r.NoValue();
    s.faults.clear();
  } else if (f == "--noise") {
    s.noise.push_back(ParseNoise(f, r.Value()));
  } else if (f == "--depth-noise-ft") {
    s.noise.push_back({MeasuredVariable::kDepth, sim::NoiseDistribution::kUniform,
                       flags::ParseNumber<double>(f, r.Value()) * sim::kFeetToMeters});
  } else if (f == "--seed") {
    s.noise_seed = flags::ParseNumber<std::uint64_t>(f, r.Value());
  } else if (f == "--coefficient-mismatch") {
    s.model_mismatch.coefficient_fraction = flags::ParseNumber<double>(f, r.Value());
  } else if (f == "--weight-offset") {
    s.model_mismatch.weight_offset_fraction = flags::ParseNumber<double>(f, r.Value());
  } else if (f == "--model-seed") {
    s.model_mismatch.seed = flags::ParseNumber<std::uint64_t>(f, r.Value());
  } else if (f == "--duration-s") {
    s.maneuver.duration_s = flags::ParseNumber<double>(f, r.Value());
  } else if (f == "--length-m") {
    s.vehicle_length_m = flags::ParseNumber<double>(f, r.Value());
  } else if (f == "--speed-kn") {
    s.maneuver.speed_m_s = flags::ParseNumber<double>(f, r.Value()) * sim::kKnotsToMetersPerSecond;
  } else if (f == "--n-obsv") {
    d.n_obsv = flags::ParseNumber<int>(f, r.Value());
  } else if (f == "--n-var") {
    d.components = detect::FixedComponents{flags::ParseNumber<int>(f, r.Value())};
  } else if (f == "--parallel-analysis") {
    r.NoValue();
    d.components = detect::ParallelAnalysis{};
  } else if (f == "--alpha") {
    d.alpha = flags::ParseNumber<double>(f, r.Value());
  } else if (f == "--group") {
    d.groups.push_back(ParseGroup(f, r.Value()));
  } else if (f == "--clear-groups") {
    r.NoValue();
    d.groups.clear();
  } else if (f == "--std-floor") {
    SetPerVariable(f, r.Value(), d.std_floor);
  } else if (f == "--resolution") {
    SetPerVariable(f, r.Value(), d.resolution);
  } else {
    return false;
  }
  return true;
}

namespace {

// A default as the help prints it: SI `value_si` in the wire unit (`factor` SI per unit).
std::string Shown(double value_si, double factor = 1.0) {
  return api::FormatNumber(api::ToWire(value_si, factor));
}

}  // namespace

std::string RequestFlagsUsage() {
  const experiment::RunRequest paper = experiment::PaperRunRequest();
  const sim::Scenario& s = paper.scenario;
  const experiment::DetectorSettings& d = paper.detector;
  const auto* fixed = std::get_if<detect::FixedComponents>(&d.components);
  std::string groups;
  for (const auto& g : d.groups) {
    groups += (groups.empty() ? "" : " and ") + g.name + "=" + g.fault_class + ":";
    for (std::size_t i = 0; i < g.variables.size(); ++i) {
      groups +=
          (i ? "," : "") + std::string(sim::kMeasuredVariableKeys[sim::Index(g.variables[i])]);
    }
  }
  return R"(Scenario (defaults: the paper's 12-knot maneuver, 200 -> 600 ft turning 120 deg to starboard):
  --request FILE.json              a run request document (the body of POST /v1/runs; every field
                                   optional, see `subfdc run --print-request`); later flags
                                   change it
  --preset paper|realistic         the scenario of a preset (GET /v1/scenarios/NAME;
                                   realistic: docs/sensor-models.md); later flags change it
  --fault KIND@TIME_S[=ANGLE_DEG]  jam a surface at TIME_S, at its current angle or ANGLE_DEG;
                                   KIND is stern_plane_jam, rudder_jam or bow_plane_jam (repeatable)
  --no-faults                      drop the faults given so far
  --depth-noise-ft A               uniform noise of +-A ft on depth (the paper's case: 0.224)
  --noise VAR:DIST:AMPLITUDE[:STEP[:BIAS]]
                                   the sensor of a measured variable (depth, pitch, depth_rate,
                                   pitch_rate, roll, yaw, roll_rate, yaw_rate): noise, DIST uniform
                                   (half-width) or gaussian (std); quantization STEP (0: none); a
                                   constant bias drawn once per run, uniform in +-BIAS; ft, ft/s,
                                   deg or deg/s (repeatable, once per variable)
  --seed N                         noise seed (default )" +
         std::to_string(s.noise_seed) + R"()
  --coefficient-mismatch P         the real vehicle's hydrodynamic derivatives each times (1 + e),
                                   e uniform in [-P, P], P in [0, 0.5] (default )" +
         Shown(s.model_mismatch.coefficient_fraction) + R"(; 0 is the basis model)
  --weight-offset F                the real vehicle's weight minus buoyancy plus F x weight,
                                   |F| <= 0.01 (default )" +
         Shown(s.model_mismatch.weight_offset_fraction) + R"(; F > 0 is heavy)
  --model-seed N                   seed of the mismatch draws (default: derived from --seed)
  --duration-s T                   run length (default )" +
         Shown(s.maneuver.duration_s) + R"()
  --length-m L                     vehicle length (default )" +
         Shown(s.vehicle_length_m) + R"(, see README "Vehicle length")
  --speed-kn U                     total speed (default )" +
         Shown(s.maneuver.speed_m_s, api::kKn) + R"()
Detector (defaults: the paper's n_var = )" +
         (fixed ? std::to_string(fixed->n_var) : std::string("by parallel analysis")) +
         ", n_obsv = " + std::to_string(d.n_obsv) + ", alpha = " + Shown(d.alpha) + ", groups\n" +
         groups + R"():
  --n-obsv N                       samples per block
  --n-var N | --parallel-analysis  retained components, fixed or by parallel analysis
  --alpha A                        significance of the F threshold, in (0, 1)
  --clear-groups                   drop the default groups (then give --group)
  --group NAME=CLASS:VAR[,VAR...]  a variable group and the fault class it indicates
  --std-floor VAR=VALUE            least standard deviation of VAR in a basis block (ft or deg)
  --resolution VAR=VALUE           measurement resolution of VAR (ft or deg, default 0): each basis
                                   block's covariance becomes Sigma + diag(r^2), so differences far
                                   below the resolution are not detected (repeatable; an extension,
                                   see detect/README.md)
)";
}

bool ApplyRecoveryFlag(flags::FlagReader& r, sim::RecoverySettings& recovery) {
  const std::string& f = r.flag();
  if (f == "--recovery") {
    r.NoValue();
    recovery.enabled = true;
  } else if (f == "--recovery-delay-s") {
    recovery.delay_s = flags::ParseNumber<double>(f, r.Value());
  } else if (f == "--recovery-speed-kn") {
    recovery.speed_after_m_s =
        flags::ParseNumber<double>(f, r.Value()) * sim::kKnotsToMetersPerSecond;
  } else if (f == "--recovery-ramp-kn-s") {
    recovery.ramp_m_s2 = flags::ParseNumber<double>(f, r.Value()) * sim::kKnotsToMetersPerSecond;
  } else {
    return false;
  }
  return true;
}

std::string RecoveryFlagsUsage() {
  const sim::RecoverySettings defaults;
  return R"(Recovery (off by default; docs/api.md, "Recovery"):
  --recovery                       on the detector's classification, switch the real vehicle's
                                   autopilot to the controller reconfigured for that class
  --recovery-delay-s T             the switch T s after the classification (default )" +
         Shown(defaults.delay_s) + R"()
  --recovery-speed-kn U            ramp the speed to U kn from the switch on ()" +
         Shown(sim::kMinRecoverySpeedMS, api::kKn) + " to " +
         Shown(sim::kMaxRecoverySpeedMS, api::kKn) + R"()
  --recovery-ramp-kn-s R           the ramp's rate in kn/s (default )" +
         Shown(defaults.ramp_m_s2, api::kKn) + ", at most " +
         Shown(sim::kMaxRecoveryRampMS2, api::kKn) + R"()
)";
}

}  // namespace subfdc::cli
