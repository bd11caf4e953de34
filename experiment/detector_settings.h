#pragma once
// The detector as the paper's experiment uses it: groups named by measured variable rather than
// by column index, over the eight measured variables of sim/ in their fixed order.

#include <string>
#include <vector>

#include "detect/detector_config.h"
#include "sim/measured_variables.h"

namespace subfdc::experiment {

/// One variable group and the fault class it indicates (paper Section 2.E).
struct GroupSpec {
  std::string name;
  std::string fault_class;
  std::vector<sim::MeasuredVariable> variables;
  bool operator==(const GroupSpec&) const = default;
};

struct DetectorSettings {
  int n_obsv = 17;
  detect::ComponentSelection components = detect::FixedComponents{2};
  double alpha = 0.05;
  std::vector<GroupSpec> groups;
  /// Least standard deviation per measured variable when a basis block is scaled (SI units).
  sim::Measurement std_floor = sim::Measurement::Zero();
  /// Measurement resolution per measured variable (SI units, >= 0): regularizes each basis
  /// block's covariance to Sigma + diag(r^2) (detect/resolution_regularization.h). All zero, the
  /// default, is the paper's algorithm.
  sim::Measurement resolution = sim::Measurement::Zero();

  /// The column-index form the detector takes; columns are Index(MeasuredVariable).
  detect::DetectorConfig ToDetectorConfig() const;
  /// Throws FieldError naming the field and the rule (detect's rules included), with the field's
  /// path in this struct (DetectorConfig's paths, a group's "columns" being its "variables").
  void Validate() const;
  bool operator==(const DetectorSettings&) const = default;
};

/// The paper's B.1/B.2 settings: n_var = 2, n_obsv = 17, alpha = 0.05, groups
/// vertical {depth, pitch} -> stern_plane_jam and horizontal {roll, yaw} -> rudder_jam,
/// and no standard-deviation floor or resolution.
DetectorSettings PaperDetectorSettings();

}  // namespace subfdc::experiment
