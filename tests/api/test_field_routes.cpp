// Domain validation errors -> JSON pointers: the routes' matching rules, and each domain rule a
// document's readers cannot catch reaching the pointer of the field the client sent. The
// pointers come from the FieldError's path alone: a message can be reworded freely.

#include <gtest/gtest.h>

#include <algorithm>

#include "api/field_routes.h"
#include "api/run_request_json.h"
#include "experiment/residual_detection.h"
#include "experiment/robust_evaluation.h"

namespace subfdc::api {
namespace {

const std::vector<FieldRoute> kRoutes = {
    {"a", "/A"},
    {"a.b", "/A/B"},
    {"a.list[#].x", "/A/L/#/X"},
    {"m[#].n[#]", "/M/#/N/#"},
};

TEST(FieldRoutes, TheLongestMatchingRouteWins) {
  EXPECT_EQ(WirePointer({"a"}, kRoutes, "/base"), "/base/A");
  EXPECT_EQ(WirePointer({"a", "b"}, kRoutes, "/base"), "/base/A/B");
  // The rest of the path past the route is dropped.
  EXPECT_EQ(WirePointer({"a", "b", "c"}, kRoutes, ""), "/A/B");
  EXPECT_EQ(WirePointer({"a", "c"}, kRoutes, ""), "/A");
}

TEST(FieldRoutes, IndicesFillTheRoutesPlaceholdersInOrder) {
  EXPECT_EQ(WirePointer({"a", "list", std::size_t{7}, "x"}, kRoutes, ""), "/A/L/7/X");
  EXPECT_EQ(WirePointer({"m", std::size_t{2}, "n", std::size_t{11}}, kRoutes, ""), "/M/2/N/11");
  // An index the route does not name is dropped with the rest.
  EXPECT_EQ(WirePointer({"a", "list", std::size_t{7}}, kRoutes, ""), "/A");
}

TEST(FieldRoutes, MatchesWholeStepsOnlyAndFallsBackToTheBase) {
  EXPECT_EQ(WirePointer({"ab"}, kRoutes, "/base"), "/base");
  EXPECT_EQ(WirePointer({"b"}, kRoutes, "/base"), "/base");
  EXPECT_EQ(WirePointer({}, kRoutes, "/base"), "/base");
}

// The pointer ValidateDomain gives a request changed by `edit`; empty when the request passes.
template <typename Edit>
std::string DomainPointerOf(const Edit& edit, const std::string& base = "") {
  experiment::RunRequest request = experiment::PaperRunRequest();
  edit(request);
  std::vector<FieldProblem> problems;
  if (ValidateDomain(request, base, &problems)) return "";
  EXPECT_EQ(problems.size(), 1u);
  return problems.empty() ? "" : problems[0].pointer;
}

// WirePointer fills a pointer's "#" with the indices its domain pattern matched; a route with
// more "#" in its pointer than in its pattern would have none to take.
TEST(FieldRoutes, EveryRoutesPointerHasItsPatternsIndices) {
  for (const auto* table :
       {&RunRequestRoutes(), &CalibrationSettingsRoutes(), &EvaluationSettingsRoutes()}) {
    ASSERT_FALSE(table->empty());
    for (const FieldRoute& route : *table) {
      EXPECT_EQ(std::count(route.pointer.begin(), route.pointer.end(), '#'),
                std::count(route.domain.begin(), route.domain.end(), '#'))
          << route.domain << " -> " << route.pointer;
    }
  }
}

TEST(FieldRoutes, ARouteWithMoreIndicesThanItsPatternIsALogicError) {
  const std::vector<FieldRoute> broken = {{"faults", "/faults/#"}};
  EXPECT_THROW(WirePointer({"faults"}, broken, ""), std::logic_error);
}

TEST(FieldRoutes, ScenarioRulesPointAtTheWireField) {
  using experiment::RunRequest;
  EXPECT_EQ(DomainPointerOf([](RunRequest&) {}), "");
  EXPECT_EQ(DomainPointerOf([](RunRequest& r) {
              r.scenario.faults = {{sim::FaultKind::kRudderJam, 100.0, std::nullopt},
                                   {sim::FaultKind::kRudderJam, 200.0, std::nullopt}};
            }),
            "/scenario/faults/1/kind");
  EXPECT_EQ(DomainPointerOf(
                [](RunRequest& r) {
                  r.scenario.faults = {{sim::FaultKind::kSternPlaneJam, 100.0, 1.5}};
                },
                "/base"),
            "/base/scenario/faults/0/angle_deg");
  EXPECT_EQ(DomainPointerOf([](RunRequest& r) { r.scenario.maneuver.speed_m_s = 0.0; }),
            "/scenario/maneuver/speed_kn");
  EXPECT_EQ(DomainPointerOf([](RunRequest& r) { r.scenario.maneuver.depth_m.end_s = -1.0; }),
            "/scenario/maneuver/depth");
  EXPECT_EQ(
      DomainPointerOf([](RunRequest& r) { r.scenario.autopilot.max_deflection_rad[1] = 0.0; }),
      "/scenario/autopilot/max_deflection");
  EXPECT_EQ(DomainPointerOf([](RunRequest& r) {
              r.scenario.noise = {{}, {}};
              r.scenario.noise[1].quantization = -1.0;
            }),
            "/scenario/noise/variables/1");
  EXPECT_EQ(DomainPointerOf([](RunRequest& r) {
              r.scenario.noise = {{}, {}};
            }),
            "/scenario/noise/variables/1/variable");
  EXPECT_EQ(DomainPointerOf(
                [](RunRequest& r) { r.scenario.model_mismatch.weight_offset_fraction = 1.0; }),
            "/scenario/model_mismatch/weight_offset_fraction");
  EXPECT_EQ(DomainPointerOf([](RunRequest& r) { r.scenario.recovery.speed_after_m_s = 1e3; }),
            "/scenario/recovery/speed_kn_after");
}

TEST(FieldRoutes, DetectorRulesPointAtTheWireField) {
  using experiment::RunRequest;
  EXPECT_EQ(DomainPointerOf([](RunRequest& r) {
              r.detector.components = detect::ParallelAnalysis{0, 1};
            }),
            "/detector/parallel_analysis/matrices");
  EXPECT_EQ(
      DomainPointerOf([](RunRequest& r) { r.detector.components = detect::FixedComponents{3}; }),
      "/detector/n_var");
  EXPECT_EQ(DomainPointerOf([](RunRequest& r) { r.detector.groups[1].name = "vertical"; }),
            "/detector/groups/1/name");
  EXPECT_EQ(DomainPointerOf([](RunRequest& r) {
              r.detector.groups[1].variables.push_back(r.detector.groups[1].variables[0]);
            }),
            "/detector/groups/1/variables");
}

// The pointer of the problem `settings.Validate()` reports under `base`; "" when it passes.
template <typename Settings>
std::string PointerOfRule(const Settings& settings, const std::vector<FieldRoute>& routes,
                          const std::string& base) {
  try {
    settings.Validate();
  } catch (const FieldError& e) {
    return ProblemOf(e, routes, base).pointer;
  }
  return "";
}

TEST(FieldRoutes, CalibrationAndEvaluationRulesPointAtTheWireField) {
  experiment::CalibrationSettings settings;
  EXPECT_EQ(PointerOfRule(settings, CalibrationSettingsRoutes(), "/calibration"), "");
  settings.methods[0].chart.kind = detect::ChartKind::kMewma;
  settings.methods[0].chart.lambda = 2.0;
  EXPECT_EQ(PointerOfRule(settings, CalibrationSettingsRoutes(), "/calibration"),
            "/calibration/methods/0/chart/lambda");
  settings = {};
  settings.signature.angle_step_rad = 1.0;
  EXPECT_EQ(PointerOfRule(settings, CalibrationSettingsRoutes(), "/settings"),
            "/settings/signature/angle_step_deg");
  experiment::EvaluationSettings evaluation;
  EXPECT_EQ(PointerOfRule(evaluation, EvaluationSettingsRoutes(), "/evaluation"), "");
  evaluation.first_fault_s = evaluation.last_fault_s + 1.0;
  EXPECT_EQ(PointerOfRule(evaluation, EvaluationSettingsRoutes(), "/evaluation"),
            "/evaluation/last_fault_s");
}

}  // namespace
}  // namespace subfdc::api
