#include "detect/detector_config.h"

#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

namespace subfdc::detect {
namespace {

[[noreturn]] void Reject(const std::string& field, const std::string& value,
                         const std::string& rule) {
  throw std::invalid_argument("DetectorConfig." + field + " = " + value + ": " + rule);
}

std::string Str(double x) {
  std::ostringstream s;
  s.precision(17);
  s << x;
  return s.str();
}

// An optional per-column vector: empty, or one finite, non-negative entry per column.
void CheckPerColumn(const std::string& field, const Eigen::VectorXd& v, int n_columns) {
  if (v.size() == 0) return;
  if (v.size() != n_columns) {
    Reject(field + ".size()", std::to_string(v.size()),
           "must be 0 or the number of columns, " + std::to_string(n_columns));
  }
  for (Eigen::Index j = 0; j < v.size(); ++j) {
    if (!std::isfinite(v(j)) || v(j) < 0.0) {
      Reject(field + "[" + std::to_string(j) + "]", Str(v(j)), "must be finite, >= 0");
    }
  }
}

}  // namespace

void DetectorConfig::Validate(int n_columns) const {
  if (n_columns < 1) Reject("(n_columns)", std::to_string(n_columns), "the data need >= 1 column");
  if (n_obsv < 2) Reject("n_obsv", std::to_string(n_obsv), "must be >= 2");
  if (!(alpha > 0.0 && alpha < 1.0)) Reject("alpha", Str(alpha), "must lie in (0, 1)");
  if (first_block_start < 0) {
    Reject("first_block_start", std::to_string(first_block_start), "must be >= 0");
  }
  if (const auto* fixed = std::get_if<FixedComponents>(&components)) {
    if (fixed->n_var < 1) Reject("components.n_var", std::to_string(fixed->n_var), "must be >= 1");
    if (n_obsv <= fixed->n_var) {
      Reject("n_obsv", std::to_string(n_obsv),
             "must exceed n_var = " + std::to_string(fixed->n_var) + " (Eq. 7)");
    }
  } else {
    const auto& pa = std::get<ParallelAnalysis>(components);
    if (pa.num_matrices < 1) {
      Reject("components.num_matrices", std::to_string(pa.num_matrices), "must be >= 1");
    }
  }
  CheckPerColumn("std_floor", std_floor, n_columns);
  CheckPerColumn("resolution", resolution, n_columns);
  if (groups.empty()) Reject("groups", "[]", "at least one group is required");
  std::set<std::string> names;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const VariableGroup& group = groups[g];
    const std::string field = "groups[" + std::to_string(g) + "]";
    if (group.name.empty()) Reject(field + ".name", "\"\"", "must not be empty");
    if (!names.insert(group.name).second) {
      Reject(field + ".name", "\"" + group.name + "\"", "duplicates another group's name");
    }
    if (group.fault_class.empty()) Reject(field + ".fault_class", "\"\"", "must not be empty");
    const int size = static_cast<int>(group.columns.size());
    if (size == 0) Reject(field + ".columns", "[]", "a group needs at least one column");
    std::set<int> seen;
    for (int c : group.columns) {
      if (c < 0 || c >= n_columns) {
        Reject(field + ".columns", std::to_string(c),
               "column index outside [0, " + std::to_string(n_columns) + ")");
      }
      if (!seen.insert(c).second) Reject(field + ".columns", std::to_string(c), "listed twice");
    }
    if (n_obsv <= size) {
      Reject("n_obsv", std::to_string(n_obsv),
             "must exceed the " + std::to_string(size) + " columns of group \"" + group.name +
                 "\" (Section 2.B: n_obsv > n_meas)");
    }
    if (const auto* fixed = std::get_if<FixedComponents>(&components)) {
      if (fixed->n_var > size) {
        Reject("components.n_var", std::to_string(fixed->n_var),
               "exceeds the " + std::to_string(size) + " columns of group \"" + group.name + "\"");
      }
    }
  }
}

Eigen::VectorXd DetectorConfig::StdFloorOrZero(int n_columns) const {
  return std_floor.size() == 0 ? Eigen::VectorXd::Zero(n_columns) : std_floor;
}

Eigen::VectorXd DetectorConfig::ResolutionOrZero(int n_columns) const {
  return resolution.size() == 0 ? Eigen::VectorXd::Zero(n_columns) : resolution;
}

}  // namespace subfdc::detect
