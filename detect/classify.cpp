#include "detect/classify.h"

#include <stdexcept>
#include <string>

namespace subfdc::detect {

Decision Classify(const std::vector<GroupBlockResult>& results,
                  const std::vector<VariableGroup>& groups) {
  if (results.size() != groups.size()) {
    throw std::invalid_argument("Classify: " + std::to_string(results.size()) + " results for " +
                                std::to_string(groups.size()) + " groups");
  }
  Decision d;
  for (const GroupBlockResult& r : results) {
    if (r.status != GroupStatus::kOk || !r.t2_sum || !r.threshold) {
      d.kind = DecisionKind::kUndecidable;
      return d;
    }
  }
  int best = -1;
  bool tie = false;
  double best_margin = 0.0;
  for (std::size_t g = 0; g < results.size(); ++g) {
    if (!results[g].exceeded) continue;
    const double margin = *results[g].t2_sum - *results[g].threshold;
    if (best < 0 || margin > best_margin) {
      best = static_cast<int>(g);
      best_margin = margin;
      tie = false;
    } else if (margin == best_margin) {
      tie = true;
    }
  }
  if (best < 0) return d;
  if (tie) {
    d.kind = DecisionKind::kUndecidable;
    return d;
  }
  d.kind = DecisionKind::kFault;
  d.group = best;
  d.fault_class = groups[best].fault_class;
  return d;
}

}  // namespace subfdc::detect
