#include "experiment/sweep_shape.h"

namespace subfdc::experiment {

namespace {

bool Same(const sim::RateTransition& a, const sim::RateTransition& b) {
  return a.initial == b.initial && a.change == b.change && a.start_s == b.start_s &&
         a.end_s == b.end_s && a.shape == b.shape && a.ramp_fraction == b.ramp_fraction;
}

bool Same(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() && (a.size() == 0 || a == b);
}

bool Same(const sim::OdeIntegrator::Options& a, const sim::OdeIntegrator::Options& b) {
  return a.method == b.method && a.relative_tolerance == b.relative_tolerance &&
         a.absolute_tolerance == b.absolute_tolerance &&
         Same(a.absolute_tolerances, b.absolute_tolerances) &&
         a.max_steps_per_call == b.max_steps_per_call && a.max_step_s == b.max_step_s &&
         a.initial_step_s == b.initial_step_s;
}

bool SameScenario(const sim::Scenario& a, const sim::Scenario& b) {
  const auto& ma = a.maneuver;
  const auto& mb = b.maneuver;
  return a.name == b.name && a.vehicle_length_m == b.vehicle_length_m &&
         a.surface_limits.max_deflection_rad == b.surface_limits.max_deflection_rad &&
         a.actuator_dynamics.time_constant_s == b.actuator_dynamics.time_constant_s &&
         a.actuator_dynamics.rate_limit_rad_s == b.actuator_dynamics.rate_limit_rad_s &&
         a.buoyancy_k1_per_m == b.buoyancy_k1_per_m &&
         a.buoyancy_k2_per_m2 == b.buoyancy_k2_per_m2 &&
         a.buoyancy_k3_per_m3 == b.buoyancy_k3_per_m3 && ma.speed_m_s == mb.speed_m_s &&
         Same(ma.depth_m, mb.depth_m) && Same(ma.heading_rad, mb.heading_rad) &&
         ma.duration_s == mb.duration_s && a.autopilot.max_error == b.autopilot.max_error &&
         a.autopilot.max_deflection_rad == b.autopilot.max_deflection_rad &&
         a.sample_time_s == b.sample_time_s && a.noise == b.noise && a.noise_seed == b.noise_seed &&
         Same(a.integrator, b.integrator);
}

bool SameDetector(const DetectorSettings& a, const DetectorSettings& b) {
  if (a.n_obsv != b.n_obsv || a.alpha != b.alpha || !(a.std_floor == b.std_floor) ||
      !(a.resolution == b.resolution) || a.components.index() != b.components.index() ||
      a.groups.size() != b.groups.size()) {
    return false;
  }
  if (const auto* fa = std::get_if<detect::FixedComponents>(&a.components)) {
    if (fa->n_var != std::get<detect::FixedComponents>(b.components).n_var) return false;
  } else {
    const auto& pa = std::get<detect::ParallelAnalysis>(a.components);
    const auto& pb = std::get<detect::ParallelAnalysis>(b.components);
    if (pa.num_matrices != pb.num_matrices || pa.seed != pb.seed) return false;
  }
  for (std::size_t g = 0; g < a.groups.size(); ++g) {
    if (a.groups[g].name != b.groups[g].name ||
        a.groups[g].fault_class != b.groups[g].fault_class ||
        a.groups[g].variables != b.groups[g].variables) {
      return false;
    }
  }
  return true;
}

}  // namespace

bool SameExceptFaultTimes(const RunRequest& a, const RunRequest& b) {
  const auto& fa = a.scenario.faults;
  const auto& fb = b.scenario.faults;
  if (fa.size() != fb.size()) return false;
  for (std::size_t i = 0; i < fa.size(); ++i) {
    if (fa[i].kind != fb[i].kind || fa[i].angle_rad != fb[i].angle_rad) return false;
  }
  return SameScenario(a.scenario, b.scenario) && SameDetector(a.detector, b.detector);
}

bool IsFaultTimeSweep(const std::vector<PlannedRun>& plan) {
  if (plan.size() < 2) return false;
  for (const PlannedRun& p : plan) {
    if (p.request.scenario.faults.size() != 1) return false;
    if (!SameExceptFaultTimes(plan.front().request, p.request)) return false;
  }
  return true;
}

}  // namespace subfdc::experiment
