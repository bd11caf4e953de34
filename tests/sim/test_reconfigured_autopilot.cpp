// The autopilot reconfigured for a jam: its re-solved Riccati equation (residual, and against
// scipy), the stability of the loop it closes, its trim against the nonlinear model, and its switch
// in a twin simulation.

#include <gtest/gtest.h>

#include <cmath>

#include "sim/linearization.h"
#include "sim/reconfigured_autopilot.h"
#include "sim/scenario.h"
#include "sim/twin_simulation.h"
#include "tests/sim/dare_residual.h"
#include "tests/sim/scipy_reference.h"

namespace subfdc::sim {
namespace {

using testing::DareResidual;
using testing::GainResidual;

constexpr double kDeg = kDegToRad;

class ReconfiguredAutopilotTest : public ::testing::TestWithParam<FaultKind> {
 protected:
  Scenario scenario_ = PaperScenario();
  NpsAuvModel model_{ScaleToLength(NpsAuv2Definition(), scenario_.vehicle_length_m)};
  ConstantSpeedVehicle vehicle_{
      model_, scenario_.maneuver.speed_m_s, scenario_.BuoyancyError(), {}};
  double depth_m_ = scenario_.maneuver.depth_m.initial;

  ReconfiguredAutopilot Design(FaultKind kind, double angle_rad) const {
    return DesignReconfiguredAutopilot(vehicle_, depth_m_, scenario_.autopilot,
                                       scenario_.sample_time_s, kind, angle_rad);
  }
};

TEST_P(ReconfiguredAutopilotTest, ReducedRiccatiSolutionSatisfiesItsEquation) {
  const ReconfiguredAutopilot r = Design(GetParam(), 2.0 * kDeg);
  ASSERT_EQ(r.vertical_plant.B.cols(), 1);
  EXPECT_LE(
      DareResidual(r.vertical_plant, r.vertical_lqr, r.vertical_weights.Q, r.vertical_weights.R),
      1e-9);
  EXPECT_LE(GainResidual(r.vertical_plant, r.vertical_lqr, r.vertical_weights.R), 1e-9);
}

TEST_P(ReconfiguredAutopilotTest, ReducedRiccatiSolutionAndGainMatchScipy) {
  // scipy.linalg.solve_discrete_are (tests/sim/riccati_reference.py), independent of SLICOT, on
  // the reduced plant and weights the design solved: to 1e-10, as the nominal design's tests ask,
  // except for the bow planes alone at 12 kn (a stern plane jam). There the pair is poorly
  // conditioned (its controllability matrix [B AB A^2B A^3B] has a condition number of 8.4e8)
  // and scipy's own DARE residual is 4.6e-12 against about 1e-15 in the other three cases; the
  // two solvers agree to 3e-8 there, so that case asks 1e-7.
  for (const double speed_kn : {12.0, 6.0}) {
    vehicle_.set_speed_m_s(speed_kn * kKnotsToMetersPerSecond);
    const ReconfiguredAutopilot r = Design(GetParam(), 2.0 * kDeg);
    const bool ill_conditioned = GetParam() == FaultKind::kSternPlaneJam && speed_kn == 12.0;
    const double tolerance = ill_conditioned ? 1e-7 : 1e-10;
    const std::string path = ::testing::TempDir() + "reconfigured_lqr_" +
                             std::string(FaultKindName(GetParam())) + "_" +
                             std::to_string(static_cast<int>(speed_kn)) + "kn.txt";
    const auto reference = testing::ScipyDiscreteLqr(
        r.vertical_plant.A, r.vertical_plant.B, r.vertical_weights.Q, r.vertical_weights.R, path);
    EXPECT_LT(testing::RelativeError(r.vertical_lqr.P, reference.matrix("X_dare")), tolerance)
        << speed_kn << " kn";
    EXPECT_LT(testing::RelativeError(r.vertical_lqr.K, reference.matrix("K")), tolerance)
        << speed_kn << " kn";
  }
}

TEST_P(ReconfiguredAutopilotTest, LoopAsFlownIsStableAtBothSpeeds) {
  for (const double speed_kn : {12.0, 6.0}) {
    vehicle_.set_speed_m_s(speed_kn * kKnotsToMetersPerSecond);
    const ReconfiguredAutopilot r = Design(GetParam(), -3.0 * kDeg);
    EXPECT_DOUBLE_EQ(r.speed_m_s, speed_kn * kKnotsToMetersPerSecond);
    EXPECT_LT(r.vertical_lqr.closed_loop_eigenvalues.cwiseAbs().maxCoeff(), 1.0) << speed_kn;
    // The flown gain acts on measurements through both plane columns of the nominal Bd; the
    // jammed surface's row is zero, so the loop is Ad - Bd K_y C.
    const PlaneLinearization vert = LinearizeStraightAndLevel(vehicle_, depth_m_).vertical;
    const int jammed = GetParam() == FaultKind::kSternPlaneJam ? 0 : 1;
    EXPECT_EQ(r.flown.vertical_gain.row(jammed).norm(), 0.0);
    const Eigen::MatrixXd loop =
        r.flown.vertical_plant.A - r.flown.vertical_plant.B * r.flown.vertical_gain * vert.C;
    const Eigen::VectorXcd eig = loop.eigenvalues();
    EXPECT_LT(eig.cwiseAbs().maxCoeff(), 1.0) << speed_kn;
    // In continuous time, ln(z) / dt: every pole in the left half plane.
    for (Eigen::Index i = 0; i < eig.size(); ++i) {
      EXPECT_LT(std::log(std::abs(eig(i))) / scenario_.sample_time_s, 0.0);
    }
  }
}

// The heave and pitch accelerations of the nonlinear model at the controller's trimmed equilibrium
// for a jam of angle_rad, and at level flight with the jam and no trim.
struct TrimCheck {
  ConstantSpeedState untrimmed, trimmed;
};

TEST_P(ReconfiguredAutopilotTest, TrimCancelsTheJamToFirstOrderInTheNonlinearModel) {
  const Surface jammed = JammedSurface(GetParam());
  const Surface kept = jammed == Surface::kSternPlane ? Surface::kBowPlane : Surface::kSternPlane;
  const auto check = [&](double angle) {
    const ReconfiguredAutopilot r = Design(GetParam(), angle);
    // The equilibrium the controller flies about: pitch from y_eq (y = [z theta zdot q]); heave
    // from zdot = 0, w = U tan(theta).
    ConstantSpeedState untrimmed = ConstantSpeedVehicle::Level(depth_m_, 0.0);
    untrimmed(kRudderState + Index(jammed)) = angle;
    ConstantSpeedState trimmed = untrimmed;
    trimmed(kPitch) = r.reference_offset(Index(MeasuredVariable::kPitch));
    trimmed(kHeave) = vehicle_.speed_m_s() * std::tan(trimmed(kPitch));
    trimmed(kRudderState + Index(kept)) = r.trim_rad[Index(kept)];
    return TrimCheck{vehicle_.Derivative(untrimmed, {}), vehicle_.Derivative(trimmed, {})};
  };
  // Small angles, so that the trim stays far within the surfaces' limits: at 12 kn the bow planes
  // need about 90 times the stern plane's jam angle to balance it.
  const TrimCheck small = check(0.02 * kDeg), larger = check(0.1 * kDeg);
  for (const int row : {static_cast<int>(kHeave), static_cast<int>(kPitchRate)}) {
    EXPECT_LT(std::abs(small.trimmed(row)), 0.05 * std::abs(small.untrimmed(row))) << row;
    // What is left is of second order in the angles: five times the jam, ~25 times the residual.
    EXPECT_GT(std::abs(larger.trimmed(row)), 10.0 * std::abs(small.trimmed(row))) << row;
  }
  EXPECT_LT(std::abs(small.trimmed(kDown)), 1e-4 * vehicle_.speed_m_s());
}

TEST_P(ReconfiguredAutopilotTest, CommandHoldsTheJammedSurfaceAndTrimsOnTheEquilibrium) {
  const ReconfiguredAutopilot r = Design(GetParam(), 1.5 * kDeg);
  const Measurement reference = Measurement::Zero();
  const Measurement at_equilibrium = reference + r.reference_offset;
  const SurfaceAngles u = ReconfiguredCommand(r, reference, at_equilibrium);
  for (int s = 0; s < kSurfaceCount; ++s) EXPECT_NEAR(u[s], r.trim_rad[s], 1e-15) << s;
  Measurement deeper = at_equilibrium;
  deeper(Index(MeasuredVariable::kDepth)) += 10.0;
  EXPECT_EQ(ReconfiguredCommand(r, reference, deeper)[Index(JammedSurface(GetParam()))],
            1.5 * kDeg);
}

INSTANTIATE_TEST_SUITE_P(PlaneJams, ReconfiguredAutopilotTest,
                         ::testing::Values(FaultKind::kSternPlaneJam, FaultKind::kBowPlaneJam));

TEST_F(ReconfiguredAutopilotTest, BowPlaneAuthorityBoundsTheBalancedSternJamBySpeed) {
  // The stern plane of the paper's run jams at 0.94 deg at 250 s. In the linearization the bow
  // planes' steady authority over it is small at 12 kn (hydrodynamic moments scale with U^2, the
  // hydrostatic restoring moment does not): balancing it there needs more than their 25 deg
  // limit, at 6 kn less.
  const SurfaceLimits limits;
  const double jam = 0.94 * kDeg;
  const int bow = Index(Surface::kBowPlane);
  EXPECT_GT(std::abs(Design(FaultKind::kSternPlaneJam, jam).trim_rad[bow]),
            limits.max_deflection_rad[bow]);
  vehicle_.set_speed_m_s(6.0 * kKnotsToMetersPerSecond);
  EXPECT_LT(std::abs(Design(FaultKind::kSternPlaneJam, jam).trim_rad[bow]),
            limits.max_deflection_rad[bow]);
}

TEST_F(ReconfiguredAutopilotTest, RudderJamLeavesNoHeadingControlAndTheNominalPlanes) {
  const ReconfiguredAutopilot r = Design(FaultKind::kRudderJam, -4.0 * kDeg);
  const AutopilotDesign nominal =
      DesignAutopilot(vehicle_, depth_m_, scenario_.autopilot, scenario_.sample_time_s);
  EXPECT_EQ(r.flown.horizontal_gain.norm(), 0.0);
  EXPECT_EQ(r.flown.vertical_gain, nominal.vertical_gain);
  Measurement reference = Measurement::Zero();
  reference(Index(MeasuredVariable::kYaw)) = 0.5;
  EXPECT_EQ(ReconfiguredCommand(r, reference, Measurement::Zero())[Index(Surface::kRudder)],
            -4.0 * kDeg);
}

Scenario SternJamWithRecovery(double speed_kn_after) {
  Scenario s = PaperScenario();
  s.faults.push_back({FaultKind::kSternPlaneJam, 250.0, std::nullopt});
  s.recovery.enabled = true;
  if (speed_kn_after > 0.0) {
    s.recovery.speed_after_m_s = speed_kn_after * kKnotsToMetersPerSecond;
    s.recovery.ramp_m_s2 = 0.1 * kKnotsToMetersPerSecond;
  }
  return s;
}

void ExpectSameSamples(const std::vector<Sample>& a, const std::vector<Sample>& b,
                       std::size_t count) {
  ASSERT_GE(a.size(), count);
  ASSERT_GE(b.size(), count);
  for (std::size_t k = 0; k < count; ++k) {
    ASSERT_EQ(a[k].real.eta, b[k].real.eta) << k;
    ASSERT_EQ(a[k].real.nu, b[k].real.nu) << k;
    ASSERT_EQ(a[k].real.applied_rad, b[k].real.applied_rad) << k;
    ASSERT_EQ(a[k].basis.eta, b[k].basis.eta) << k;
  }
}

TEST(RecoverySwitch, EnabledButNeverScheduledChangesNothing) {
  Scenario plain = PaperScenario();
  plain.faults.push_back({FaultKind::kSternPlaneJam, 250.0, std::nullopt});
  plain.maneuver.duration_s = 400.0;
  Scenario enabled = SternJamWithRecovery(6.0);
  enabled.maneuver.duration_s = 400.0;
  const auto a = SimulateScenario(plain);
  const auto b = SimulateScenario(enabled);
  ASSERT_EQ(a.size(), b.size());
  ExpectSameSamples(a, b, a.size());
}

TEST(RecoverySwitch, SwitchesAtTheFirstSampleAfterItsTimeAndRampsTheSpeed) {
  Scenario s = SternJamWithRecovery(6.0);
  s.maneuver.duration_s = 400.0;
  TwinSimulation sim(s);
  std::vector<Sample> samples;
  while (!sim.done()) {
    if (samples.size() == 2040) sim.ScheduleRecovery(FaultKind::kSternPlaneJam, 255.06);
    samples.push_back(sim.Step());
  }
  ASSERT_TRUE(sim.recovery_switch_t_s());
  EXPECT_DOUBLE_EQ(*sim.recovery_switch_t_s(), 255.125);
  ASSERT_NE(sim.recovery_controller(), nullptr);
  // The stern plane's frozen angle is the jam's: its deflection at 250 s.
  EXPECT_EQ(sim.recovery_controller()->frozen_angle_rad,
            samples[2000].real.applied_rad[Index(Surface::kSternPlane)]);
  Scenario plain = s;
  plain.recovery = {};
  const auto unrecovered = SimulateScenario(plain);
  ExpectSameSamples(samples, unrecovered, 2041);  // Through the sample at 255 s.
  EXPECT_NE(samples[2042].real.applied_rad, unrecovered[2042].real.applied_rad);
  // U ramps at 0.1 kn/s from 12 kn: 2 kn lower 20 s after the switch, 6 kn from 60 s on.
  const auto total_speed = [](const Sample& x) { return x.real.nu.head<3>().norm(); };
  EXPECT_NEAR(total_speed(samples[2041 + 160]), 10.0 * kKnotsToMetersPerSecond, 1e-9);
  EXPECT_NEAR(total_speed(samples[2041 + 480]), 6.0 * kKnotsToMetersPerSecond, 1e-9);
  EXPECT_NEAR(total_speed(samples.back()), 6.0 * kKnotsToMetersPerSecond, 1e-9);
}

TEST(RecoverySwitch, SchedulingWithoutRecoveryEnabledIsALogicError) {
  TwinSimulation sim(PaperScenario());
  EXPECT_THROW(sim.ScheduleRecovery(FaultKind::kRudderJam, 10.0), std::logic_error);
}

TEST(RecoverySwitch, BadRecoverySettingsAreRejectedWithTheField) {
  Scenario s = SternJamWithRecovery(6.0);
  s.recovery.ramp_m_s2 = 0.0;
  try {
    s.Validate();
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("recovery.ramp_m_s2"), std::string::npos) << e.what();
  }
  s = SternJamWithRecovery(30.0);
  EXPECT_THROW(s.Validate(), std::invalid_argument);
  s = SternJamWithRecovery(0.0);
  s.recovery.delay_s = -1.0;
  EXPECT_THROW(s.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace subfdc::sim
