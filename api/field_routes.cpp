#include "api/field_routes.h"

#include <cstddef>
#include <stdexcept>
#include <variant>

namespace subfdc::api {

const std::vector<FieldRoute>& RunRequestRoutes() {
  static const std::vector<FieldRoute> routes = {
      {"scenario", "/scenario"},
      {"scenario.vehicle.length_m", "/scenario/vehicle/length_m"},
      {"scenario.vehicle.limits.rudder", "/scenario/vehicle/limits/rudder_deg"},
      {"scenario.vehicle.limits.stern_plane", "/scenario/vehicle/limits/stern_plane_deg"},
      {"scenario.vehicle.limits.bow_plane", "/scenario/vehicle/limits/bow_plane_deg"},
      {"scenario.vehicle.actuator.time_constant_s", "/scenario/vehicle/actuator/time_constant_s"},
      {"scenario.vehicle.actuator.rate_limit_rad_s", "/scenario/vehicle/actuator/rate_limit_deg_s"},
      {"scenario.vehicle.buoyancy.k1_per_m", "/scenario/vehicle/buoyancy/k1_per_m"},
      {"scenario.vehicle.buoyancy.k2_per_m2", "/scenario/vehicle/buoyancy/k2_per_m2"},
      {"scenario.vehicle.buoyancy.k3_per_m3", "/scenario/vehicle/buoyancy/k3_per_m3"},
      {"scenario.maneuver.duration_s", "/scenario/maneuver/duration_s"},
      {"scenario.maneuver.depth.initial_m", "/scenario/maneuver/depth/initial_ft"},
      {"scenario.maneuver.depth.final_m", "/scenario/maneuver/depth/final_ft"},
      {"scenario.maneuver.speed_m_s", "/scenario/maneuver/speed_kn"},
      {"scenario.maneuver.depth_m", "/scenario/maneuver/depth"},
      {"scenario.maneuver.heading_rad", "/scenario/maneuver/heading"},
      {"scenario.autopilot.max_error", "/scenario/autopilot/max_error"},
      {"scenario.autopilot.max_deflection_rad", "/scenario/autopilot/max_deflection"},
      {"scenario.sample_time_s", "/scenario/maneuver/sample_time_s"},
      {"scenario.faults", "/scenario/faults"},
      {"scenario.faults[#]", "/scenario/faults/#"},
      {"scenario.faults[#].kind", "/scenario/faults/#/kind"},
      {"scenario.faults[#].time_s", "/scenario/faults/#/time_s"},
      {"scenario.faults[#].angle_rad", "/scenario/faults/#/angle_deg"},
      // A noise entry's amplitude keys carry the variable's unit: the entry is the finest place.
      {"scenario.noise", "/scenario/noise/variables"},
      {"scenario.noise[#]", "/scenario/noise/variables/#"},
      {"scenario.noise[#].variable", "/scenario/noise/variables/#/variable"},
      {"scenario.model_mismatch.coefficient_fraction",
       "/scenario/model_mismatch/coefficient_fraction"},
      {"scenario.model_mismatch.weight_offset_fraction",
       "/scenario/model_mismatch/weight_offset_fraction"},
      {"scenario.recovery.delay_s", "/scenario/recovery/delay_s"},
      {"scenario.recovery.speed_after_m_s", "/scenario/recovery/speed_kn_after"},
      {"scenario.recovery.ramp_m_s2", "/scenario/recovery/ramp_kn_per_s"},
      {"detector", "/detector"},
      {"detector.n_obsv", "/detector/n_obsv"},
      {"detector.alpha", "/detector/alpha"},
      {"detector.components.n_var", "/detector/n_var"},
      {"detector.components.num_matrices", "/detector/parallel_analysis/matrices"},
      {"detector.std_floor", "/detector/std_floor"},
      {"detector.resolution", "/detector/resolution"},
      {"detector.groups", "/detector/groups"},
      {"detector.groups[#]", "/detector/groups/#"},
      {"detector.groups[#].name", "/detector/groups/#/name"},
      {"detector.groups[#].fault_class", "/detector/groups/#/fault_class"},
      {"detector.groups[#].variables", "/detector/groups/#/variables"},
      {"detector.groups[#].columns", "/detector/groups/#/columns"},
  };
  return routes;
}

const std::vector<FieldRoute>& CalibrationSettingsRoutes() {
  static const std::vector<FieldRoute> routes = {
      {"channels", "/channels"},
      {"channels[#]", "/channels/#"},
      {"segment_samples", "/segment_samples"},
      {"model_runs", "/model_runs"},
      {"threshold_runs", "/threshold_runs"},
      {"false_alarm_per_run", "/false_alarm_per_run"},
      {"run_effect_modes", "/run_effect_modes"},
      {"methods", "/methods"},
      {"methods[#]", "/methods/#"},
      {"methods[#].name", "/methods/#/name"},
      {"methods[#].remove_run_effects", "/methods/#/remove_run_effects"},
      {"methods[#].chart", "/methods/#/chart"},
      {"methods[#].chart.kind", "/methods/#/chart/kind"},
      {"methods[#].chart.lambda", "/methods/#/chart/lambda"},
      {"methods[#].chart.reference", "/methods/#/chart/reference"},
      {"methods[#].chart.window", "/methods/#/chart/window"},
      {"signature", "/signature"},
      {"signature.search_s", "/signature/search_s"},
      {"signature.step_s", "/signature/step_s"},
      {"signature.angle_step_rad", "/signature/angle_step_deg"},
      {"signature.decision_margin", "/signature/decision_margin"},
      {"signature.max_wait_s", "/signature/max_wait_s"},
  };
  return routes;
}

const std::vector<FieldRoute>& EvaluationSettingsRoutes() {
  // The paper detector's settings are not on the wire: its problems point at the object.
  static const std::vector<FieldRoute> routes = {
      {"seeds", "/seeds"},
      {"fault_seeds", "/fault_seeds"},
      {"kinds", "/kinds"},
      {"kinds[#]", "/kinds/#"},
      {"first_fault_s", "/first_fault_s"},
      {"last_fault_s", "/last_fault_s"},
      {"undetectable_window_s", "/undetectable_window_s"},
  };
  return routes;
}

namespace {

// Whether `pattern` is `text` or a prefix of it that ends where a step ends.
bool IsStepPrefix(std::string_view pattern, std::string_view text) {
  if (text.substr(0, pattern.size()) != pattern) return false;
  return text.size() == pattern.size() || text[pattern.size()] == '.' ||
         text[pattern.size()] == '[';
}

}  // namespace

std::string WirePointer(const FieldPath& path, const std::vector<FieldRoute>& routes,
                        const std::string& base) {
  const std::string text = path.Text("#");
  const FieldRoute* best = nullptr;
  for (const FieldRoute& route : routes) {
    if (IsStepPrefix(route.domain, text) &&
        (best == nullptr || route.domain.size() > best->domain.size())) {
      best = &route;
    }
  }
  if (best == nullptr) return base;
  std::string out = base;
  auto step = path.steps().begin();
  for (const char c : best->pointer) {
    if (c != '#') {
      out += c;
      continue;
    }
    // The path has at least as many indices as the route's domain pattern, and a route's
    // pointer no more "#" than its pattern (FieldRoutes.EveryRoutesPointerHasItsPatternsIndices).
    while (step != path.steps().end() && !std::holds_alternative<std::size_t>(*step)) ++step;
    if (step == path.steps().end()) {
      throw std::logic_error("field route '" + std::string(best->domain) + "' -> '" +
                             std::string(best->pointer) + "' has more indices than its pattern");
    }
    out += std::to_string(std::get<std::size_t>(*step++));
  }
  return out;
}

FieldProblem ProblemOf(const FieldError& error, const std::vector<FieldRoute>& routes,
                       const std::string& base) {
  return {WirePointer(error.path(), routes, base), nullptr, error.what()};
}

}  // namespace subfdc::api
