#include "sim/autopilot.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "sim/linearization.h"
#include "sim/wrap_angle.h"
#include "validation/field_error.h"

namespace subfdc::sim {

void AutopilotWeights::Validate() const {
  for (int i = 0; i < kMeasuredVariableCount; ++i) {
    if (!(max_error(i) > 0.0) || !std::isfinite(max_error(i))) {
      throw FieldError({"max_error", static_cast<std::size_t>(i)},
                       "autopilot max error of " + std::string(kMeasuredVariableKeys[i]) + " is " +
                           std::to_string(max_error(i)) + ": it must be finite and positive");
    }
  }
  for (int s = 0; s < kSurfaceCount; ++s) {
    if (!(max_deflection_rad[s] > 0.0) || !std::isfinite(max_deflection_rad[s])) {
      throw FieldError({"max_deflection_rad", static_cast<std::size_t>(s)},
                       "autopilot max deflection " + std::to_string(s) + " is " +
                           std::to_string(max_deflection_rad[s]) +
                           ": it must be finite and positive");
    }
  }
}

AutopilotWeights DefaultAutopilotWeights() {
  AutopilotWeights w;
  w.max_error(Index(MeasuredVariable::kDepth)) = 1.0;
  w.max_error(Index(MeasuredVariable::kPitch)) = 2.0 * kDegToRad;
  w.max_error(Index(MeasuredVariable::kDepthRate)) = 0.2;
  w.max_error(Index(MeasuredVariable::kPitchRate)) = 0.5 * kDegToRad;
  w.max_error(Index(MeasuredVariable::kRoll)) = 2.0 * kDegToRad;
  w.max_error(Index(MeasuredVariable::kYaw)) = 1.0 * kDegToRad;
  w.max_error(Index(MeasuredVariable::kRollRate)) = 1.0 * kDegToRad;
  w.max_error(Index(MeasuredVariable::kYawRate)) = 0.2 * kDegToRad;
  w.max_deflection_rad = {10.0 * kDegToRad, 10.0 * kDegToRad, 10.0 * kDegToRad};
  return w;
}

AutopilotDesign DesignAutopilot(const ConstantSpeedVehicle& vehicle, double depth_m,
                                const AutopilotWeights& weights, double sample_time_s) {
  weights.Validate();
  const LinearizedPlanes planes = LinearizeStraightAndLevel(vehicle, depth_m);
  AutopilotDesign design;

  // Vertical: weights on measurements, Q_x = C' Q_y C, then K_y = K_x C^-1.
  const auto& vert = planes.vertical;
  design.vertical_plant = DiscretizeZeroOrderHold(vert.A, vert.B, sample_time_s);
  Eigen::VectorXd vertical_errors(4), vertical_inputs(2);
  vertical_errors << weights.max_error.head<4>();
  vertical_inputs << weights.max_deflection_rad[Index(Surface::kSternPlane)],
      weights.max_deflection_rad[Index(Surface::kBowPlane)];
  const LqrWeights on_measurements = BrysonWeights(vertical_errors, vertical_inputs);
  design.vertical_weights = {vert.C.transpose() * on_measurements.Q * vert.C, on_measurements.R};
  design.vertical_lqr = DesignDiscreteLqr(design.vertical_plant.A, design.vertical_plant.B,
                                          design.vertical_weights.Q, design.vertical_weights.R);
  design.vertical_gain = design.vertical_lqr.K * vert.C.inverse();

  // Horizontal: state [v p r phi psi]; v unweighted and, unmeasured, dropped from the gain.
  const auto& hor = planes.horizontal;
  design.horizontal_plant = DiscretizeZeroOrderHold(hor.A, hor.B, sample_time_s);
  Eigen::VectorXd horizontal_errors(5), horizontal_inputs(1);
  horizontal_errors << std::numeric_limits<double>::infinity(),
      weights.max_error(Index(MeasuredVariable::kRollRate)),
      weights.max_error(Index(MeasuredVariable::kYawRate)),
      weights.max_error(Index(MeasuredVariable::kRoll)),
      weights.max_error(Index(MeasuredVariable::kYaw));
  horizontal_inputs << weights.max_deflection_rad[Index(Surface::kRudder)];
  design.horizontal_weights = BrysonWeights(horizontal_errors, horizontal_inputs);
  design.horizontal_lqr =
      DesignDiscreteLqr(design.horizontal_plant.A, design.horizontal_plant.B,
                        design.horizontal_weights.Q, design.horizontal_weights.R);
  const Eigen::MatrixXd& k = design.horizontal_lqr.K;            // columns v p r phi psi
  design.horizontal_gain << k(0, 3), k(0, 4), k(0, 1), k(0, 2);  // phi psi p r
  Eigen::MatrixXd flown_gain = k;
  flown_gain(0, 0) = 0.0;
  design.horizontal_flown_eigenvalues =
      (design.horizontal_plant.A - design.horizontal_plant.B * flown_gain).eigenvalues();
  return design;
}

SurfaceAngles AutopilotCommand(const AutopilotDesign& design, const Measurement& reference,
                               const Measurement& measured) {
  Measurement error = reference - measured;
  error(Index(MeasuredVariable::kYaw)) = WrapAngle(error(Index(MeasuredVariable::kYaw)));
  const Eigen::Vector2d vertical = design.vertical_gain * error.head<4>();
  const double rudder = (design.horizontal_gain * error.tail<4>())(0);
  SurfaceAngles command{};
  command[Index(Surface::kRudder)] = rudder;
  command[Index(Surface::kSternPlane)] = vertical(0);
  command[Index(Surface::kBowPlane)] = vertical(1);
  return command;
}

}  // namespace subfdc::sim
