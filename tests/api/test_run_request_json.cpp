// The run request document: paper round trip, unit conversions by hand, and bad input -> the
// pointer of the offending field.

#include <gtest/gtest.h>

#include <cmath>

#include "api/problem.h"
#include "api/run_request_json.h"
#include "api/units.h"

namespace subfdc::api {
namespace {

using nlohmann::json;

// The problems a document produces (empty when it parses).
std::vector<FieldProblem> ProblemsOf(const json& doc) {
  try {
    ParseRunRequest(doc);
  } catch (const RequestError& e) {
    return e.problems();
  }
  return {};
}

// The pointers of the problems of a document.
std::vector<std::string> PointersOf(const json& doc) {
  std::vector<std::string> pointers;
  for (const auto& p : ProblemsOf(doc)) pointers.push_back(p.pointer);
  return pointers;
}

json PaperWith(const std::string& pointer, const json& value) {
  json doc = ToJson(experiment::PaperRunRequest());
  doc[json::json_pointer(pointer)] = value;
  return doc;
}

void ExpectSameScenario(const sim::Scenario& a, const sim::Scenario& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.vehicle_length_m, b.vehicle_length_m);
  for (int s = 0; s < sim::kSurfaceCount; ++s) {
    EXPECT_EQ(a.surface_limits.max_deflection_rad[s], b.surface_limits.max_deflection_rad[s]);
    EXPECT_EQ(a.autopilot.max_deflection_rad[s], b.autopilot.max_deflection_rad[s]);
  }
  EXPECT_EQ(a.buoyancy_k1_per_m, b.buoyancy_k1_per_m);
  EXPECT_EQ(a.buoyancy_k2_per_m2, b.buoyancy_k2_per_m2);
  EXPECT_EQ(a.buoyancy_k3_per_m3, b.buoyancy_k3_per_m3);
  EXPECT_EQ(a.maneuver.speed_m_s, b.maneuver.speed_m_s);
  EXPECT_EQ(a.maneuver.duration_s, b.maneuver.duration_s);
  EXPECT_EQ(a.maneuver.depth_m.initial, b.maneuver.depth_m.initial);
  EXPECT_EQ(a.maneuver.depth_m.change, b.maneuver.depth_m.change);
  EXPECT_EQ(a.maneuver.depth_m.start_s, b.maneuver.depth_m.start_s);
  EXPECT_EQ(a.maneuver.depth_m.end_s, b.maneuver.depth_m.end_s);
  EXPECT_EQ(a.maneuver.heading_rad.initial, b.maneuver.heading_rad.initial);
  EXPECT_EQ(a.maneuver.heading_rad.change, b.maneuver.heading_rad.change);
  EXPECT_EQ(a.sample_time_s, b.sample_time_s);
  for (int v = 0; v < sim::kMeasuredVariableCount; ++v) {
    EXPECT_EQ(a.autopilot.max_error(v), b.autopilot.max_error(v)) << v;
  }
  EXPECT_EQ(a.faults.size(), b.faults.size());
  EXPECT_EQ(a.noise.size(), b.noise.size());
  EXPECT_EQ(a.noise_seed, b.noise_seed);
  EXPECT_EQ(a.integrator.method, b.integrator.method);
  EXPECT_EQ(a.integrator.relative_tolerance, b.integrator.relative_tolerance);
}

TEST(RunRequestJson, PaperDocumentRoundTripsBitForBit) {
  const auto paper = experiment::PaperRunRequest();
  const json doc = ToJson(paper);
  const auto parsed = ParseRunRequest(doc);
  ExpectSameScenario(parsed.scenario, paper.scenario);
  EXPECT_EQ(parsed.detector.n_obsv, paper.detector.n_obsv);
  EXPECT_EQ(parsed.detector.alpha, paper.detector.alpha);
  ASSERT_EQ(parsed.detector.groups.size(), 2u);
  EXPECT_EQ(parsed.detector.groups[0].name, "vertical");
  EXPECT_EQ(parsed.detector.groups[1].fault_class, "rudder_jam");
  EXPECT_EQ(ToJson(parsed), doc);
}

TEST(RunRequestJson, EmptyDocumentIsThePaperRun) {
  const auto parsed = ParseRunRequest(json::object());
  ExpectSameScenario(parsed.scenario, sim::PaperScenario());
}

// A request written with -0 is the request written with 0, bit for bit: requests that compare
// equal share recorded basis runs (sim/basis_record.h).
TEST(RunRequestJson, MinusZeroIsReadAsZero) {
  const auto parsed = ParseRunRequest(json::parse(
      R"({"scenario": {"maneuver": {"heading": {"initial_deg": -0.0}}, "faults": [{"kind": )"
      R"("rudder_jam", "time_s": -0.0}]}})"));
  EXPECT_EQ(parsed.scenario.maneuver.heading_rad.initial, 0.0);
  EXPECT_FALSE(std::signbit(parsed.scenario.maneuver.heading_rad.initial));
  ASSERT_EQ(parsed.scenario.faults.size(), 1u);
  EXPECT_FALSE(std::signbit(parsed.scenario.faults[0].time_s));
}

TEST(RunRequestJson, PaperDocumentSpellsOutTheDefaultsInWireUnits) {
  const json doc = ToJson(experiment::PaperRunRequest());
  // Section 3.A: 12 kn, 200 ft -> 600 ft, 120 deg starboard turn, 1000 s at 0.125 s.
  EXPECT_EQ(doc["scenario"]["maneuver"]["speed_kn"], 12.0);
  EXPECT_EQ(doc["scenario"]["maneuver"]["depth"]["initial_ft"], 200.0);
  EXPECT_EQ(doc["scenario"]["maneuver"]["depth"]["final_ft"], 600.0);
  EXPECT_EQ(doc["scenario"]["maneuver"]["heading"]["change_deg"], 120.0);
  EXPECT_EQ(doc["scenario"]["maneuver"]["duration_s"], 1000.0);
  EXPECT_EQ(doc["scenario"]["maneuver"]["sample_time_s"], 0.125);
  // The paper saturates at 35, 20 and 25 deg.
  EXPECT_EQ(doc["scenario"]["vehicle"]["limits"]["rudder_deg"], 35.0);
  EXPECT_EQ(doc["scenario"]["vehicle"]["limits"]["stern_plane_deg"], 20.0);
  EXPECT_EQ(doc["scenario"]["vehicle"]["limits"]["bow_plane_deg"], 25.0);
  EXPECT_EQ(doc["detector"]["n_obsv"], 17);
  EXPECT_EQ(doc["detector"]["n_var"], 2);
  EXPECT_EQ(doc["detector"]["alpha"], 0.05);
  EXPECT_EQ(doc["scenario"]["autopilot"]["max_error"]["pitch_deg"], 2.0);
  EXPECT_TRUE(doc["scenario"]["faults"].empty());
}

TEST(RunRequestJson, ConvertsWireUnitsToSiAgainstHandValues) {
  const json doc = {
      {"scenario",
       {{"maneuver",
         {{"speed_kn", 10.0},
          {"depth", {{"initial_ft", 100.0}, {"final_ft", 300.0}}},
          {"heading", {{"change_deg", 90.0}}}}},
        {"vehicle",
         {{"limits", {{"rudder_deg", 30.0}}}, {"actuator", {{"rate_limit_deg_s", 180.0}}}}},
        {"faults", {{{"kind", "rudder_jam"}, {"time_s", 250.0}, {"angle_deg", -5.0}}}},
        {"noise",
         {{"seed", 7},
          {"variables",
           {{{"variable", "depth"}, {"amplitude_ft", 0.224}},
            {{"variable", "yaw_rate"},
             {"distribution", "gaussian"},
             {"amplitude_deg_s", 0.5}}}}}}}},
      {"detector", {{"std_floor", {{"depth_ft", 1.0}, {"pitch_deg", 0.01}}}}}};
  const auto r = ParseRunRequest(doc);
  const auto& s = r.scenario;
  EXPECT_NEAR(s.maneuver.speed_m_s, 5.144444444444444, 1e-14);  // 10 * 1852 / 3600
  EXPECT_NEAR(s.maneuver.depth_m.initial, 30.48, 1e-14);
  EXPECT_NEAR(s.maneuver.depth_m.change, 60.96, 1e-13);
  EXPECT_NEAR(s.maneuver.heading_rad.change, 1.5707963267948966, 1e-15);
  EXPECT_NEAR(s.surface_limits.max_deflection_rad[0], 0.5235987755982988, 1e-15);
  EXPECT_NEAR(s.actuator_dynamics.rate_limit_rad_s, 3.141592653589793, 1e-15);
  ASSERT_EQ(s.faults.size(), 1u);
  EXPECT_EQ(s.faults[0].kind, sim::FaultKind::kRudderJam);
  EXPECT_EQ(s.faults[0].time_s, 250.0);
  EXPECT_NEAR(*s.faults[0].angle_rad, -0.08726646259971647, 1e-16);
  ASSERT_EQ(s.noise.size(), 2u);
  EXPECT_NEAR(s.noise[0].amplitude, 0.0682752, 1e-16);  // 0.224 ft
  EXPECT_EQ(s.noise[1].variable, sim::MeasuredVariable::kYawRate);
  EXPECT_EQ(s.noise[1].distribution, sim::NoiseDistribution::kGaussian);
  EXPECT_NEAR(s.noise[1].amplitude, 0.008726646259971648, 1e-17);
  EXPECT_EQ(s.noise_seed, 7u);
  EXPECT_NEAR(r.detector.std_floor(0), 0.3048, 1e-16);
  EXPECT_NEAR(r.detector.std_floor(1), 1.7453292519943295e-4, 1e-19);
  // And back: the wire values as written.
  const json back = ToJson(r);
  EXPECT_EQ(back["scenario"]["maneuver"]["speed_kn"], 10.0);
  EXPECT_EQ(back["scenario"]["maneuver"]["depth"]["final_ft"], 300.0);
  EXPECT_EQ(back["scenario"]["faults"][0]["angle_deg"], -5.0);
  EXPECT_EQ(back["scenario"]["noise"]["variables"][0]["amplitude_ft"], 0.224);
  EXPECT_EQ(back["scenario"]["noise"]["variables"][1]["amplitude_deg_s"], 0.5);
}

TEST(RunRequestJson, RecoveryInWireUnitsRoundTripsAndIsAbsentByDefault) {
  EXPECT_FALSE(ToJson(experiment::PaperRunRequest())["scenario"].contains("recovery"));
  const json doc = {{"scenario",
                     {{"recovery",
                       {{"enabled", true},
                        {"delay_s", 10.0},
                        {"speed_kn_after", 6.0},
                        {"ramp_kn_per_s", 0.5}}}}}};
  const auto request = ParseRunRequest(doc);
  const auto& r = request.scenario.recovery;
  EXPECT_TRUE(r.enabled);
  EXPECT_EQ(r.delay_s, 10.0);
  ASSERT_TRUE(r.speed_after_m_s);
  EXPECT_DOUBLE_EQ(*r.speed_after_m_s, 6.0 * 1852.0 / 3600.0);
  EXPECT_DOUBLE_EQ(r.ramp_m_s2, 0.5 * 1852.0 / 3600.0);
  const json back = ToJson(request)["scenario"]["recovery"];
  EXPECT_EQ(back, doc["scenario"]["recovery"]);
}

TEST(RunRequestJson, SensorQuantizationAndBiasInTheVariablesUnit) {
  const json doc = {{"scenario",
                     {{"noise",
                       {{"variables",
                         {{{"variable", "depth"}, {"quantization_ft", 0.5}},
                          {{"variable", "pitch"},
                           {"amplitude_deg", 0.01},
                           {"quantization_deg", 0.001},
                           {"bias_deg", 0.02}}}}}}}}};
  const auto r = ParseRunRequest(doc);
  ASSERT_EQ(r.scenario.noise.size(), 2u);
  EXPECT_EQ(r.scenario.noise[0].amplitude, 0.0);  // absent: no noise, only the step
  EXPECT_EQ(r.scenario.noise[0].quantization, 0.5 * kFt);
  EXPECT_EQ(r.scenario.noise[0].bias_bound, 0.0);
  EXPECT_NEAR(r.scenario.noise[1].quantization, 1.7453292519943296e-5, 1e-20);
  EXPECT_NEAR(r.scenario.noise[1].bias_bound, 3.490658503988659e-4, 1e-19);
  const json back = ToJson(r)["scenario"]["noise"]["variables"];
  EXPECT_EQ(back[0]["quantization_ft"], 0.5);
  EXPECT_EQ(back[0]["bias_ft"], 0.0);
  EXPECT_EQ(back[1]["quantization_deg"], 0.001);
  EXPECT_EQ(back[1]["bias_deg"], 0.02);
  EXPECT_EQ(ParseRunRequest(ToJson(r)).scenario.noise, r.scenario.noise);
}

TEST(RunRequestJson, ParallelAnalysisReplacesNVar) {
  const auto r =
      ParseRunRequest(json{{"detector", {{"parallel_analysis", {{"matrices", 30}, {"seed", 3}}}}}});
  const auto* pa = std::get_if<detect::ParallelAnalysis>(&r.detector.components);
  ASSERT_NE(pa, nullptr);
  EXPECT_EQ(pa->num_matrices, 30);
  EXPECT_EQ(pa->seed, 3u);
  EXPECT_EQ(ToJson(r)["detector"]["parallel_analysis"]["matrices"], 30);
  EXPECT_FALSE(ToJson(r)["detector"].contains("n_var"));
}

struct BadCase {
  const char* name;
  json doc;
  const char* pointer;
};

class BadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadInput, NamesTheOffendingField) {
  const auto& c = GetParam();
  const auto problems = ProblemsOf(c.doc);
  ASSERT_FALSE(problems.empty()) << c.name;
  bool found = false;
  for (const auto& p : problems) {
    EXPECT_FALSE(p.rule.empty());
    found = found || p.pointer == c.pointer;
  }
  EXPECT_TRUE(found) << c.name << ": expected " << c.pointer << ", got " << Describe(problems);
}

const double kInf = std::numeric_limits<double>::infinity();
const double kNaN = std::numeric_limits<double>::quiet_NaN();

INSTANTIATE_TEST_SUITE_P(
    Cases, BadInput,
    ::testing::Values(
        BadCase{"root_not_object", json::array(), ""},
        BadCase{"scenario_not_object", json{{"scenario", 3}}, "/scenario"},
        BadCase{"wrong_type", PaperWith("/scenario/maneuver/speed_kn", "fast"),
                "/scenario/maneuver/speed_kn"},
        BadCase{"bool_is_not_number", PaperWith("/scenario/vehicle/length_m", true),
                "/scenario/vehicle/length_m"},
        BadCase{"infinity", PaperWith("/scenario/maneuver/duration_s", kInf),
                "/scenario/maneuver/duration_s"},
        BadCase{"nan", PaperWith("/detector/alpha", kNaN), "/detector/alpha"},
        BadCase{"negative_duration", PaperWith("/scenario/maneuver/duration_s", -5.0),
                "/scenario/maneuver/duration_s"},
        BadCase{"huge_duration", PaperWith("/scenario/maneuver/duration_s", 1e9),
                "/scenario/maneuver/duration_s"},
        BadCase{"zero_speed", PaperWith("/scenario/maneuver/speed_kn", 0.0),
                "/scenario/maneuver/speed_kn"},
        BadCase{"unknown_field", PaperWith("/scenario/maneuver/depth/initial_m", 60.0),
                "/scenario/maneuver/depth/initial_m"},
        BadCase{"recovery_enabled_not_boolean", PaperWith("/scenario/recovery/enabled", 1),
                "/scenario/recovery/enabled"},
        BadCase{"recovery_negative_delay", PaperWith("/scenario/recovery/delay_s", -1.0),
                "/scenario/recovery/delay_s"},
        BadCase{"recovery_speed_too_high", PaperWith("/scenario/recovery/speed_kn_after", 30.0),
                "/scenario/recovery/speed_kn_after"},
        BadCase{"recovery_zero_ramp", PaperWith("/scenario/recovery/ramp_kn_per_s", 0.0),
                "/scenario/recovery/ramp_kn_per_s"},
        BadCase{"recovery_unknown_field", PaperWith("/scenario/recovery/speed_after_kn", 6.0),
                "/scenario/recovery/speed_after_kn"},
        BadCase{"unknown_fault_kind",
                PaperWith("/scenario/faults",
                          json::array({{{"kind", "periscope_jam"}, {"time_s", 250}}})),
                "/scenario/faults/0/kind"},
        BadCase{"fault_missing_time",
                PaperWith("/scenario/faults", json::array({{{"kind", "rudder_jam"}}})),
                "/scenario/faults/0/time_s"},
        BadCase{"fault_after_end",
                PaperWith("/scenario/faults",
                          json::array({{{"kind", "rudder_jam"}, {"time_s", 5000}}})),
                "/scenario/faults/0/time_s"},
        BadCase{"fault_angle_beyond_limit",
                PaperWith("/scenario/faults", json::array({{{"kind", "stern_plane_jam"},
                                                            {"time_s", 250},
                                                            {"angle_deg", 30}}})),
                "/scenario/faults/0/angle_deg"},
        BadCase{
            "same_surface_twice",
            PaperWith("/scenario/faults", json::array({{{"kind", "rudder_jam"}, {"time_s", 250}},
                                                       {{"kind", "rudder_jam"}, {"time_s", 300}}})),
            "/scenario/faults/1/kind"},
        BadCase{"too_many_faults",
                PaperWith("/scenario/faults",
                          json(std::vector<json>(17, {{"kind", "rudder_jam"}, {"time_s", 1}}))),
                "/scenario/faults"},
        BadCase{"n_obsv_not_above_n_var", PaperWith("/detector/n_obsv", 2), "/detector/n_obsv"},
        BadCase{"n_obsv_fraction", PaperWith("/detector/n_obsv", 17.5), "/detector/n_obsv"},
        BadCase{"n_var_zero", PaperWith("/detector/n_var", 0), "/detector/n_var"},
        BadCase{"alpha_one", PaperWith("/detector/alpha", 1.0), "/detector/alpha"},
        BadCase{"both_component_rules",
                PaperWith("/detector/parallel_analysis", json{{"matrices", 5}}),
                "/detector/parallel_analysis"},
        BadCase{"unknown_group_variable", PaperWith("/detector/groups/0/variables/0", "surge"),
                "/detector/groups/0/variables/0"},
        BadCase{"group_missing_name",
                PaperWith("/detector/groups",
                          json::array({{{"fault_class", "x"}, {"variables", {"depth"}}}})),
                "/detector/groups/0/name"},
        BadCase{"duplicate_group_name", PaperWith("/detector/groups/1/name", "vertical"),
                "/detector/groups/1/name"},
        BadCase{"noise_amplitude_unit_mismatch",
                PaperWith("/scenario/noise/variables",
                          json::array({{{"variable", "depth"}, {"amplitude_deg", 1}}})),
                "/scenario/noise/variables/0/amplitude_ft"},
        BadCase{"negative_noise",
                PaperWith("/scenario/noise/variables",
                          json::array({{{"variable", "pitch"}, {"amplitude_deg", -1}}})),
                "/scenario/noise/variables/0/amplitude_deg"},
        BadCase{"noise_without_amplitude_step_or_bias",
                PaperWith("/scenario/noise/variables", json::array({{{"variable", "yaw"}}})),
                "/scenario/noise/variables/0/amplitude_deg"},
        BadCase{"negative_quantization",
                PaperWith("/scenario/noise/variables",
                          json::array({{{"variable", "depth_rate"}, {"quantization_ft_s", -0.1}}})),
                "/scenario/noise/variables/0/quantization_ft_s"},
        BadCase{"bias_unit_mismatch",
                PaperWith("/scenario/noise/variables", json::array({{{"variable", "roll_rate"},
                                                                     {"amplitude_deg_s", 0.1},
                                                                     {"bias_ft", 1}}})),
                "/scenario/noise/variables/0/bias_ft"},
        BadCase{"repeated_noise_variable",
                PaperWith("/scenario/noise/variables",
                          json::array({{{"variable", "pitch"}, {"amplitude_deg", 1}},
                                       {{"variable", "pitch"}, {"amplitude_deg", 2}}})),
                "/scenario/noise/variables/1/variable"},
        BadCase{"seed_negative", PaperWith("/scenario/noise/seed", -1), "/scenario/noise/seed"},
        BadCase{"dive_too_steep", PaperWith("/scenario/maneuver/depth/end_s", 20.0),
                "/scenario/maneuver/depth"},
        BadCase{"window_reversed", PaperWith("/scenario/maneuver/heading/start_s", 600.0),
                "/scenario/maneuver/heading"},
        BadCase{"integrator_method", PaperWith("/scenario/integrator/method", "euler"),
                "/scenario/integrator/method"},
        BadCase{"name_too_long", PaperWith("/scenario/name", std::string(500, 'x')),
                "/scenario/name"},
        BadCase{"slash_in_unknown_key", json{{"scenario", {{"a/b~c", 1}}}}, "/scenario/a~1b~0c"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(RunRequestJson, CollectsEveryProblemAtOnce) {
  json doc = PaperWith("/scenario/maneuver/speed_kn", -1.0);
  doc["detector"]["alpha"] = 2.0;
  doc["scenario"]["bogus"] = 1;
  EXPECT_EQ(PointersOf(doc).size(), 3u) << Describe(ProblemsOf(doc));
}

TEST(RunRequestJson, ProblemKeepsTheValueAndTheRule) {
  const auto problems = ProblemsOf(PaperWith("/scenario/vehicle/length_m", 0.5));
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].value, 0.5);
  EXPECT_NE(problems[0].rule.find("[1, 200]"), std::string::npos) << problems[0].rule;
}

TEST(ProblemJson, IsAnRfc9457Document) {
  const json p =
      ProblemJson(422, "Unprocessable", "bad", {{"/a~1b", 3, "must be < 2"}}, "/v1/runs");
  EXPECT_EQ(p["status"], 422);
  EXPECT_EQ(p["type"], "about:blank");
  EXPECT_EQ(p["instance"], "/v1/runs");
  EXPECT_EQ(p["errors"][0]["pointer"], "/a~1b");
  EXPECT_EQ(p["errors"][0]["value"], 3);
  EXPECT_EQ(p["errors"][0]["rule"], "must be < 2");
  EXPECT_EQ(AppendPointer("/x", "a/b~"), "/x/a~1b~0");
}

}  // namespace
}  // namespace subfdc::api

namespace subfdc::api {
namespace {

TEST(Units, ToWireGivesTheShortestExactDecimal) {
  EXPECT_EQ(ToWire(200.0 * kFt, kFt), 200.0);
  EXPECT_EQ(ToWire(12.0 * kKn, kKn), 12.0);
  EXPECT_EQ(ToWire(35.0 * kDeg, kDeg), 35.0);
  EXPECT_EQ(ToWire(1.0, kFt) * kFt, 1.0);  // no decimal is exact; a neighbour double is
  EXPECT_NEAR(ToWire(1.0, kFt), 3.280839895013123, 1e-15);
  EXPECT_EQ(ToWire(0.125, kOne), 0.125);
}

TEST(RunRequestJson, PostingThePaperDocumentBackReproducesThePaperRun) {
  // Shortened to 60 s (both sides) to keep the test quick; the fault makes the runs diverge.
  auto paper = experiment::PaperRunRequest();
  paper.scenario.maneuver.duration_s = 60.0;
  paper.scenario.faults = {{sim::FaultKind::kSternPlaneJam, 30.0, std::nullopt}};
  const auto parsed = ParseRunRequest(ToJson(paper));
  experiment::RunOptions options;
  options.keep_samples = false;
  const auto a = experiment::RunExperiment(paper, options);
  const auto b = experiment::RunExperiment(parsed, options);
  ASSERT_EQ(a.blocks.size(), b.blocks.size());
  ASSERT_FALSE(a.blocks.empty());
  for (std::size_t i = 0; i < a.blocks.size(); ++i) {
    for (std::size_t g = 0; g < a.blocks[i].groups.size(); ++g) {
      EXPECT_EQ(a.blocks[i].groups[g].t2_sum, b.blocks[i].groups[g].t2_sum) << i;
    }
  }
  EXPECT_EQ(a.record.detection_time_s, b.record.detection_time_s);
}

}  // namespace
}  // namespace subfdc::api
