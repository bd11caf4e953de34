#pragma once
// The flags that shape a run request, shared by `subfdc run` and the campaign commands: the
// vehicle, maneuver, faults, measurement noise and detector settings, in the units of the API
// (feet, degrees, knots, seconds).

#include <string>

#include "experiment/run_experiment.h"
#include "flags/flag_reader.h"

namespace subfdc::cli {

/// If the reader's current flag is a request flag, applies it to `request` and returns true.
/// Throws flags::UsageError for a bad value.
bool ApplyRequestFlag(flags::FlagReader& reader, experiment::RunRequest& request);

/// Help text for the request flags.
std::string RequestFlagsUsage();

/// If the reader's current flag is a recovery flag (--recovery, --recovery-delay-s,
/// --recovery-speed-kn, --recovery-ramp-kn-s), applies it and returns true. Kept apart from the
/// request flags because calibrations and evaluations never reconfigure the autopilot.
bool ApplyRecoveryFlag(flags::FlagReader& reader, sim::RecoverySettings& recovery);

/// Help text for the recovery flags.
std::string RecoveryFlagsUsage();

}  // namespace subfdc::cli
