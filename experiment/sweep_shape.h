#pragma once
// Whether a campaign plan is a fault-time sweep: every run is the same request with one
// fault of the same kind (and angle), at its own time. Such a plan can branch from one shared
// basis trajectory (experiment/branching_sweep.h) instead of re-simulating every run. And
// whether a plan applies recovery, which keeps it from branching and from being judged by a
// calibration (experiment/parallel_runs.h).

#include <vector>

#include "experiment/campaign.h"

namespace subfdc::experiment {

/// True when `a` and `b` are equal in every field, fault times aside: b with its fault times
/// set to a's (faults paired in order) == a, the comparison the compiler writes for RunRequest
/// and everything in it, so a field added to any of them is compared too. Doubles compare
/// exactly: a difference of one ulp means "different".
bool SameExceptFaultTimes(const RunRequest& a, const RunRequest& b);

/// True for a plan of at least two runs, each with exactly one fault, all SameExceptFaultTimes
/// as plan[0]. Fault times need not be ordered or evenly spaced.
bool IsFaultTimeSweep(const std::vector<PlannedRun>& plan);

/// True when some run of the plan has recovery enabled: such a plan cannot branch (its real
/// vehicle's controller switches at its own detection), nor be judged by a calibration.
bool PlanHasRecovery(const std::vector<PlannedRun>& plan);

}  // namespace subfdc::experiment
