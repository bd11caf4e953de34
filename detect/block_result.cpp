#include "detect/block_result.h"

namespace subfdc::detect {

const char* ToString(GroupStatus status) {
  switch (status) {
    case GroupStatus::kOk:
      return "ok";
    case GroupStatus::kZeroVariance:
      return "zero_variance";
    case GroupStatus::kRankDeficient:
      return "rank_deficient";
    case GroupStatus::kNonFinite:
      return "non_finite";
  }
  return "unknown";
}

const char* ToString(DecisionKind kind) {
  switch (kind) {
    case DecisionKind::kNone:
      return "none";
    case DecisionKind::kFault:
      return "fault";
    case DecisionKind::kUndecidable:
      return "undecidable";
  }
  return "unknown";
}

}  // namespace subfdc::detect
