// The LQR autopilot: the Riccati equations it solves, and the stability of the loops it closes.

#include <gtest/gtest.h>

#include "sim/autopilot.h"
#include "sim/scenario.h"
#include "tests/sim/dare_residual.h"

namespace subfdc::sim {
namespace {

using testing::DareResidual;
using testing::GainResidual;

class AutopilotTest : public ::testing::Test {
 protected:
  Scenario scenario_ = PaperScenario();
  NpsAuvModel model_{ScaleToLength(NpsAuv2Definition(), scenario_.vehicle_length_m)};
  ConstantSpeedVehicle vehicle_{
      model_, scenario_.maneuver.speed_m_s, scenario_.BuoyancyError(), {}};
  AutopilotDesign design_ = DesignAutopilot(vehicle_, scenario_.maneuver.depth_m.initial,
                                            scenario_.autopilot, scenario_.sample_time_s);
};

TEST_F(AutopilotTest, RiccatiSolutionsSatisfyTheirEquations) {
  EXPECT_LE(DareResidual(design_.vertical_plant, design_.vertical_lqr, design_.vertical_weights.Q,
                         design_.vertical_weights.R),
            1e-9);
  EXPECT_LE(DareResidual(design_.horizontal_plant, design_.horizontal_lqr,
                         design_.horizontal_weights.Q, design_.horizontal_weights.R),
            1e-9);
  // The gain is the one the Riccati solution implies: K = (R + B'PB)^-1 B'PA.
  EXPECT_LE(GainResidual(design_.vertical_plant, design_.vertical_lqr, design_.vertical_weights.R),
            1e-9);
}

TEST_F(AutopilotTest, ClosedLoopsAreStable) {
  EXPECT_LT(design_.vertical_lqr.closed_loop_eigenvalues.cwiseAbs().maxCoeff(), 1.0);
  EXPECT_LT(design_.horizontal_lqr.closed_loop_eigenvalues.cwiseAbs().maxCoeff(), 1.0);
  EXPECT_LT(design_.horizontal_flown_eigenvalues.cwiseAbs().maxCoeff(), 1.0);
}

TEST_F(AutopilotTest, GainSignsFollowTheVehicle) {
  // A vehicle above its depth reference (error > 0 means "go deeper") needs the nose down:
  // positive stern plane. A heading error to starboard (psi_ref > psi) needs negative rudder.
  Measurement reference = Measurement::Zero(), measured = Measurement::Zero();
  reference(Index(MeasuredVariable::kDepth)) = 1.0;
  EXPECT_GT(AutopilotCommand(design_, reference, measured)[Index(Surface::kSternPlane)], 0.0);
  reference.setZero();
  reference(Index(MeasuredVariable::kYaw)) = 0.01;
  EXPECT_LT(AutopilotCommand(design_, reference, measured)[Index(Surface::kRudder)], 0.0);
}

TEST_F(AutopilotTest, YawErrorIsWrapped) {
  Measurement reference = Measurement::Zero(), measured = Measurement::Zero();
  reference(Index(MeasuredVariable::kYaw)) = 0.01;
  const double near = AutopilotCommand(design_, reference, measured)[0];
  reference(Index(MeasuredVariable::kYaw)) = 0.01 + 2.0 * kPi;
  EXPECT_NEAR(AutopilotCommand(design_, reference, measured)[0], near, 1e-12);
}

TEST_F(AutopilotTest, BadWeightsAreRejected) {
  AutopilotWeights w = scenario_.autopilot;
  w.max_error(0) = -1.0;
  EXPECT_THROW(DesignAutopilot(vehicle_, 60.0, w, 0.125), std::invalid_argument);
  w = scenario_.autopilot;
  w.max_deflection_rad[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(DesignAutopilot(vehicle_, 60.0, w, 0.125), std::invalid_argument);
}

}  // namespace
}  // namespace subfdc::sim
