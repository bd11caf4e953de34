// Results, campaigns, monitor documents and the embedded OpenAPI document.

#include <gtest/gtest.h>

#include <cmath>

#include "api/campaign_json.h"
#include "api/monitor_json.h"
#include "api/openapi.h"
#include "api/results_json.h"
#include "api/run_request_json.h"
#include "experiment/sample_table.h"

namespace subfdc::api {
namespace {

using nlohmann::json;

TEST(ResultsJson, BlockCarriesGroupsDecisionAndDetectionSoFar) {
  detect::BlockResult b;
  b.index = 4;
  b.first_sample = 68;
  b.last_sample = 84;
  b.t_start_s = 8.5;
  b.t_end_s = 10.5;
  detect::GroupBlockResult ok;
  ok.n_var = 2;
  ok.threshold = 9.5;
  ok.t2_sum = 12.25;
  ok.exceeded = true;
  detect::GroupBlockResult undefined;
  undefined.status = detect::GroupStatus::kZeroVariance;
  undefined.t2_sum = std::numeric_limits<double>::infinity();  // never written as a number
  b.groups = {ok, undefined};
  b.decision = {detect::DecisionKind::kFault, 0, "stern_plane_jam"};
  const detect::Detection d{4, 10.5, 0, "stern_plane_jam"};
  const json j = BlockToJson(b, {"vertical", "horizontal"}, d);
  EXPECT_EQ(j["index"], 4);
  EXPECT_EQ(j["t_end_s"], 10.5);
  EXPECT_EQ(j["groups"][0]["name"], "vertical");
  EXPECT_EQ(j["groups"][0]["t2_sum"], 12.25);
  EXPECT_EQ(j["groups"][0]["threshold"], 9.5);
  EXPECT_EQ(j["groups"][0]["exceeded"], true);
  EXPECT_EQ(j["groups"][1]["status"], "zero_variance");
  EXPECT_TRUE(j["groups"][1]["t2_sum"].is_null());
  EXPECT_TRUE(j["groups"][1]["threshold"].is_null());
  EXPECT_EQ(j["decision"]["kind"], "fault");
  EXPECT_EQ(j["decision"]["group"], "vertical");
  EXPECT_EQ(j["detection"]["t_s"], 10.5);
  EXPECT_TRUE(BlockToJson(b, {"vertical", "horizontal"}, std::nullopt)["detection"].is_null());
}

TEST(ResultsJson, RecordHasDelayAndOutcome) {
  const auto r = detect::MakeRunRecord(250.0, "stern_plane_jam", 254.5, "stern_plane_jam", 1000.0);
  const json j = RecordToJson(r);
  EXPECT_EQ(j["outcome"], "correct");
  EXPECT_EQ(j["delay_s"], 4.5);
  EXPECT_EQ(j["correct"], true);
  const json missed =
      RecordToJson(detect::MakeRunRecord(250.0, "rudder_jam", std::nullopt, "", 1000.0));
  EXPECT_EQ(missed["outcome"], "missed");
  EXPECT_TRUE(missed["detection_time_s"].is_null());
  EXPECT_EQ(missed["reported_detection_time_s"], 1000.0);
  EXPECT_EQ(missed["correct"], false);
}

TEST(ResultsJson, SamplesInWireUnits) {
  sim::Sample s;
  s.t_s = 1.5;
  s.reference.setZero();
  s.basis.measured.setZero();
  s.basis.true_measured.setZero();
  s.basis.nu.setZero();
  s.basis.measured(0) = 60.96;                            // 200 ft
  s.basis.measured(1) = -0.03490658503988659;             // -2 deg
  s.basis.applied_rad = {0.0, 0.17453292519943295, 0.0};  // 10 deg stern plane
  s.basis.commanded_rad = {0.0, 0.0, 0.0};
  s.basis.eta.setZero();
  s.basis.eta(0) = 304.8;  // 1000 ft north
  s.real = s.basis;
  const auto& columns = experiment::SampleColumns();
  const auto row = experiment::SampleRow(s);
  ASSERT_EQ(columns.size(), row.size());
  const auto at = [&](const std::string& name) {
    for (std::size_t i = 0; i < columns.size(); ++i) {
      if (columns[i] == name) return row[i];
    }
    ADD_FAILURE() << "no column " << name;
    return 0.0;
  };
  EXPECT_EQ(columns[0], "t_s");
  EXPECT_DOUBLE_EQ(at("basis_depth_ft"), 200.0);
  EXPECT_DOUBLE_EQ(at("basis_pitch_deg"), -2.0);
  EXPECT_DOUBLE_EQ(at("real_stern_plane_deg"), 10.0);
  EXPECT_DOUBLE_EQ(at("basis_x_ft"), 1000.0);
  at("real_yaw_rate_deg_s");
  at("reference_depth_rate_ft_s");
  const std::string csv = SamplesToCsv({s, s});
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);
  EXPECT_EQ(csv.substr(0, 5), "t_s,r");
  EXPECT_EQ(SamplesToJson({s})["rows"][0][0], 1.5);
}

TEST(ResultsJson, NumbersPrintShortestAndCsvQuotes) {
  EXPECT_EQ(FormatNumber(0.1), "0.1");
  EXPECT_EQ(FormatNumber(250.0), "250");
  EXPECT_EQ(FormatNumber(std::nan("")), "");
  EXPECT_EQ(CsvField("a,b"), "\"a,b\"");
  EXPECT_EQ(CsvField("say \"x\""), "\"say \"\"x\"\"\"");
}

TEST(CampaignJson, SweepDefaultsAndPlan) {
  const auto spec = ParseCampaignSpec(
      json{{"sweep", {{"first_fault_s", 100}, {"last_fault_s", 110}, {"step_s", 5}}}}, 100);
  const auto plan = PlanCampaign(spec, 100);
  ASSERT_EQ(plan.size(), 3u);
  EXPECT_EQ(plan[2].request.scenario.faults[0].time_s, 110.0);
  EXPECT_EQ(plan[2].request.scenario.faults[0].kind, sim::FaultKind::kSternPlaneJam);
  const json doc = ToJson(spec);
  EXPECT_EQ(doc["sweep"]["step_s"], 5.0);
  EXPECT_EQ(ToJson(ParseCampaignSpec(doc, 100)), doc);
}

std::string FirstPointer(const json& doc, std::size_t max_runs = 1000) {
  try {
    ParseCampaignSpec(doc, max_runs);
  } catch (const RequestError& e) {
    return e.problems().front().pointer;
  }
  return "(accepted)";
}

TEST(CampaignJson, BadCampaignsNameTheField) {
  EXPECT_EQ(FirstPointer(json::object()), "");
  EXPECT_EQ(FirstPointer(json{{"sweep", json::object()}, {"noise_study", json::object()}}), "");
  // The paper sweep has 2201 runs.
  EXPECT_EQ(FirstPointer(json{{"sweep", json::object()}}), "/sweep/step_s");
  EXPECT_EQ(FirstPointer(json{{"sweep", {{"step_s", -1}}}}), "/sweep/step_s");
  EXPECT_EQ(FirstPointer(json{{"sweep", {{"first_fault_s", 300}, {"last_fault_s", 200}}}}),
            "/sweep/last_fault_s");
  EXPECT_EQ(FirstPointer(json{{"sweep", {{"fault_kind", "hull_breach"}}}}), "/sweep/fault_kind");
  EXPECT_EQ(FirstPointer(json{{"noise_study", {{"seeds", 2}}}}), "/base/scenario/noise/variables");
  EXPECT_EQ(
      FirstPointer(json{{"base", {{"detector", {{"alpha", 5}}}}}, {"sweep", {{"step_s", 100}}}}),
      "/base/detector/alpha");
  EXPECT_EQ(FirstPointer(json{{"parameter_study", {{"n_var", {0}}}}}), "/parameter_study/n_var/0");
  EXPECT_EQ(FirstPointer(json{{"parameter_study", {{"alpha", {0.05, "x"}}}}}),
            "/parameter_study/alpha/1");
  EXPECT_EQ(FirstPointer(json{{"sweep", {{"first_fault_s", 2000}, {"last_fault_s", 2000}}}}),
            "/sweep");  // beyond the 1000 s run: the domain's rule
}

TEST(CampaignJson, AFailedRunHasNoRecord) {
  experiment::CampaignRun failed;
  failed.error = "integration failed, at t = 3";
  EXPECT_TRUE(CampaignRunToJson(failed)["record"].is_null());
}

TEST(MonitorJson, ParsesColumnsAndGroups) {
  json doc = {{"columns", {"a", "b", "c"}},
              {"basis", json::array()},
              {"new", json::array()},
              {"detector",
               {{"n_obsv", 4},
                {"n_var", 1},
                {"groups", {{{"name", "g"}, {"fault_class", "f"}, {"columns", {"c", "a"}}}}},
                {"std_floor", {{"b", 0.5}}}}}};
  for (int i = 0; i < 8; ++i) {
    doc["basis"].push_back({i, i * i, 1.0 / (i + 1)});
    doc["new"].push_back({i, i * i, 2.0 / (i + 1)});
  }
  const auto r = ParseMonitorRequest(doc);
  EXPECT_EQ(r.basis.rows(), 8);
  EXPECT_EQ(r.config.groups[0].columns, (std::vector<int>{2, 0}));
  EXPECT_EQ(r.config.std_floor(1), 0.5);
  EXPECT_EQ(r.t_s(7), 7.0);
  const auto run = detect::DetectAll(r.basis, r.real, r.t_s, r.config);
  const json out = MonitorResultToJson(r, run);
  EXPECT_EQ(out["blocks"].size(), 2u);
  EXPECT_EQ(out["samples"], 8);

  auto bad = [&](const std::string& pointer, const json& value) {
    json d = doc;
    d[json::json_pointer(pointer)] = value;
    try {
      ParseMonitorRequest(d);
    } catch (const RequestError& e) {
      return e.problems().front().pointer;
    }
    return std::string("(accepted)");
  };
  EXPECT_EQ(bad("/detector/groups/0/columns/0", "zz"), "/detector/groups/0/columns/0");
  EXPECT_EQ(bad("/basis/2", json::array({1, 2})), "/basis/2");
  EXPECT_EQ(bad("/new/1/1", "x"), "/new/1/1");
  EXPECT_EQ(bad("/detector/n_obsv", 1), "/detector/n_obsv");
  EXPECT_EQ(bad("/detector/n_var", 3), "/detector/n_var");  // more than the group's 2 columns
  EXPECT_EQ(bad("/columns/1", "a"), "/columns/1");
  EXPECT_EQ(bad("/t_s", json::array({0, 1})), "/t_s");
}

TEST(OpenApi, DocumentIsOpenApi31WithTheSchemasTheParsersImplement) {
  const json doc = json::parse(OpenApiText());
  EXPECT_EQ(doc["openapi"], "3.1.0");
  for (const char* name : {"RunRequest", "Scenario", "Detector", "Problem", "Block", "Run",
                           "CampaignRequest", "MonitorRequest", "StreamItem"}) {
    EXPECT_TRUE(doc["components"]["schemas"].contains(name)) << name;
  }
  // The paper document's top-level scenario fields are exactly the schema's.
  const json paper = ToJson(experiment::PaperRunRequest());
  for (const auto& [key, value] : paper["scenario"].items()) {
    EXPECT_TRUE(doc["components"]["schemas"]["Scenario"]["properties"].contains(key)) << key;
  }
  for (const auto& [key, value] : paper["detector"].items()) {
    EXPECT_TRUE(doc["components"]["schemas"]["Detector"]["properties"].contains(key)) << key;
  }
}

}  // namespace
}  // namespace subfdc::api
