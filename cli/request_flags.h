#pragma once
// The flags that shape a run request, shared by `subfdc run` and the campaign commands: the
// vehicle, maneuver, faults, measurement noise and detector settings, in the units of the API
// (feet, degrees, knots, seconds).

#include <string>

#include "cli/arguments.h"
#include "experiment/run_experiment.h"

namespace subfdc::cli {

/// If the reader's current flag is a request flag, applies it to `request` and returns true.
/// Throws UsageError for a bad value.
bool ApplyRequestFlag(FlagReader& reader, experiment::RunRequest& request);

/// Help text for the request flags.
std::string RequestFlagsUsage();

}  // namespace subfdc::cli
