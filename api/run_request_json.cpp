#include "api/run_request_json.h"

#include <cmath>
#include <stdexcept>

#include "api/field_reader.h"
#include "api/field_routes.h"
#include "api/units.h"

namespace subfdc::api {

namespace {

using nlohmann::json;
using sim::MeasuredVariable;
using sim::Surface;

// Wire bounds. They mirror sim::Scenario::Validate and detect::DetectorConfig::Validate (which
// still run afterwards) and are the minimum/maximum of api/openapi.json's schemas.
const Bounds kLengthM{sim::kMinLengthM, sim::kMaxLengthM};
const Bounds kSurfaceDeg{0.0, 90.0, true};
const Bounds kTimeConstantS{0.0, 10.0};
const Bounds kRateLimitDegS{0.0, 5000.0};
const Bounds kK1{-1e-2, 1e-2}, kK2{-1e-4, 1e-4}, kK3{-1e-6, 1e-6};
const Bounds kSpeedKn{0.0, 40.0, true};
const Bounds kDurationS{0.0, sim::kMaxDurationS, true};
const Bounds kSampleTimeS{sim::kMinSampleTimeS, sim::kMaxSampleTimeS};
const Bounds kDepthFt{0.0, 3280.0};
const Bounds kWindowS{0.0, sim::kMaxDurationS};
const Bounds kHeadingDeg{-360.0, 360.0};
const Bounds kHeadingChangeDeg{-720.0, 720.0};
const Bounds kPositiveWeight{0.0, 1e6, true};
const Bounds kFaultAngleDeg{-90.0, 90.0};
const Bounds kAmplitude{0.0, 1e6};
const Bounds kCoefficientFraction{0.0, sim::kMaxCoefficientFraction};
const Bounds kWeightOffsetFraction{-sim::kMaxWeightOffsetFraction, sim::kMaxWeightOffsetFraction};
const Bounds kRelativeTolerance{1e-12, 1e-3};
const Bounds kAlphaBounds{0.0, 1.0, true, true};
const Bounds kStdFloorBounds{0.0, 1e6};
const Bounds kInitialStep{0.0, 1.0};
// In the order of sim::OdeIntegrator::Method.
constexpr const char* kIntegratorMethodNames[] = {"adams", "bdf", "rk23", "rk45", "rk3_fixed"};
const Bounds kMaxStep{0.0, 1.0};
const Bounds kRecoveryDelayS{0.0, sim::kMaxDurationS};
// sim::kMinRecoverySpeedMS, kMaxRecoverySpeedMS and kMaxRecoveryRampMS2 in knots.
const Bounds kRecoverySpeedKn{2.0, 24.0};
const Bounds kRecoveryRampKnS{0.0, 2.0, true};

// The fields of a noise variable, each followed on the wire by the variable's unit suffix.
constexpr const char* kSensorFields[] = {"amplitude", "quantization", "bias"};

constexpr const char* kSurfaceKeys[] = {"rudder_deg", "stern_plane_deg", "bow_plane_deg"};

std::string VariableField(int v, const char* prefix = "") {
  return std::string(prefix) + std::string(sim::kMeasuredVariableKeys[v]) + "_" +
         MeasuredVariableUnit(v).suffix;
}

// "amplitude" on pitch -> "amplitude_deg": a noise variable's field in the variable's wire unit.
std::string NoiseField(const char* field, int v) {
  return std::string(field) + "_" + MeasuredVariableUnit(v).suffix;
}

void ReadSurfaces(FieldReader& r, const Bounds& bounds, sim::SurfaceAngles* angles) {
  for (int s = 0; s < sim::kSurfaceCount; ++s)
    r.Number(kSurfaceKeys[s], kDeg, bounds, &(*angles)[s]);
}

void ReadMeasurement(FieldReader& r, const Bounds& bounds, sim::Measurement* m) {
  for (int v = 0; v < sim::kMeasuredVariableCount; ++v) {
    r.Number(VariableField(v), MeasuredVariableUnit(v).factor, bounds, &(*m)(v));
  }
}

void ReadVehicle(FieldReader r, sim::Scenario* s) {
  r.Number("length_m", kOne, kLengthM, &s->vehicle_length_m);
  {
    FieldReader limits = r.Object("limits");
    ReadSurfaces(limits, kSurfaceDeg, &s->surface_limits.max_deflection_rad);
  }
  {
    FieldReader actuator = r.Object("actuator");
    actuator.Number("time_constant_s", kOne, kTimeConstantS, &s->actuator_dynamics.time_constant_s);
    actuator.Number("rate_limit_deg_s", kDeg, kRateLimitDegS,
                    &s->actuator_dynamics.rate_limit_rad_s);
  }
  FieldReader buoyancy = r.Object("buoyancy");
  buoyancy.Number("k1_per_m", kOne, kK1, &s->buoyancy_k1_per_m);
  buoyancy.Number("k2_per_m2", kOne, kK2, &s->buoyancy_k2_per_m2);
  buoyancy.Number("k3_per_m3", kOne, kK3, &s->buoyancy_k3_per_m3);
}

void ReadManeuver(FieldReader r, sim::Scenario* s) {
  auto& m = s->maneuver;
  r.Number("speed_kn", kKn, kSpeedKn, &m.speed_m_s);
  r.Number("duration_s", kOne, kDurationS, &m.duration_s);
  r.Number("sample_time_s", kOne, kSampleTimeS, &s->sample_time_s);
  {
    FieldReader depth = r.Object("depth");
    // The wire gives the final depth, the bell transition holds the change: convert the change
    // in feet, so that 200 -> 600 ft gives exactly 400 ft of change in metres.
    double initial_ft = ToWire(m.depth_m.initial, kFt);
    double final_ft = ToWire(m.depth_m.initial + m.depth_m.change, kFt);
    const bool initial = depth.Number("initial_ft", kOne, kDepthFt, &initial_ft);
    const bool final = depth.Number("final_ft", kOne, kDepthFt, &final_ft);
    if (initial || final) {
      m.depth_m.initial = initial_ft * kFt;
      m.depth_m.change = (final_ft - initial_ft) * kFt;
    }
    depth.Number("start_s", kOne, kWindowS, &m.depth_m.start_s);
    depth.Number("end_s", kOne, kWindowS, &m.depth_m.end_s);
  }
  FieldReader heading = r.Object("heading");
  heading.Number("initial_deg", kDeg, kHeadingDeg, &m.heading_rad.initial);
  heading.Number("change_deg", kDeg, kHeadingChangeDeg, &m.heading_rad.change);
  heading.Number("start_s", kOne, kWindowS, &m.heading_rad.start_s);
  heading.Number("end_s", kOne, kWindowS, &m.heading_rad.end_s);
}

void ReadAutopilot(FieldReader r, sim::Scenario* s) {
  {
    FieldReader max_error = r.Object("max_error");
    ReadMeasurement(max_error, kPositiveWeight, &s->autopilot.max_error);
  }
  FieldReader max_deflection = r.Object("max_deflection");
  ReadSurfaces(max_deflection, kSurfaceDeg, &s->autopilot.max_deflection_rad);
}

void ReadFaults(FieldReader& r, sim::Scenario* s) {
  const json* faults = r.Array("faults", 0, sim::kMaxFaults);
  if (!faults) return;
  s->faults.clear();
  const std::string base = r.PointerTo("faults");
  for (std::size_t i = 0; i < faults->size(); ++i) {
    FieldReader f(&(*faults)[i], AppendPointer(base, i), r.problems());
    if (!f.present()) continue;
    sim::Fault fault;
    if (!f.Has("kind")) f.Problem(f.PointerTo("kind"), nullptr, "is required");
    if (const auto kind = f.Enum("kind", FaultKindNames())) {
      fault.kind = static_cast<sim::FaultKind>(*kind);
    }
    if (!f.Has("time_s")) f.Problem(f.PointerTo("time_s"), nullptr, "is required");
    f.Number("time_s", kOne, kWindowS, &fault.time_s);
    double angle_rad = 0.0;
    if (f.Number("angle_deg", kDeg, kFaultAngleDeg, &angle_rad)) fault.angle_rad = angle_rad;
    s->faults.push_back(fault);
  }
}

void ReadNoise(FieldReader r, sim::Scenario* s) {
  r.Unsigned("seed", kMaxSeed, &s->noise_seed);
  const json* variables = r.Array("variables", 0, sim::kMeasuredVariableCount);
  if (!variables) return;
  s->noise.clear();
  const std::string base = r.PointerTo("variables");
  for (std::size_t i = 0; i < variables->size(); ++i) {
    FieldReader v(&(*variables)[i], AppendPointer(base, i), r.problems());
    if (!v.present()) continue;
    sim::NoiseSpec spec;
    if (!v.Has("variable")) v.Problem(v.PointerTo("variable"), nullptr, "is required");
    const auto variable = v.Enum("variable", MeasuredVariableKeys());
    if (const auto d = v.Enum("distribution", {"uniform", "gaussian"})) {
      spec.distribution = static_cast<sim::NoiseDistribution>(*d);
    }
    if (!variable) {
      for (const char* field : kSensorFields) {
        for (const char* suffix : {"ft", "deg", "ft_s", "deg_s"}) {
          v.Get(std::string(field) + "_" + suffix);
        }
      }
      continue;
    }
    spec.variable = static_cast<MeasuredVariable>(*variable);
    const VariableUnit unit = MeasuredVariableUnit(*variable);
    const auto key = [&](const char* field) { return NoiseField(field, *variable); };
    if (!v.Has(key("amplitude")) && !v.Has(key("quantization")) && !v.Has(key("bias"))) {
      v.Problem(v.PointerTo(key("amplitude")), nullptr,
                "is required for variable " + std::string(sim::kMeasuredVariableKeys[*variable]) +
                    " unless " + key("quantization") + " or " + key("bias") + " is given");
    }
    v.Number(key("amplitude"), unit.factor, kAmplitude, &spec.amplitude);
    v.Number(key("quantization"), unit.factor, kAmplitude, &spec.quantization);
    v.Number(key("bias"), unit.factor, kAmplitude, &spec.bias_bound);
    for (const auto& earlier : s->noise) {
      if (earlier.variable == spec.variable) {
        v.Problem(v.PointerTo("variable"), v.Get("variable") ? *v.Get("variable") : json(),
                  "each variable may appear once");
      }
    }
    s->noise.push_back(spec);
  }
}

void ReadModelMismatch(FieldReader r, sim::Scenario* s) {
  auto& m = s->model_mismatch;
  r.Number("coefficient_fraction", kOne, kCoefficientFraction, &m.coefficient_fraction);
  r.Number("weight_offset_fraction", kOne, kWeightOffsetFraction, &m.weight_offset_fraction);
  std::uint64_t seed = 0;
  if (r.Unsigned("seed", kMaxSeed, &seed)) m.seed = seed;
}

void ReadIntegrator(FieldReader r, sim::Scenario* s) {
  if (const auto method = r.Enum(
          "method", {std::begin(kIntegratorMethodNames), std::end(kIntegratorMethodNames)})) {
    s->integrator.method = static_cast<sim::OdeIntegrator::Method>(*method);
  }
  r.Number("relative_tolerance", kOne, kRelativeTolerance, &s->integrator.relative_tolerance);
  r.Number("initial_step_s", kOne, kInitialStep, &s->integrator.initial_step_s);
  r.Number("max_step_s", kOne, kMaxStep, &s->integrator.max_step_s);
}

void ReadRecovery(FieldReader r, sim::Scenario* s) {
  auto& rec = s->recovery;
  r.Boolean("enabled", &rec.enabled);
  r.Number("delay_s", kOne, kRecoveryDelayS, &rec.delay_s);
  double speed_m_s = 0.0;
  if (r.Number("speed_kn_after", kKn, kRecoverySpeedKn, &speed_m_s)) {
    rec.speed_after_m_s = speed_m_s;
  }
  r.Number("ramp_kn_per_s", kKn, kRecoveryRampKnS, &rec.ramp_m_s2);
}

void ReadScenario(FieldReader r, sim::Scenario* s) {
  r.String("name", 1, kMaxNameLength, &s->name);
  ReadVehicle(r.Object("vehicle"), s);
  ReadManeuver(r.Object("maneuver"), s);
  ReadAutopilot(r.Object("autopilot"), s);
  ReadFaults(r, s);
  ReadNoise(r.Object("noise"), s);
  ReadModelMismatch(r.Object("model_mismatch"), s);
  ReadIntegrator(r.Object("integrator"), s);
  ReadRecovery(r.Object("recovery"), s);
}

void ReadGroups(FieldReader& r, experiment::DetectorSettings* d) {
  const json* groups = r.Array("groups", 1, kMaxGroups);
  if (!groups) return;
  d->groups.clear();
  const std::string base = r.PointerTo("groups");
  for (std::size_t i = 0; i < groups->size(); ++i) {
    FieldReader g(&(*groups)[i], AppendPointer(base, i), r.problems());
    if (!g.present()) continue;
    experiment::GroupSpec group;
    for (const char* key : {"name", "fault_class", "variables"}) {
      if (!g.Has(key)) g.Problem(g.PointerTo(key), nullptr, "is required");
    }
    g.String("name", 1, kMaxNameLength, &group.name);
    g.String("fault_class", 1, kMaxNameLength, &group.fault_class);
    if (const json* variables = g.Array("variables", 1, sim::kMeasuredVariableCount)) {
      for (std::size_t k = 0; k < variables->size(); ++k) {
        const auto pointer = AppendPointer(g.PointerTo("variables"), k);
        if (const auto v =
                ReadEnum((*variables)[k], pointer, MeasuredVariableKeys(), r.problems())) {
          const auto variable = static_cast<MeasuredVariable>(*v);
          for (const auto earlier : group.variables) {
            if (earlier == variable) g.Problem(pointer, (*variables)[k], "listed twice");
          }
          group.variables.push_back(variable);
        }
      }
    }
    for (const auto& earlier : d->groups) {
      if (!group.name.empty() && earlier.name == group.name) {
        g.Problem(g.PointerTo("name"), group.name, "duplicates another group's name");
      }
    }
    d->groups.push_back(std::move(group));
  }
}

void ReadDetector(FieldReader r, experiment::DetectorSettings* d) {
  r.Integer("n_obsv", 2, kMaxNObsv, &d->n_obsv);
  int n_var = 2;
  if (const auto* fixed = std::get_if<detect::FixedComponents>(&d->components)) {
    n_var = fixed->n_var;
  }
  d->components = ReadComponents(r, n_var, sim::kMeasuredVariableCount);
  r.Number("alpha", kOne, kAlphaBounds, &d->alpha);
  ReadGroups(r, d);
  FieldReader floor = r.Object("std_floor");
  ReadMeasurement(floor, kStdFloorBounds, &d->std_floor);
  FieldReader resolution = r.Object("resolution");
  ReadMeasurement(resolution, kStdFloorBounds, &d->resolution);
}

}  // namespace

const std::vector<std::string_view>& FaultKindNames() {
  static const std::vector<std::string_view> names = {
      sim::FaultKindName(sim::FaultKind::kSternPlaneJam),
      sim::FaultKindName(sim::FaultKind::kRudderJam),
      sim::FaultKindName(sim::FaultKind::kBowPlaneJam)};
  return names;
}

const std::vector<std::string_view>& MeasuredVariableKeys() {
  static const std::vector<std::string_view> keys(sim::kMeasuredVariableKeys.begin(),
                                                  sim::kMeasuredVariableKeys.end());
  return keys;
}

bool ValidateDomain(const experiment::RunRequest& request, const std::string& pointer,
                    std::vector<FieldProblem>* problems) {
  try {
    request.Validate();
    return true;
  } catch (const FieldError& e) {
    problems->push_back(ProblemOf(e, RunRequestRoutes(), pointer));
    return false;
  } catch (const std::invalid_argument& e) {
    // Validate names its field by FieldError; anything else still reaches the client, at the root.
    problems->push_back({pointer, nullptr, e.what()});
    return false;
  }
}

detect::ComponentSelection ReadComponents(FieldReader& r, int n_var, long long max_n_var) {
  if (r.Has("n_var") && r.Has("parallel_analysis")) {
    r.Problem(r.PointerTo("parallel_analysis"), nullptr,
              "give either n_var or parallel_analysis, not both");
  }
  r.Get("n_var");  // read (so not "unknown") even when parallel_analysis wins
  if (r.Has("parallel_analysis")) {
    FieldReader pa = r.Object("parallel_analysis");
    detect::ParallelAnalysis analysis;
    pa.Integer("matrices", 1, kMaxParallelAnalysisMatrices, &analysis.num_matrices);
    pa.Unsigned("seed", kMaxSeed, &analysis.seed);
    return analysis;
  }
  r.Integer("n_var", 1, max_n_var, &n_var);
  return detect::FixedComponents{n_var};
}

experiment::RunRequest ParseRunRequest(const json& doc, const std::string& pointer,
                                       std::vector<FieldProblem>* problems) {
  experiment::RunRequest request = experiment::PaperRunRequest();
  const std::size_t before = problems->size();
  {
    FieldReader root(&doc, pointer, problems);
    ReadScenario(root.Object("scenario"), &request.scenario);
    ReadDetector(root.Object("detector"), &request.detector);
  }
  if (problems->size() == before) ValidateDomain(request, pointer, problems);
  return request;
}

experiment::RunRequest ParseRunRequest(const json& doc) {
  std::vector<FieldProblem> problems;
  experiment::RunRequest request = ParseRunRequest(doc, "", &problems);
  if (!problems.empty()) throw RequestError(std::move(problems));
  return request;
}

namespace {

json SurfacesToJson(const sim::SurfaceAngles& angles) {
  json j = json::object();
  for (int s = 0; s < sim::kSurfaceCount; ++s) j[kSurfaceKeys[s]] = ToWire(angles[s], kDeg);
  return j;
}

json MeasurementToJson(const sim::Measurement& m) {
  json j = json::object();
  for (int v = 0; v < sim::kMeasuredVariableCount; ++v) {
    j[VariableField(v)] = ToWire(m(v), MeasuredVariableUnit(v).factor);
  }
  return j;
}

}  // namespace

json ScenarioToJson(const sim::Scenario& s) {
  const auto& m = s.maneuver;
  json faults = json::array();
  for (const auto& f : s.faults) {
    json fault = {{"kind", sim::FaultKindName(f.kind)}, {"time_s", f.time_s}};
    if (f.angle_rad) fault["angle_deg"] = ToWire(*f.angle_rad, kDeg);
    faults.push_back(std::move(fault));
  }
  json noise = json::array();
  for (const auto& n : s.noise) {
    const int v = sim::Index(n.variable);
    const VariableUnit unit = MeasuredVariableUnit(v);
    const auto key = [&](const char* field) { return NoiseField(field, v); };
    noise.push_back({{"variable", sim::kMeasuredVariableKeys[v]},
                     {"distribution",
                      n.distribution == sim::NoiseDistribution::kUniform ? "uniform" : "gaussian"},
                     {key("amplitude"), ToWire(n.amplitude, unit.factor)},
                     {key("quantization"), ToWire(n.quantization, unit.factor)},
                     {key("bias"), ToWire(n.bias_bound, unit.factor)}});
  }
  json mismatch = {{"coefficient_fraction", s.model_mismatch.coefficient_fraction},
                   {"weight_offset_fraction", s.model_mismatch.weight_offset_fraction}};
  if (s.model_mismatch.seed) mismatch["seed"] = *s.model_mismatch.seed;
  json j = {
      {"name", s.name},
      {"vehicle",
       {{"length_m", s.vehicle_length_m},
        {"limits", SurfacesToJson(s.surface_limits.max_deflection_rad)},
        {"actuator",
         {{"time_constant_s", s.actuator_dynamics.time_constant_s},
          {"rate_limit_deg_s", ToWire(s.actuator_dynamics.rate_limit_rad_s, kDeg)}}},
        {"buoyancy",
         {{"k1_per_m", s.buoyancy_k1_per_m},
          {"k2_per_m2", s.buoyancy_k2_per_m2},
          {"k3_per_m3", s.buoyancy_k3_per_m3}}}}},
      {"maneuver",
       {{"speed_kn", ToWire(m.speed_m_s, kKn)},
        {"duration_s", m.duration_s},
        {"sample_time_s", s.sample_time_s},
        {"depth",
         {{"initial_ft", ToWire(m.depth_m.initial, kFt)},
          {"final_ft", ToWire(m.depth_m.initial, kFt) + ToWire(m.depth_m.change, kFt)},
          {"start_s", m.depth_m.start_s},
          {"end_s", m.depth_m.end_s}}},
        {"heading",
         {{"initial_deg", ToWire(m.heading_rad.initial, kDeg)},
          {"change_deg", ToWire(m.heading_rad.change, kDeg)},
          {"start_s", m.heading_rad.start_s},
          {"end_s", m.heading_rad.end_s}}}}},
      {"autopilot",
       {{"max_error", MeasurementToJson(s.autopilot.max_error)},
        {"max_deflection", SurfacesToJson(s.autopilot.max_deflection_rad)}}},
      {"faults", faults},
      {"noise", {{"seed", s.noise_seed}, {"variables", noise}}},
      {"model_mismatch", mismatch},
      {"integrator",
       {{"method", kIntegratorMethodNames[static_cast<int>(s.integrator.method)]},
        {"relative_tolerance", s.integrator.relative_tolerance},
        {"initial_step_s", s.integrator.initial_step_s},
        {"max_step_s", s.integrator.max_step_s}}},
  };
  // Written only when it differs from the default, so that documents of runs without recovery
  // (GET /v1/scenarios/paper among them) stay as they were.
  const auto& rec = s.recovery;
  const sim::RecoverySettings none;
  if (rec.enabled || rec.delay_s != none.delay_s || rec.speed_after_m_s ||
      rec.ramp_m_s2 != none.ramp_m_s2) {
    json recovery = {{"enabled", rec.enabled},
                     {"delay_s", rec.delay_s},
                     {"ramp_kn_per_s", ToWire(rec.ramp_m_s2, kKn)}};
    if (rec.speed_after_m_s) recovery["speed_kn_after"] = ToWire(*rec.speed_after_m_s, kKn);
    j["recovery"] = std::move(recovery);
  }
  return j;
}

json DetectorToJson(const experiment::DetectorSettings& d) {
  json j = {{"n_obsv", d.n_obsv}};
  if (const auto* fixed = std::get_if<detect::FixedComponents>(&d.components)) {
    j["n_var"] = fixed->n_var;
  } else {
    const auto& pa = std::get<detect::ParallelAnalysis>(d.components);
    j["parallel_analysis"] = {{"matrices", pa.num_matrices}, {"seed", pa.seed}};
  }
  j["alpha"] = d.alpha;
  json groups = json::array();
  for (const auto& g : d.groups) {
    json variables = json::array();
    for (const auto v : g.variables) variables.push_back(sim::kMeasuredVariableKeys[sim::Index(v)]);
    groups.push_back({{"name", g.name}, {"fault_class", g.fault_class}, {"variables", variables}});
  }
  j["groups"] = groups;
  j["std_floor"] = MeasurementToJson(d.std_floor);
  j["resolution"] = MeasurementToJson(d.resolution);
  return j;
}

json ToJson(const experiment::RunRequest& request) {
  return {{"scenario", ScenarioToJson(request.scenario)},
          {"detector", DetectorToJson(request.detector)}};
}

}  // namespace subfdc::api
