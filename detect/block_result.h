#pragma once

#include <Eigen/Dense>
#include <optional>
#include <string>
#include <vector>

namespace subfdc::detect {

/// Whether a group's statistic is defined for a block. Anything but kOk leaves t2_sum empty and
/// makes the block's decision kUndecidable (its statistic cannot be compared with the others').
enum class GroupStatus {
  kOk,
  kZeroVariance,   ///< A basis column has zero spread and a zero std floor: no autoscaling.
  kRankDeficient,  ///< n_var exceeds the basis block's numerical rank: Eq. (4) divides by ~0.
  kNonFinite,      ///< T²_i overflowed (scaled data beyond double range).
};

/// One group's statistics for one block.
struct GroupBlockResult {
  GroupStatus status = GroupStatus::kOk;
  int n_var = 0;  ///< Retained components; 0 when parallel analysis could not run.
  std::optional<double> threshold;  ///< Eq. (6); known whenever n_var is.
  std::optional<double> t2_sum;     ///< Eq. (5); only when status is kOk.
  Eigen::VectorXd row_t2;           ///< Eq. (4) per row; empty unless status is kOk.
  bool exceeded = false;            ///< t2_sum > threshold (strictly).
};

enum class DecisionKind {
  kNone,         ///< Every group defined and none over its threshold.
  kFault,        ///< A fault of class `fault_class`, from group `group`.
  kUndecidable,  ///< Some group undefined, or a tie of the largest margins.
};

/// Section 2.E's decision for one block.
struct Decision {
  DecisionKind kind = DecisionKind::kNone;
  int group = -1;  ///< Index of the deciding group, -1 unless kind is kFault.
  std::string fault_class;
};

/// Everything the detector knows about one block of n_obsv samples.
struct BlockResult {
  int index = 0;          ///< 0 for the block starting at first_block_start.
  long first_sample = 0;  ///< Sample indices (0-based, inclusive) of the block.
  long last_sample = 0;
  double t_start_s = 0.0;                ///< Time of the first and of the last sample.
  double t_end_s = 0.0;                  ///< A detection in this block happens at t_end_s.
  std::vector<GroupBlockResult> groups;  ///< In the configuration's group order.
  Decision decision;
};

/// "ok", "zero_variance", "rank_deficient", "non_finite".
const char* ToString(GroupStatus status);
/// "none", "fault", "undecidable".
const char* ToString(DecisionKind kind);

}  // namespace subfdc::detect
