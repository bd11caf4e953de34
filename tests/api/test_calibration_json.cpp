// Calibration and evaluation documents: request parsing with pointers, the model's exact round
// trip (a reloaded calibration judges runs as the original does), malformed models.

#include <gtest/gtest.h>

#include <limits>

#include "api/calibration_json.h"
#include "api/run_request_json.h"

namespace subfdc::api {
namespace {

using nlohmann::json;

constexpr std::size_t kNoLimit = std::numeric_limits<std::size_t>::max();

// The paper's maneuver cut to 200 s with the paper's depth noise, through the wire form.
CalibrationRequest SmallRequest() {
  sim::Scenario s = sim::PaperScenario();
  s.maneuver.duration_s = 200.0;
  s.noise = {{sim::MeasuredVariable::kDepth, sim::NoiseDistribution::kUniform, 0.224 * 0.3048}};
  experiment::CalibrationSettings c;
  c.model_runs = 20;
  c.threshold_runs = 10;
  c.false_alarm_per_run = 0.01;
  return ParseCalibrationRequest(CalibrationRequestToJson(s, c), kNoLimit);
}

const experiment::Calibration& SmallCalibration() {
  static const experiment::Calibration c = [] {
    const CalibrationRequest r = SmallRequest();
    return experiment::Calibrate(r.scenario, r.settings);
  }();
  return c;
}

std::vector<std::string> Pointers(const RequestError& e) {
  std::vector<std::string> out;
  for (const auto& p : e.problems()) out.push_back(p.pointer);
  return out;
}

std::vector<std::string> PointersOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const RequestError& e) {
    return Pointers(e);
  }
  return {};
}

TEST(CalibrationJson, ModelRoundTripsBitForBit) {
  const json model = CalibrationToModel(SmallCalibration());
  const std::string text = model.dump();
  const experiment::Calibration reloaded = ModelToCalibration(json::parse(text));
  EXPECT_EQ(CalibrationToModel(reloaded).dump(), text);
  const auto& a = SmallCalibration().whitening[0].segments();
  const auto& b = reloaded.whitening[0].segments();
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.back().innovation_whitener, b.back().innovation_whitener);
  EXPECT_EQ(reloaded.methods[0].maxima, SmallCalibration().methods[0].maxima);
}

// A reloaded calibration gives the verdicts of the original on a jam and on a no-fault run.
TEST(CalibrationJson, ReloadedCalibrationJudgesRunsAsTheOriginal) {
  const experiment::Calibration reloaded =
      ModelToCalibration(json::parse(CalibrationToModel(SmallCalibration()).dump()));
  const auto paper = experiment::PaperDetectorSettings();
  for (const auto& faults :
       {std::vector<sim::Fault>{},
        std::vector<sim::Fault>{{sim::FaultKind::kRudderJam, 100.0, std::nullopt}}}) {
    const auto a = experiment::CalibrationJudge(SmallCalibration(), paper).JudgeRun(5001, faults);
    const auto b = experiment::CalibrationJudge(reloaded, paper).JudgeRun(5001, faults);
    const auto names = VerdictMethodNames(reloaded);
    EXPECT_EQ(VerdictsToJson(names, a).dump(), VerdictsToJson(names, b).dump());
  }
  // The jam is found by the first method, with its estimates in the document.
  const auto jam =
      VerdictsToJson(VerdictMethodNames(reloaded),
                     experiment::CalibrationJudge(reloaded, paper)
                         .JudgeRun(5001, {{sim::FaultKind::kRudderJam, 100.0, std::nullopt}}));
  EXPECT_EQ(jam[0]["detected_class"], "rudder_jam");
  EXPECT_TRUE(jam[0]["jam_angle_deg"].is_number());
  EXPECT_EQ(jam[0]["log_likelihood_margins"]["rudder_jam"], 0.0);
  EXPECT_EQ(jam.back()["method"], "paper");
}

TEST(CalibrationJson, SummaryNamesThresholdsAndAnglesInDegrees) {
  const json s = CalibrationSummaryToJson(SmallCalibration());
  EXPECT_EQ(s["runs"], 30);
  EXPECT_EQ(s["methods"].size(), SmallCalibration().methods.size());
  EXPECT_EQ(s["methods"][0]["maxima_count"], 10);
  EXPECT_EQ(s["methods"][0]["threshold"], SmallCalibration().methods[0].threshold);
  EXPECT_DOUBLE_EQ(s["noise_equivalent_angle"]["rudder_deg"].get<double>() * sim::kDegToRad,
                   SmallCalibration().noise_equivalent_angle_rad[0]);
  EXPECT_EQ(s["scenario_hash"], ScenarioHash(SmallCalibration().scenario));
}

TEST(CalibrationJson, MalformedModelsNameTheField) {
  const json good = CalibrationToModel(SmallCalibration());
  json m = good;
  m["whitening"][1]["segments"][2]["mean"].erase(0);
  EXPECT_EQ(PointersOf([&] { ModelToCalibration(m); }),
            std::vector<std::string>{"/whitening/1/segments/2/mean"});
  m = good;
  m["scenario"]["maneuver"]["duration_s"] = 300;
  EXPECT_EQ(PointersOf([&] { ModelToCalibration(m); }), std::vector<std::string>{"/scenario_hash"});
  m = good;
  m["methods"][0]["threshold"] = "high";
  EXPECT_EQ(PointersOf([&] { ModelToCalibration(m); }),
            std::vector<std::string>{"/methods/0/threshold"});
  m = good;
  m["run_effects"][0]["variances"][0] = -1.0;
  EXPECT_EQ(PointersOf([&] { ModelToCalibration(m); }), std::vector<std::string>{"/run_effects/0"});
  m = good;
  m["run_effects"][0]["directions"].erase(3);
  EXPECT_EQ(PointersOf([&] { ModelToCalibration(m); }),
            std::vector<std::string>{"/run_effects/0/directions"});
  m = good;
  m["run_effects"] = json::array({nullptr, nullptr});
  EXPECT_EQ(PointersOf([&] { ModelToCalibration(m); }), std::vector<std::string>{"/run_effects"});
  m = good;
  m.erase("format");
  EXPECT_EQ(PointersOf([&] { ModelToCalibration(m); }), std::vector<std::string>{"/format"});
  EXPECT_FALSE(PointersOf([&] { ModelToCalibration(json::array()); }).empty());
}

TEST(CalibrationJson, RequestProblemsCarryPointers) {
  json doc = CalibrationRequestToJson(SmallRequest().scenario, SmallRequest().settings);
  doc["calibration"]["channels"][0] = "depth_ft";
  doc["calibration"]["methods"][0]["chart"]["window"] = 4;  // the first is a MEWMA
  doc["calibration"]["false_alarm_per_run"] = 0;
  doc["scenario"]["maneuver"]["duration_s"] = -1;
  doc["calibration"]["typo"] = 1;
  std::vector<std::string> pointers = PointersOf([&] { ParseCalibrationRequest(doc, kNoLimit); });
  std::sort(pointers.begin(), pointers.end());
  EXPECT_EQ(pointers,
            (std::vector<std::string>{"/calibration/channels/0", "/calibration/false_alarm_per_run",
                                      "/calibration/methods/0/chart/window", "/calibration/typo",
                                      "/scenario/maneuver/duration_s"}));
  // The server's limit on runs.
  const json small = CalibrationRequestToJson(SmallRequest().scenario, SmallRequest().settings);
  EXPECT_EQ(PointersOf([&] { ParseCalibrationRequest(small, 29); }),
            std::vector<std::string>{"/calibration/model_runs"});
  // Domain rules: two methods of one name.
  json twice = small;
  twice["calibration"]["methods"][1]["name"] = twice["calibration"]["methods"][0]["name"];
  EXPECT_EQ(PointersOf([&] { ParseCalibrationRequest(twice, kNoLimit); }),
            std::vector<std::string>{"/calibration/methods/1/name"});
  // Calibrations never reconfigure the autopilot.
  json recovering = small;
  recovering["scenario"]["recovery"] = {{"enabled", true}};
  EXPECT_EQ(PointersOf([&] { ParseCalibrationRequest(recovering, kNoLimit); }),
            std::vector<std::string>{"/scenario/recovery/enabled"});
}

TEST(CalibrationJson, RunEffectFieldsAreCheckedWithPointers) {
  json doc = CalibrationRequestToJson(SmallRequest().scenario, SmallRequest().settings);
  doc["calibration"]["methods"][1]["remove_run_effects"] = "yes";
  doc["calibration"]["run_effect_modes"] = 0;
  std::vector<std::string> pointers = PointersOf([&] { ParseCalibrationRequest(doc, kNoLimit); });
  std::sort(pointers.begin(), pointers.end());
  EXPECT_EQ(pointers, (std::vector<std::string>{"/calibration/methods/1/remove_run_effects",
                                                "/calibration/run_effect_modes"}));
  doc = CalibrationRequestToJson(SmallRequest().scenario, SmallRequest().settings);
  doc["calibration"]["methods"][0]["whitening"] = "static";
  doc["calibration"]["methods"][0]["remove_run_effects"] = true;
  EXPECT_EQ(PointersOf([&] { ParseCalibrationRequest(doc, kNoLimit); }),
            std::vector<std::string>{"/calibration/methods/0/remove_run_effects"});
}

TEST(CalibrationJson, ScenarioHashIgnoresFaultsAndSeedOnly) {
  sim::Scenario s = SmallRequest().scenario;
  const std::string h = ScenarioHash(s);
  EXPECT_EQ(h.rfind("fnv1a64:", 0), 0u);
  EXPECT_EQ(h.size(), 8u + 16u);
  s.noise_seed = 77;
  s.faults = {{sim::FaultKind::kBowPlaneJam, 50.0, std::nullopt}};
  EXPECT_EQ(ScenarioHash(s), h);
  s.maneuver.duration_s = 201.0;
  EXPECT_NE(ScenarioHash(s), h);
}

TEST(CalibrationJson, EvaluationRequests) {
  const EvaluationRequest r = ParseEvaluationRequest(json{{"calibration_id", "cal-3"},
                                                          {"evaluation",
                                                           {{"first_seed", 9000},
                                                            {"seeds", 4},
                                                            {"fault_seeds", 2},
                                                            {"kinds", {"rudder_jam"}},
                                                            {"first_fault_s", 60},
                                                            {"last_fault_s", 90}}}},
                                                     true, kNoLimit);
  EXPECT_EQ(r.calibration_id, "cal-3");
  EXPECT_EQ(r.settings.seeds, 4);
  EXPECT_EQ(r.settings.FaultSeeds(), 2);
  EXPECT_EQ(r.settings.kinds, std::vector<sim::FaultKind>{sim::FaultKind::kRudderJam});
  EXPECT_EQ(PointersOf([] { ParseEvaluationRequest(json::object(), true, kNoLimit); }),
            std::vector<std::string>{"/calibration_id"});
  EXPECT_EQ(PointersOf([] {
              ParseEvaluationRequest(
                  json{{"calibration_id", "c"}, {"evaluation", {{"kinds", {"fin_jam"}}}}}, true,
                  kNoLimit);
            }),
            std::vector<std::string>{"/evaluation/kinds/0"});
  EXPECT_EQ(PointersOf([] {
              ParseEvaluationRequest(
                  json{{"calibration_id", "c"}, {"evaluation", {{"seeds", 3}, {"fault_seeds", 5}}}},
                  true, kNoLimit);
            }),
            std::vector<std::string>{"/evaluation/fault_seeds"});
  // 10 seeds, each with 3 jams: 40 runs.
  EXPECT_EQ(PointersOf([] {
              ParseEvaluationRequest(json{{"calibration_id", "c"}, {"evaluation", {{"seeds", 10}}}},
                                     true, 39);
            }),
            std::vector<std::string>{"/evaluation/seeds"});
}

TEST(CalibrationJson, EvaluationRunsAsJsonAndCsvAgree) {
  experiment::EvaluationSettings e;
  e.first_seed = 7001;
  e.seeds = 1;
  e.kinds = {sim::FaultKind::kSternPlaneJam};
  e.first_fault_s = 80.0;
  e.last_fault_s = 120.0;
  const experiment::Evaluation ev = experiment::Evaluate(SmallCalibration(), e);
  const json rows = EvaluationRunsToJson(ev);
  const std::size_t methods = SmallCalibration().methods.size() + 1;
  ASSERT_EQ(rows.size(), 2 * methods);  // the no-fault run and the jam, each by every method
  const std::string csv = EvaluationRunsToCsv(ev);
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')), rows.size() + 1);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "seed,fault_kind,fault_time_s,undetectable,jam_angle_deg,healthy_departure_deg,"
            "signature_to_noise_closed_loop_twin,signature_to_noise_command_following_twin,"
            "method,alarm_time_s,detection_time_s,detected_class,outcome,delay_s,"
            "decided_by_margin,jam_time_estimate_s,jam_angle_estimate_deg");
  EXPECT_EQ(rows[methods]["fault_kind"], "stern_plane_jam");
  // The jam's signature-to-noise ratio is the evaluation's, on the jam's rows only.
  EXPECT_TRUE(rows[0]["signature_to_noise_closed_loop_twin"].is_null());
  EXPECT_EQ(rows[methods]["signature_to_noise_closed_loop_twin"], ev.runs[1].signature_snr[0]);
  EXPECT_EQ(rows[methods]["signature_to_noise_command_following_twin"],
            ev.runs[1].signature_snr[1]);
  EXPECT_GT(ev.runs[1].signature_snr[0], 0.0);
  const json summaries = MethodSummariesToJson(ev.summaries);
  ASSERT_EQ(summaries.size(), methods);
  EXPECT_EQ(summaries[0]["no_fault_runs"], 1);
  EXPECT_EQ(summaries[0]["kinds"][0]["runs"], 1);
  EXPECT_EQ(summaries[0]["kinds"][0]["unseen"].get<int>() +
                summaries[0]["kinds"][0]["detectable"].get<int>(),
            1);
}

TEST(CalibrationJson, TakeCalibrationIdLeavesTheRunRequest) {
  json doc = {{"detector", {{"calibration_id", "cal-1"}, {"n_obsv", 16}}}};
  std::vector<FieldProblem> problems;
  EXPECT_EQ(TakeCalibrationId(doc, "", &problems), std::optional<std::string>("cal-1"));
  EXPECT_TRUE(problems.empty());
  EXPECT_EQ(doc, (json{{"detector", {{"n_obsv", 16}}}}));
  json bad = {{"detector", {{"calibration_id", 5}}}};
  EXPECT_EQ(TakeCalibrationId(bad, "", &problems), std::nullopt);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].pointer, "/detector/calibration_id");
  json none = json::object();
  EXPECT_EQ(TakeCalibrationId(none, "", &problems), std::nullopt);
}

}  // namespace
}  // namespace subfdc::api
