#pragma once

#include <vector>

#include "detect/block_result.h"
#include "detect/detector_config.h"

namespace subfdc::detect {

/// The decision rule of Section 2.E, extended to any number of groups:
/// - some group's statistic undefined (status != kOk): kUndecidable, since the missing statistic
///   might be the largest;
/// - no group over its threshold: kNone;
/// - exactly one: a fault of that group's class;
/// - several: the group with the largest margin t2_sum - threshold. With equal thresholds (equal
///   n_var and n_obsv, as in the paper) this is the paper's "statistic with the larger value";
///   with unequal ones (parallel analysis may retain different n_var per group) the margin puts
///   the statistics on a common footing. An exact tie of the largest margins is kUndecidable.
/// `results` and `groups` are parallel; throws std::invalid_argument if their sizes differ.
Decision Classify(const std::vector<GroupBlockResult>& results,
                  const std::vector<VariableGroup>& groups);

}  // namespace subfdc::detect
