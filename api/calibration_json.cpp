#include "api/calibration_json.h"

#include <cfloat>
#include <cstdio>

#include "api/field_reader.h"
#include "api/field_routes.h"
#include "api/results_json.h"
#include "api/run_request_json.h"
#include "api/units.h"

namespace subfdc::api {

namespace {

using nlohmann::json;

constexpr const char* kModelFormat = "subfdc-calibration";
constexpr int kModelVersion = 2;
const Bounds kAnyNumber{-DBL_MAX, DBL_MAX};
const Bounds kProbability{0.0, 1.0, true, true};
const Bounds kLambda{0.0, 1.0, true};
const Bounds kReference{0.0, 100.0};
const Bounds kSearchS{0.0, 60.0};
const Bounds kSignatureStepS{0.0, 10.0, true};
const Bounds kAngleStepDeg{0.0, 10.0, true};
const Bounds kMarginBounds{0.0, 1000.0, true};
const Bounds kWaitS{0.0, 600.0};
const Bounds kEvaluationFaultTimeS{0.0, sim::kMaxDurationS};
const Bounds kWindowS{0.0, 1000.0};
constexpr const char* kSurfaceKeys[] = {"rudder", "stern_plane", "bow_plane"};
const std::vector<std::string_view> kResidualNames = {"closed_loop_twin", "command_following_twin"};
const std::vector<std::string_view> kWhiteningNames = {"static", "innovation"};
const std::vector<std::string_view> kChartNames = {"mewma", "mcusum", "window_t2"};
constexpr sim::FaultKind kKinds[] = {sim::FaultKind::kSternPlaneJam, sim::FaultKind::kRudderJam,
                                     sim::FaultKind::kBowPlaneJam};

std::string_view WhiteningName(detect::WhiteningForm form) {
  return form == detect::WhiteningForm::kStatic ? "static" : "innovation";
}

// A run request with only its scenario: the scenario reader and the domain's scenario rules,
// problems at /scenario/... of `doc`'s parent.
sim::Scenario ReadScenarioOf(const json& doc, const std::string& pointer,
                             std::vector<FieldProblem>* problems) {
  json request = json::object();
  if (const auto it = doc.find("scenario"); doc.is_object() && it != doc.end()) {
    request["scenario"] = *it;
  }
  sim::Scenario scenario = ParseRunRequest(request, pointer, problems).scenario;
  if (scenario.recovery.enabled) {
    // Calibrations and evaluations judge detection; they never reconfigure the autopilot.
    problems->push_back({pointer + "/scenario/recovery/enabled", true,
                         "calibrations and evaluations do not apply recovery"});
  }
  return scenario;
}

json ChartToJson(const detect::ChartSettings& chart) {
  json out = {{"kind", detect::ChartKindName(chart.kind)}};
  switch (chart.kind) {
    case detect::ChartKind::kMewma:
      out["lambda"] = chart.lambda;
      break;
    case detect::ChartKind::kMcusum:
      out["reference"] = chart.reference;
      break;
    case detect::ChartKind::kWindowT2:
      out["window"] = chart.window;
      break;
  }
  return out;
}

json MethodToJson(const experiment::ResidualMethod& m) {
  return {{"name", m.name},
          {"residual", experiment::ResidualSourceName(m.source)},
          {"whitening", WhiteningName(m.whitening)},
          {"remove_run_effects", m.remove_run_effects},
          {"chart", ChartToJson(m.chart)}};
}

void ReadChart(FieldReader r, detect::ChartSettings* chart) {
  if (!r.present()) {
    r.Problem(r.pointer(), nullptr, "is required");
    return;
  }
  if (const auto kind = r.Enum("kind", kChartNames)) {
    chart->kind = static_cast<detect::ChartKind>(*kind);
  } else if (!r.Has("kind")) {
    r.Problem(r.PointerTo("kind"), nullptr, "is required: " + OneOfRule(kChartNames));
  }
  // Only the field of the chart's kind: another one would be silently ignored.
  const char* own = chart->kind == detect::ChartKind::kMewma    ? "lambda"
                    : chart->kind == detect::ChartKind::kMcusum ? "reference"
                                                                : "window";
  for (const char* key : {"lambda", "reference", "window"}) {
    if (r.Has(key) && std::string(key) != own) {
      r.Problem(r.PointerTo(key), *r.Get(key),
                std::string("is not a setting of a ") +
                    std::string(detect::ChartKindName(chart->kind)) + " chart (its is " + own +
                    ")");
    }
  }
  r.Number("lambda", kOne, kLambda, &chart->lambda);
  r.Number("reference", kOne, kReference, &chart->reference);
  r.Integer("window", 1, 10000, &chart->window);
}

void ReadMethods(FieldReader& r, std::vector<experiment::ResidualMethod>* methods) {
  const json* list = r.Array("methods", 1, experiment::kMaxMethods);
  if (!list) return;
  methods->clear();
  for (std::size_t i = 0; i < list->size(); ++i) {
    FieldReader m(&(*list)[i], AppendPointer(r.PointerTo("methods"), i), r.problems());
    experiment::ResidualMethod method;
    if (!m.String("name", 1, kMaxNameLength, &method.name) && !m.Has("name")) {
      m.Problem(m.PointerTo("name"), nullptr, "is required");
    }
    if (const auto s = m.Enum("residual", kResidualNames)) {
      method.source = static_cast<experiment::ResidualSource>(*s);
    }
    if (const auto w = m.Enum("whitening", kWhiteningNames)) {
      method.whitening =
          *w == 0 ? detect::WhiteningForm::kStatic : detect::WhiteningForm::kInnovation;
    }
    m.Boolean("remove_run_effects", &method.remove_run_effects);
    ReadChart(m.Object("chart"), &method.chart);
    methods->push_back(std::move(method));
  }
}

void ReadSettings(FieldReader r, experiment::CalibrationSettings* s) {
  if (const json* list = r.Array("channels", 1, sim::kMeasuredVariableCount)) {
    s->channels.clear();
    for (std::size_t i = 0; i < list->size(); ++i) {
      const auto v = ReadEnum((*list)[i], AppendPointer(r.PointerTo("channels"), i),
                              MeasuredVariableKeys(), r.problems());
      if (v) s->channels.push_back(static_cast<sim::MeasuredVariable>(*v));
    }
  }
  r.Integer("segment_samples", 1, 10000, &s->segment_samples);
  r.Integer("run_effect_modes", 1, 64, &s->run_effect_modes);
  r.Unsigned("first_seed", kMaxSeed, &s->first_seed);
  r.Integer("model_runs", 10, experiment::kMaxCalibrationRuns, &s->model_runs);
  r.Integer("threshold_runs", 10, experiment::kMaxCalibrationRuns, &s->threshold_runs);
  r.Number("false_alarm_per_run", kOne, kProbability, &s->false_alarm_per_run);
  ReadMethods(r, &s->methods);
  FieldReader g = r.Object("signature");
  g.Number("search_s", kOne, kSearchS, &s->signature.search_s);
  g.Number("step_s", kOne, kSignatureStepS, &s->signature.step_s);
  g.Number("angle_step_deg", kDeg, kAngleStepDeg, &s->signature.angle_step_rad);
  g.Number("decision_margin", kOne, kMarginBounds, &s->signature.decision_margin);
  g.Number("max_wait_s", kOne, kWaitS, &s->signature.max_wait_s);
}

// Runs Validate (which throws FieldError naming the field) into a problem under `base`.
template <typename T>
void ValidateInto(const T& settings, const std::vector<FieldRoute>& routes, const std::string& base,
                  std::vector<FieldProblem>* problems) {
  try {
    settings.Validate();
  } catch (const FieldError& e) {
    problems->push_back(ProblemOf(e, routes, base));
  }
}

json Vector(const Eigen::VectorXd& v) {
  json out = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v(i));
  return out;
}

json Matrix(const Eigen::MatrixXd& m) {
  json out = json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) out.push_back(Vector(m.row(i).transpose()));
  return out;
}

// Reads an array of exactly `n` finite numbers at `pointer`.
Eigen::VectorXd ReadVector(const json* node, const std::string& pointer, int n,
                           std::vector<FieldProblem>* problems) {
  Eigen::VectorXd out = Eigen::VectorXd::Zero(n);
  if (!node || !node->is_array() || node->size() != static_cast<std::size_t>(n)) {
    problems->push_back({pointer, node ? ProblemValue(*node) : json(nullptr),
                         "must be an array of " + std::to_string(n) + " numbers"});
    return out;
  }
  for (int i = 0; i < n; ++i) {
    if (const auto v =
            ReadNumber((*node)[static_cast<std::size_t>(i)],
                       AppendPointer(pointer, static_cast<std::size_t>(i)), kAnyNumber, problems)) {
      out(i) = *v;
    }
  }
  return out;
}

// Reads `rows` arrays of `cols` finite numbers each at `pointer`.
Eigen::MatrixXd ReadMatrix(const json* node, const std::string& pointer, int rows, int cols,
                           std::vector<FieldProblem>* problems) {
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(rows, cols);
  if (!node || !node->is_array() || node->size() != static_cast<std::size_t>(rows)) {
    problems->push_back({pointer, node ? ProblemValue(*node) : json(nullptr),
                         "must be an array of " + std::to_string(rows) + " rows"});
    return out;
  }
  for (int i = 0; i < rows; ++i) {
    const std::size_t row = static_cast<std::size_t>(i);
    out.row(i) = ReadVector(&(*node)[row], AppendPointer(pointer, row), cols, problems).transpose();
    if (problems->size() > 20) break;  // one bad model, not thousands of lines about it
  }
  return out;
}

Eigen::MatrixXd ReadMatrix(const json* node, const std::string& pointer, int n,
                           std::vector<FieldProblem>* problems) {
  return ReadMatrix(node, pointer, n, n, problems);
}

const json* Field(const json& node, const char* key) {
  if (!node.is_object()) return nullptr;
  const auto it = node.find(key);
  return it == node.end() ? nullptr : &*it;
}

json WhiteningToJson(const detect::ResidualWhitening& w, experiment::ResidualSource source) {
  json segments = json::array();
  for (const auto& s : w.segments()) {
    segments.push_back({{"mean", Vector(s.mean)},
                        {"static_whitener", Matrix(s.static_whitener)},
                        {"intercept", Vector(s.intercept)},
                        {"transition", Matrix(s.transition)},
                        {"innovation_whitener", Matrix(s.innovation_whitener)}});
  }
  return {{"residual", experiment::ResidualSourceName(source)},
          {"segment_samples", w.segment_samples()},
          {"segments", segments}};
}

// A whitening model (as WhiteningToJson writes it) at `at`; nullopt after a problem.
std::optional<detect::ResidualWhitening> ReadWhitening(const json& w, const std::string& at, int m,
                                                       int segment_samples,
                                                       std::vector<FieldProblem>* problems) {
  const std::size_t before = problems->size();
  const json* segments = Field(w, "segments");
  if (!segments || !segments->is_array() || segments->empty()) {
    problems->push_back({at + "/segments", nullptr, "must be a non-empty array"});
    return std::nullopt;
  }
  std::vector<detect::ResidualWhitening::Segment> out;
  for (std::size_t j = 0; j < segments->size(); ++j) {
    const json& s = (*segments)[j];
    const std::string sp = AppendPointer(at + "/segments", j);
    detect::ResidualWhitening::Segment seg;
    seg.mean = ReadVector(Field(s, "mean"), sp + "/mean", m, problems);
    seg.static_whitener =
        ReadMatrix(Field(s, "static_whitener"), sp + "/static_whitener", m, problems);
    seg.intercept = ReadVector(Field(s, "intercept"), sp + "/intercept", m, problems);
    seg.transition = ReadMatrix(Field(s, "transition"), sp + "/transition", m, problems);
    seg.innovation_whitener =
        ReadMatrix(Field(s, "innovation_whitener"), sp + "/innovation_whitener", m, problems);
    out.push_back(std::move(seg));
    if (problems->size() > 20) break;  // one bad model, not thousands of lines about it
  }
  const json* samples = Field(w, "segment_samples");
  if (!samples || !samples->is_number_integer() || samples->get<long long>() != segment_samples) {
    problems->push_back(
        {at + "/segment_samples", samples ? ProblemValue(*samples) : json(nullptr),
         "must equal settings.segment_samples = " + std::to_string(segment_samples)});
  }
  if (problems->size() != before) return std::nullopt;
  return detect::ResidualWhitening(segment_samples, std::move(out));
}

json RunEffectsToJson(const detect::RunEffectModel& model,
                      const detect::ResidualWhitening& corrected,
                      experiment::ResidualSource source) {
  return {{"residual", experiment::ResidualSourceName(source)},
          {"segment_samples", model.segment_samples},
          {"mean", Matrix(model.mean)},
          {"scale", Matrix(model.scale)},
          {"directions", Matrix(model.directions)},
          {"variances", Vector(model.variances)},
          {"leftover", Vector(model.leftover)},
          {"corrected_whitening", WhiteningToJson(corrected, source)}};
}

// The run-effect model and corrected whitening of one residual at `at` (RunEffectsToJson).
void ReadRunEffects(const json& node, const std::string& at, int m, int segment_samples,
                    std::optional<detect::RunEffectModel>* model,
                    detect::ResidualWhitening* corrected, std::vector<FieldProblem>* problems) {
  const std::size_t before = problems->size();
  const json* variances = Field(node, "variances");
  const json* scale = Field(node, "scale");
  if (!variances || !variances->is_array() || variances->empty() || !scale || !scale->is_array() ||
      scale->empty()) {
    problems->push_back({at, nullptr, "must hold non-empty variances and scale arrays"});
    return;
  }
  const int r = static_cast<int>(variances->size());
  const int segments = static_cast<int>(scale->size());
  detect::RunEffectModel out;
  out.segment_samples = segment_samples;
  out.channels = m;
  out.mean = ReadMatrix(Field(node, "mean"), at + "/mean", segments, m, problems);
  out.scale = ReadMatrix(scale, at + "/scale", segments, m, problems);
  out.directions =
      ReadMatrix(Field(node, "directions"), at + "/directions", segments * m, r, problems);
  out.variances = ReadVector(variances, at + "/variances", r, problems);
  out.leftover = ReadVector(Field(node, "leftover"), at + "/leftover", segments * m, problems);
  const json* w = Field(node, "corrected_whitening");
  if (!w) {
    problems->push_back({at + "/corrected_whitening", nullptr, "is required"});
    return;
  }
  auto whitening = ReadWhitening(*w, at + "/corrected_whitening", m, segment_samples, problems);
  if (problems->size() != before || !whitening) return;
  try {
    out.Validate();
  } catch (const std::invalid_argument& e) {
    problems->push_back({at, nullptr, e.what()});
    return;
  }
  *model = std::move(out);
  *corrected = std::move(*whitening);
}

json DelayToJson(const experiment::DelaySummary& d) {
  return {{"count", d.count}, {"median_s", d.median_s}, {"p95_s", d.p95_s}, {"max_s", d.max_s}};
}

json OptionalSeconds(const std::optional<double>& t) {
  return t ? json(*t) : json(nullptr);
}

}  // namespace

json CalibrationSettingsToJson(const experiment::CalibrationSettings& s) {
  json channels = json::array();
  for (const auto c : s.channels) channels.push_back(sim::kMeasuredVariableKeys[sim::Index(c)]);
  json methods = json::array();
  for (const auto& m : s.methods) methods.push_back(MethodToJson(m));
  return {{"channels", channels},
          {"segment_samples", s.segment_samples},
          {"run_effect_modes", s.run_effect_modes},
          {"first_seed", s.first_seed},
          {"model_runs", s.model_runs},
          {"threshold_runs", s.threshold_runs},
          {"false_alarm_per_run", s.false_alarm_per_run},
          {"methods", methods},
          {"signature",
           {{"search_s", s.signature.search_s},
            {"step_s", s.signature.step_s},
            {"angle_step_deg", ToWire(s.signature.angle_step_rad, kDeg)},
            {"decision_margin", s.signature.decision_margin},
            {"max_wait_s", s.signature.max_wait_s}}}};
}

CalibrationRequest ParseCalibrationRequest(const json& doc, std::size_t max_runs) {
  std::vector<FieldProblem> problems;
  CalibrationRequest out;
  {
    FieldReader root(&doc, "", &problems);
    root.Get("scenario");  // read below, by the run request's reader
    ReadSettings(root.Object("calibration"), &out.settings);
  }
  out.scenario = ReadScenarioOf(doc, "", &problems);
  if (problems.empty()) {
    ValidateInto(out.settings, CalibrationSettingsRoutes(), "/calibration", &problems);
  }
  const std::size_t runs = static_cast<std::size_t>(out.settings.model_runs) +
                           static_cast<std::size_t>(out.settings.threshold_runs);
  if (problems.empty() && runs > max_runs) {
    problems.push_back({"/calibration/model_runs", out.settings.model_runs,
                        "model_runs + threshold_runs = " + std::to_string(runs) +
                            " must be at most " + std::to_string(max_runs) + " on this server"});
  }
  if (!problems.empty()) throw RequestError(std::move(problems));
  return out;
}

json CalibrationRequestToJson(const sim::Scenario& scenario,
                              const experiment::CalibrationSettings& settings) {
  return {{"scenario", ScenarioToJson(scenario)},
          {"calibration", CalibrationSettingsToJson(settings)}};
}

std::string ScenarioHash(const sim::Scenario& scenario) {
  sim::Scenario canonical = scenario;
  canonical.faults.clear();
  canonical.noise_seed = 0;
  const std::string text = ScenarioToJson(canonical).dump();
  std::uint64_t h = 14695981039346656037ULL;  // FNV-1a 64-bit offset basis and prime
  for (const unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return std::string("fnv1a64:") + hex;
}

json CalibrationSummaryToJson(const experiment::Calibration& c) {
  json methods = json::array();
  for (const auto& m : c.methods) {
    json item = MethodToJson(m.method);
    item["threshold"] = m.threshold;
    item["gumbel"] = {{"location", m.fit.location}, {"scale", m.fit.scale}};
    item["maxima_count"] = m.maxima.size();
    methods.push_back(std::move(item));
  }
  json angles = json::object();
  for (int s = 0; s < sim::kSurfaceCount; ++s) {
    angles[std::string(kSurfaceKeys[s]) + "_deg"] =
        c.noise_equivalent_angle_rad[static_cast<std::size_t>(s)] / kDeg;
  }
  return {{"scenario_hash", ScenarioHash(c.scenario)},
          {"runs", c.settings.model_runs + c.settings.threshold_runs},
          {"settings", CalibrationSettingsToJson(c.settings)},
          {"methods", methods},
          {"noise_equivalent_angle", angles}};
}

json CalibrationToModel(const experiment::Calibration& c) {
  json whitening = json::array();
  json run_effects = json::array();
  for (int r = 0; r < experiment::kResidualSourceCount; ++r) {
    const auto ri = static_cast<std::size_t>(r);
    const auto source = static_cast<experiment::ResidualSource>(r);
    whitening.push_back(WhiteningToJson(c.whitening[ri], source));
    run_effects.push_back(
        c.run_effects[ri] ? RunEffectsToJson(*c.run_effects[ri], c.corrected_whitening[ri], source)
                          : json(nullptr));
  }
  json methods = json::array();
  for (const auto& m : c.methods) {
    json item = MethodToJson(m.method);
    item["threshold"] = m.threshold;
    item["gumbel"] = {{"location", m.fit.location}, {"scale", m.fit.scale}};
    item["maxima"] = m.maxima;
    methods.push_back(std::move(item));
  }
  json angles = json::object();
  for (int s = 0; s < sim::kSurfaceCount; ++s) {
    angles[std::string(kSurfaceKeys[s]) + "_rad"] =
        c.noise_equivalent_angle_rad[static_cast<std::size_t>(s)];
  }
  return {{"format", kModelFormat},
          {"version", kModelVersion},
          {"scenario_hash", ScenarioHash(c.scenario)},
          {"scenario", ScenarioToJson(c.scenario)},
          {"settings", CalibrationSettingsToJson(c.settings)},
          {"whitening_units", "SI: m, rad, m/s, rad/s by channel"},
          {"whitening", whitening},
          {"run_effects", run_effects},
          {"methods", methods},
          {"noise_equivalent_angle_rad", angles}};
}

experiment::Calibration ModelToCalibration(const json& model) {
  std::vector<FieldProblem> problems;
  experiment::Calibration c;
  std::string hash;
  {
    FieldReader root(&model, "", &problems);
    std::string format;
    int version = 0;
    root.String("format", 1, 100, &format);
    if (format != kModelFormat) {
      root.Problem("/format", Field(model, "format") ? *Field(model, "format") : json(nullptr),
                   std::string("must be \"") + kModelFormat + "\"");
    }
    root.Integer("version", 0, 1000, &version);
    if (version != kModelVersion) {
      root.Problem("/version", version, "must be " + std::to_string(kModelVersion));
    }
    root.String("scenario_hash", 1, 100, &hash);
    root.Get("scenario");
    root.Get("whitening_units");
    ReadSettings(root.Object("settings"), &c.settings);
    root.Get("whitening");
    root.Get("run_effects");
    root.Get("methods");
    FieldReader angles = root.Object("noise_equivalent_angle_rad");
    for (int s = 0; s < sim::kSurfaceCount; ++s) {
      const std::string key = std::string(kSurfaceKeys[s]) + "_rad";
      if (!angles.Number(key, kOne, Bounds{0.0, DBL_MAX},
                         &c.noise_equivalent_angle_rad[static_cast<std::size_t>(s)]) &&
          !angles.Has(key)) {
        angles.Problem(angles.PointerTo(key), nullptr, "is required");
      }
    }
  }
  if (!problems.empty()) throw RequestError(std::move(problems));
  c.scenario = ReadScenarioOf(model, "", &problems);
  ValidateInto(c.settings, CalibrationSettingsRoutes(), "/settings", &problems);
  if (problems.empty() && ScenarioHash(c.scenario) != hash) {
    problems.push_back(
        {"/scenario_hash", hash,
         "must be the hash of the model's scenario (" + ScenarioHash(c.scenario) + ")"});
  }
  if (!problems.empty()) throw RequestError(std::move(problems));

  const int m = static_cast<int>(c.settings.channels.size());
  const json* whitening = Field(model, "whitening");
  if (!whitening || !whitening->is_array() ||
      whitening->size() != static_cast<std::size_t>(experiment::kResidualSourceCount)) {
    throw RequestError({{"/whitening", nullptr,
                         "must be an array of " + std::to_string(experiment::kResidualSourceCount) +
                             " whitening models, one per residual"}});
  }
  for (int r = 0; r < experiment::kResidualSourceCount; ++r) {
    const std::size_t ri = static_cast<std::size_t>(r);
    auto w = ReadWhitening((*whitening)[ri], AppendPointer("/whitening", ri), m,
                           c.settings.segment_samples, &problems);
    if (w) c.whitening[ri] = std::move(*w);
  }
  const json* run_effects = Field(model, "run_effects");
  if (!run_effects || !run_effects->is_array() ||
      run_effects->size() != static_cast<std::size_t>(experiment::kResidualSourceCount)) {
    problems.push_back({"/run_effects", nullptr,
                        "must be an array of " + std::to_string(experiment::kResidualSourceCount) +
                            " run-effect models or nulls, one per residual"});
  } else {
    for (std::size_t ri = 0; ri < run_effects->size(); ++ri) {
      const json& node = (*run_effects)[ri];
      if (node.is_null()) continue;
      ReadRunEffects(node, AppendPointer("/run_effects", ri), m, c.settings.segment_samples,
                     &c.run_effects[ri], &c.corrected_whitening[ri], &problems);
    }
  }
  for (const auto& method : c.settings.methods) {
    if (method.remove_run_effects && !c.run_effects[static_cast<std::size_t>(method.source)] &&
        problems.empty()) {
      problems.push_back({"/run_effects", nullptr,
                          "must hold the run-effect model of every residual whose method removes "
                          "run effects (" +
                              method.name + ")"});
    }
  }

  const json* methods = Field(model, "methods");
  if (!methods || !methods->is_array() || methods->size() != c.settings.methods.size()) {
    problems.push_back({"/methods", nullptr,
                        "must be an array of " + std::to_string(c.settings.methods.size()) +
                            " calibrated methods, one per settings.methods entry"});
  } else {
    for (std::size_t j = 0; j < methods->size(); ++j) {
      const json& item = (*methods)[j];
      const std::string at = AppendPointer("/methods", j);
      experiment::MethodCalibration mc;
      mc.method = c.settings.methods[j];
      if (item.value("name", json(nullptr)) != json(mc.method.name)) {
        problems.push_back({at + "/name", item.value("name", json(nullptr)),
                            "must be settings.methods[" + std::to_string(j) + "].name"});
      }
      if (const json* t = Field(item, "threshold")) {
        if (const auto v = ReadNumber(*t, at + "/threshold", kAnyNumber, &problems)) {
          mc.threshold = *v;
        }
      } else {
        problems.push_back({at + "/threshold", nullptr, "is required"});
      }
      const json* gumbel = Field(item, "gumbel");
      const json* location = gumbel ? Field(*gumbel, "location") : nullptr;
      const json* scale = gumbel ? Field(*gumbel, "scale") : nullptr;
      if (!location || !scale) {
        problems.push_back({at + "/gumbel", nullptr, "must be {location, scale}"});
      } else {
        if (auto v = ReadNumber(*location, at + "/gumbel/location", kAnyNumber, &problems))
          mc.fit.location = *v;
        if (auto v =
                ReadNumber(*scale, at + "/gumbel/scale", Bounds{0.0, DBL_MAX, true}, &problems))
          mc.fit.scale = *v;
      }
      const json* maxima = Field(item, "maxima");
      if (!maxima || !maxima->is_array()) {
        problems.push_back({at + "/maxima", nullptr, "must be an array of numbers"});
      } else {
        mc.maxima = std::vector<double>(maxima->size());
        const Eigen::VectorXd v =
            ReadVector(maxima, at + "/maxima", static_cast<int>(maxima->size()), &problems);
        for (std::size_t i = 0; i < mc.maxima.size(); ++i) {
          mc.maxima[i] = v(static_cast<Eigen::Index>(i));
        }
      }
      c.methods.push_back(std::move(mc));
    }
  }
  if (!problems.empty()) throw RequestError(std::move(problems));
  return c;
}

EvaluationRequest ParseEvaluationRequest(const json& doc, bool need_id, std::size_t max_runs) {
  std::vector<FieldProblem> problems;
  EvaluationRequest out;
  {
    FieldReader root(&doc, "", &problems);
    if (!root.String("calibration_id", 1, kMaxJobIdLength, &out.calibration_id) && need_id &&
        !root.Has("calibration_id")) {
      root.Problem("/calibration_id", nullptr, "is required: the id of a finished calibration");
    }
    FieldReader r = root.Object("evaluation");
    auto& s = out.settings;
    r.Unsigned("first_seed", kMaxSeed, &s.first_seed);
    r.Integer("seeds", 1, experiment::kMaxCalibrationRuns, &s.seeds);
    int fault_seeds = 0;
    if (r.Integer("fault_seeds", 0, experiment::kMaxCalibrationRuns, &fault_seeds)) {
      s.fault_seeds = fault_seeds;
    }
    if (const json* list = r.Array("kinds", 0, std::size(kKinds))) {
      s.kinds.clear();
      for (std::size_t i = 0; i < list->size(); ++i) {
        if (const auto k = ReadEnum((*list)[i], AppendPointer(r.PointerTo("kinds"), i),
                                    FaultKindNames(), &problems)) {
          s.kinds.push_back(kKinds[*k]);
        }
      }
    }
    r.Number("first_fault_s", kOne, kEvaluationFaultTimeS, &s.first_fault_s);
    r.Number("last_fault_s", kOne, kEvaluationFaultTimeS, &s.last_fault_s);
    r.Number("undetectable_window_s", kOne, kWindowS, &s.undetectable_window_s);
  }
  if (problems.empty()) {
    ValidateInto(out.settings, EvaluationSettingsRoutes(), "/evaluation", &problems);
  }
  const std::size_t runs =
      static_cast<std::size_t>(out.settings.seeds) +
      static_cast<std::size_t>(out.settings.FaultSeeds()) * out.settings.kinds.size();
  if (problems.empty() && runs > max_runs) {
    problems.push_back({"/evaluation/seeds", out.settings.seeds,
                        "seeds + fault_seeds x kinds = " + std::to_string(runs) +
                            " runs must be at most " + std::to_string(max_runs) +
                            " on this server"});
  }
  if (!problems.empty()) throw RequestError(std::move(problems));
  return out;
}

json EvaluationSettingsToJson(const experiment::EvaluationSettings& s) {
  json kinds = json::array();
  for (const auto k : s.kinds) kinds.push_back(sim::FaultKindName(k));
  return {{"first_seed", s.first_seed},
          {"seeds", s.seeds},
          {"fault_seeds", s.FaultSeeds()},
          {"kinds", kinds},
          {"first_fault_s", s.first_fault_s},
          {"last_fault_s", s.last_fault_s},
          {"undetectable_window_s", s.undetectable_window_s}};
}

json MethodSummariesToJson(const std::vector<experiment::MethodSummary>& summaries) {
  json out = json::array();
  for (const auto& m : summaries) {
    json kinds = json::array();
    for (const auto& k : m.kinds) {
      kinds.push_back({{"kind", sim::FaultKindName(k.kind)},
                       {"runs", k.runs},
                       {"detectable", k.detectable},
                       {"unseen", k.runs - k.detectable},
                       {"correct", k.correct},
                       {"misclassified", k.misclassified},
                       {"missed", k.missed},
                       {"premature", k.premature},
                       {"undetectable_detected", k.undetectable_detected},
                       {"correct_delay", DelayToJson(k.correct_delay)}});
    }
    out.push_back({{"name", m.name},
                   {"no_fault_runs", m.no_fault_runs},
                   {"false_alarms", m.false_alarms},
                   {"false_alarm_upper_bound_per_run", m.false_alarm_upper_bound},
                   {"detectable", m.detectable},
                   {"correct", m.correct},
                   {"correct_delay", DelayToJson(m.correct_delay)},
                   {"kinds", kinds}});
  }
  return out;
}

const std::vector<std::string>& EvaluationRunColumns() {
  static const std::vector<std::string> columns = {"seed",
                                                   "fault_kind",
                                                   "fault_time_s",
                                                   "undetectable",
                                                   "jam_angle_deg",
                                                   "healthy_departure_deg",
                                                   "signature_to_noise_closed_loop_twin",
                                                   "signature_to_noise_command_following_twin",
                                                   "method",
                                                   "alarm_time_s",
                                                   "detection_time_s",
                                                   "detected_class",
                                                   "outcome",
                                                   "delay_s",
                                                   "decided_by_margin",
                                                   "jam_time_estimate_s",
                                                   "jam_angle_estimate_deg"};
  return columns;
}

json EvaluationRunsToJson(const experiment::Evaluation& e) {
  json rows = json::array();
  for (const auto& run : e.runs) {
    for (std::size_t j = 0; j < run.verdicts.size(); ++j) {
      const auto& v = run.verdicts[j];
      const auto& r = v.record;
      const bool delayed =
          r.fault_time_s && r.detection_time_s && *r.detection_time_s >= *r.fault_time_s;
      rows.push_back(
          {{"seed", run.seed},
           {"fault_kind", run.kind ? json(sim::FaultKindName(*run.kind)) : json(nullptr)},
           {"fault_time_s", OptionalSeconds(run.fault_time_s)},
           {"undetectable", run.undetectable},
           {"jam_angle_deg", run.kind ? json(run.jam_angle_rad / kDeg) : json(nullptr)},
           {"healthy_departure_deg",
            run.kind ? json(run.healthy_departure_rad / kDeg) : json(nullptr)},
           {"signature_to_noise_closed_loop_twin",
            run.kind ? json(run.signature_snr[0]) : json(nullptr)},
           {"signature_to_noise_command_following_twin",
            run.kind ? json(run.signature_snr[1]) : json(nullptr)},
           {"method", j < e.method_names.size() ? e.method_names[j] : std::string()},
           {"alarm_time_s", OptionalSeconds(v.alarm_time_s)},
           {"detection_time_s", OptionalSeconds(r.detection_time_s)},
           {"detected_class", r.detected_class.empty() ? json(nullptr) : json(r.detected_class)},
           {"outcome", detect::ToString(r.outcome)},
           {"delay_s", delayed ? json(*r.detection_time_s - *r.fault_time_s) : json(nullptr)},
           {"decided_by_margin", v.diagnosis ? json(v.diagnosis->by_margin) : json(nullptr)},
           {"jam_time_estimate_s", v.diagnosis ? json(v.diagnosis->jam_time_s) : json(nullptr)},
           {"jam_angle_estimate_deg",
            v.diagnosis ? json(v.diagnosis->jam_angle_rad / kDeg) : json(nullptr)}});
    }
  }
  return rows;
}

std::string EvaluationRunsToCsv(const experiment::Evaluation& e) {
  const auto& columns = EvaluationRunColumns();
  std::string out;
  for (std::size_t i = 0; i < columns.size(); ++i) out += (i ? "," : "") + columns[i];
  out += "\n";
  for (const auto& row : EvaluationRunsToJson(e)) {
    for (std::size_t i = 0; i < columns.size(); ++i) {
      if (i) out += ",";
      const json& v = row.at(columns[i]);
      if (v.is_string()) {
        out += CsvField(v.get<std::string>());
      } else if (v.is_boolean()) {
        out += v.get<bool>() ? "true" : "false";
      } else if (v.is_number_float()) {
        out += FormatNumber(v.get<double>());
      } else if (v.is_number()) {
        out += v.dump();
      }
    }
    out += "\n";
  }
  return out;
}

std::vector<std::string> VerdictMethodNames(const experiment::Calibration& calibration) {
  std::vector<std::string> names;
  for (const auto& m : calibration.methods) names.push_back(m.method.name);
  names.push_back("paper");
  return names;
}

json VerdictsToJson(const std::vector<std::string>& names,
                    const std::vector<experiment::MethodVerdict>& verdicts) {
  json out = json::array();
  for (std::size_t j = 0; j < verdicts.size(); ++j) {
    const auto& v = verdicts[j];
    const auto& d = v.diagnosis;
    json margins = nullptr;
    if (d) {
      margins = json::object();
      for (const auto& c : d->classes) {
        margins[std::string(sim::FaultKindName(c.kind))] = d->log_likelihood - c.log_likelihood;
      }
      margins["no_fault"] = d->log_likelihood - d->no_fault_log_likelihood;
    }
    out.push_back(
        {{"method", j < names.size() ? names[j] : std::string()},
         {"alarm_time_s", OptionalSeconds(v.alarm_time_s)},
         {"detection_time_s", OptionalSeconds(v.record.detection_time_s)},
         {"detected_class",
          v.record.detected_class.empty() ? json(nullptr) : json(v.record.detected_class)},
         {"outcome", detect::ToString(v.record.outcome)},
         {"decided_by_margin", d ? json(d->by_margin) : json(nullptr)},
         {"jam_time_s", d ? json(d->jam_time_s) : json(nullptr)},
         {"jam_angle_deg", d ? json(d->jam_angle_rad / kDeg) : json(nullptr)},
         {"log_likelihood_margins", margins}});
  }
  return out;
}

std::optional<std::string> TakeCalibrationId(json& doc, const std::string& pointer,
                                             std::vector<FieldProblem>* problems) {
  if (!doc.is_object()) return std::nullopt;
  const auto detector = doc.find("detector");
  if (detector == doc.end() || !detector->is_object()) return std::nullopt;
  const auto it = detector->find("calibration_id");
  if (it == detector->end()) return std::nullopt;
  const auto id =
      ReadString(*it, pointer + "/detector/calibration_id", 1, kMaxJobIdLength, problems);
  detector->erase(it);
  return id;
}

}  // namespace subfdc::api
