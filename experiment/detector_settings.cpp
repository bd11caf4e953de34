#include "experiment/detector_settings.h"

#include <cmath>
#include <stdexcept>

#include "validation/field_error.h"

namespace subfdc::experiment {

detect::DetectorConfig DetectorSettings::ToDetectorConfig() const {
  detect::DetectorConfig config;
  config.n_obsv = n_obsv;
  config.components = components;
  config.alpha = alpha;
  for (const auto& g : groups) {
    detect::VariableGroup group{g.name, g.fault_class, {}};
    for (const auto v : g.variables) group.columns.push_back(sim::Index(v));
    config.groups.push_back(std::move(group));
  }
  config.std_floor = std_floor;
  config.resolution = resolution;
  return config;
}

void DetectorSettings::Validate() const {
  try {
    ToDetectorConfig().Validate(sim::kMeasuredVariableCount);
  } catch (const FieldError& e) {
    // The config's groups list column indices; these groups hold the variables they index.
    const auto& steps = e.path().steps();
    if (steps.size() == 3 && steps[0] == FieldPath::Step("groups") &&
        steps[2] == FieldPath::Step("columns")) {
      throw FieldError({"groups", std::get<std::size_t>(steps[1]), "variables"}, e.what());
    }
    throw;
  }
}

DetectorSettings PaperDetectorSettings() {
  using sim::MeasuredVariable;
  DetectorSettings settings;
  settings.groups = {
      {"vertical", "stern_plane_jam", {MeasuredVariable::kDepth, MeasuredVariable::kPitch}},
      {"horizontal", "rudder_jam", {MeasuredVariable::kRoll, MeasuredVariable::kYaw}},
  };
  return settings;
}

}  // namespace subfdc::experiment
