#include "experiment/sweep_shape.h"

#include <algorithm>

namespace subfdc::experiment {

bool SameExceptFaultTimes(const RunRequest& a, const RunRequest& b) {
  if (a.scenario.faults.size() != b.scenario.faults.size()) return false;
  RunRequest aligned = b;
  for (std::size_t i = 0; i < a.scenario.faults.size(); ++i) {
    aligned.scenario.faults[i].time_s = a.scenario.faults[i].time_s;
  }
  return aligned == a;
}

bool IsFaultTimeSweep(const std::vector<PlannedRun>& plan) {
  if (plan.size() < 2) return false;
  for (const PlannedRun& p : plan) {
    if (p.request.scenario.faults.size() != 1) return false;
    if (!SameExceptFaultTimes(plan.front().request, p.request)) return false;
  }
  return true;
}

bool PlanHasRecovery(const std::vector<PlannedRun>& plan) {
  return std::any_of(plan.begin(), plan.end(),
                     [](const PlannedRun& p) { return p.request.scenario.recovery.enabled; });
}

}  // namespace subfdc::experiment
