#include "detect/detector_config.h"

#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

#include "validation/field_error.h"

namespace subfdc::detect {
namespace {

// `name` is the field as the message names it, when not the path's own text.
[[noreturn]] void Reject(const FieldPath& field, const std::string& value, const std::string& rule,
                         const std::string& name = "") {
  throw FieldError(field, "DetectorConfig." + (name.empty() ? field.Text() : name) + " = " + value +
                              ": " + rule);
}

std::string Str(double x) {
  std::ostringstream s;
  s.precision(17);
  s << x;
  return s.str();
}

// An optional per-column vector: empty, or one finite, non-negative entry per column.
void CheckPerColumn(const char* field, const Eigen::VectorXd& v, int n_columns) {
  if (v.size() == 0) return;
  if (v.size() != n_columns) {
    Reject({field}, std::to_string(v.size()),
           "must be 0 or the number of columns, " + std::to_string(n_columns),
           std::string(field) + ".size()");
  }
  for (Eigen::Index j = 0; j < v.size(); ++j) {
    if (!std::isfinite(v(j)) || v(j) < 0.0) {
      Reject({field, static_cast<std::size_t>(j)}, Str(v(j)), "must be finite, >= 0");
    }
  }
}

}  // namespace

void DetectorConfig::Validate(int n_columns) const {
  if (n_columns < 1) {
    Reject({}, std::to_string(n_columns), "the data need >= 1 column", "(n_columns)");
  }
  if (n_obsv < 2) Reject({"n_obsv"}, std::to_string(n_obsv), "must be >= 2");
  if (!(alpha > 0.0 && alpha < 1.0)) Reject({"alpha"}, Str(alpha), "must lie in (0, 1)");
  if (first_block_start < 0) {
    Reject({"first_block_start"}, std::to_string(first_block_start), "must be >= 0");
  }
  if (const auto* fixed = std::get_if<FixedComponents>(&components)) {
    if (fixed->n_var < 1)
      Reject({"components", "n_var"}, std::to_string(fixed->n_var), "must be >= 1");
    if (n_obsv <= fixed->n_var) {
      Reject({"n_obsv"}, std::to_string(n_obsv),
             "must exceed n_var = " + std::to_string(fixed->n_var) + " (Eq. 7)");
    }
  } else {
    const auto& pa = std::get<ParallelAnalysis>(components);
    if (pa.num_matrices < 1) {
      Reject({"components", "num_matrices"}, std::to_string(pa.num_matrices), "must be >= 1");
    }
  }
  CheckPerColumn("std_floor", std_floor, n_columns);
  CheckPerColumn("resolution", resolution, n_columns);
  if (groups.empty()) Reject({"groups"}, "[]", "at least one group is required");
  std::set<std::string> names;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const VariableGroup& group = groups[g];
    const FieldPath name_field{"groups", g, "name"};
    const FieldPath class_field{"groups", g, "fault_class"};
    const FieldPath columns_field{"groups", g, "columns"};
    if (group.name.empty()) Reject(name_field, "\"\"", "must not be empty");
    if (!names.insert(group.name).second) {
      Reject(name_field, "\"" + group.name + "\"", "duplicates another group's name");
    }
    if (group.fault_class.empty()) Reject(class_field, "\"\"", "must not be empty");
    const int size = static_cast<int>(group.columns.size());
    if (size == 0) Reject(columns_field, "[]", "a group needs at least one column");
    std::set<int> seen;
    for (int c : group.columns) {
      if (c < 0 || c >= n_columns) {
        Reject(columns_field, std::to_string(c),
               "column index outside [0, " + std::to_string(n_columns) + ")");
      }
      if (!seen.insert(c).second) Reject(columns_field, std::to_string(c), "listed twice");
    }
    if (n_obsv <= size) {
      Reject({"n_obsv"}, std::to_string(n_obsv),
             "must exceed the " + std::to_string(size) + " columns of group \"" + group.name +
                 "\" (Section 2.B: n_obsv > n_meas)");
    }
    if (const auto* fixed = std::get_if<FixedComponents>(&components)) {
      if (fixed->n_var > size) {
        Reject({"components", "n_var"}, std::to_string(fixed->n_var),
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
