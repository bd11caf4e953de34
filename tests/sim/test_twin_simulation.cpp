// The paper scenario end to end: the maneuver, the twin vehicles, faults, noise, convergence.

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "sim/twin_simulation.h"

namespace subfdc::sim {
namespace {

constexpr double kFt = kFeetToMeters;
constexpr double kDegRad = kDegToRad;

Scenario WithJam(FaultKind kind, double time_s) {
  Scenario s = PaperScenario();
  s.faults.push_back({kind, time_s, std::nullopt});
  return s;
}

class PaperRunTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    samples_ = new std::vector<Sample>(SimulateScenario(WithJam(FaultKind::kSternPlaneJam, 250.0)));
  }
  static void TearDownTestSuite() { delete samples_; }
  static std::vector<Sample>* samples_;
};
std::vector<Sample>* PaperRunTest::samples_ = nullptr;

TEST_F(PaperRunTest, HasOneSamplePerStepIncludingBothEnds) {
  ASSERT_EQ(samples_->size(), 8001u);
  EXPECT_DOUBLE_EQ(samples_->back().t_s, 1000.0);
}

TEST_F(PaperRunTest, BasisReachesTheManeuverTargets) {
  const Sample& last = samples_->back();
  // Depth: the cubic buoyancy error leaves a small steady offset (no integral action).
  EXPECT_NEAR(last.basis.eta(2), 600.0 * kFt, 2.0 * kFt);
  EXPECT_NEAR(last.basis.eta(5), 120.0 * kDegRad, 0.2 * kDegRad);
  EXPECT_NEAR(last.basis.eta(3), 0.0, 0.05 * kDegRad);
}

TEST_F(PaperRunTest, BasisTracksTheReferenceAndNeverSaturates) {
  const SurfaceLimits limits;
  for (const Sample& s : *samples_) {
    EXPECT_NEAR(s.basis.eta(2), s.reference(Index(MeasuredVariable::kDepth)), 3.0 * kFt) << s.t_s;
    EXPECT_NEAR(s.basis.eta(5), s.reference(Index(MeasuredVariable::kYaw)), 1.0 * kDegRad) << s.t_s;
    for (int k = 0; k < kSurfaceCount; ++k) {
      ASSERT_LT(std::abs(s.basis.applied_rad[k]), 0.5 * limits.max_deflection_rad[k]) << s.t_s;
    }
  }
}

TEST_F(PaperRunTest, SurfacesMoveUntilAboutSixHundredSecondsThenSettle) {
  // The paper's timeline (Section 3.B.1): surfaces in steady state beyond 600 s.
  double last_move_s = 0.0;
  for (std::size_t k = 1; k < samples_->size(); ++k) {
    const auto& a = (*samples_)[k].basis.applied_rad;
    const auto& b = (*samples_)[k - 1].basis.applied_rad;
    for (int s = 0; s < kSurfaceCount; ++s) {
      if (std::abs(a[s] - b[s]) > 1e-5 * kDegRad) last_move_s = (*samples_)[k].t_s;
    }
  }
  EXPECT_GT(last_move_s, 540.0);
  EXPECT_LT(last_move_s, 650.0);
}

TEST_F(PaperRunTest, TotalSpeedIsConstant) {
  const double speed = PaperScenario().maneuver.speed_m_s;
  for (const Sample& s : *samples_) {
    ASSERT_NEAR(s.basis.nu.head<3>().norm(), speed, 1e-12);
    ASSERT_NEAR(s.real.nu.head<3>().norm(), speed, 1e-12);
  }
}

TEST_F(PaperRunTest, VehiclesAreBitIdenticalUntilTheFault) {
  for (const Sample& s : *samples_) {
    if (s.t_s > 250.0) break;
    ASSERT_EQ(s.basis.measured, s.real.measured) << s.t_s;
    ASSERT_EQ(s.basis.eta, s.real.eta) << s.t_s;
  }
  const Sample& after = (*samples_)[static_cast<std::size_t>(260.0 / 0.125)];
  EXPECT_NE(after.basis.eta(2), after.real.eta(2));
}

// Without noise the real loop is not stepped before its first fault: its samples are the basis
// loop's, and it starts from the basis loop's state. A zero-amplitude sensor (which adds exactly
// zero) keeps the real loop stepping from the start; every sample must be the same bit for bit,
// for a fault between samples, on a sample, at 0 s, two faults and no fault; and with a sample
// time of 0.1 s, a fault at t_5 + dt, which is an ulp below t_6 = 6 dt (the previous sample's end
// and the next sample's start disagree).
TEST(TwinSimulation, TheRealLoopFollowsTheBasisUntilTheFaultExactly) {
  ASSERT_LT(5 * 0.1 + 0.1, 6 * 0.1);
  const std::vector<std::pair<double, std::vector<Fault>>> cases = {
      {0.125, {{FaultKind::kSternPlaneJam, 250.06, std::nullopt}}},
      {0.125, {{FaultKind::kRudderJam, 125.0, std::nullopt}}},
      {0.125, {{FaultKind::kSternPlaneJam, 0.0, 3.0 * kDegRad}}},
      {0.125,
       {{FaultKind::kBowPlaneJam, 90.0, std::nullopt},
        {FaultKind::kRudderJam, 40.01, 2.0 * kDegRad}}},
      {0.125, {}},
      {0.1, {{FaultKind::kSternPlaneJam, 5 * 0.1 + 0.1, 3.0 * kDegRad}}}};
  for (const auto& [dt, faults] : cases) {
    Scenario mirrored = PaperScenario();
    mirrored.sample_time_s = dt;
    mirrored.maneuver.duration_s = 300.0;
    mirrored.faults = faults;
    Scenario stepped = mirrored;
    stepped.noise = {{MeasuredVariable::kPitch, NoiseDistribution::kUniform, 0.0, 0.0, 0.0}};
    const auto a = SimulateScenario(mirrored);
    const auto b = SimulateScenario(stepped);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
      const VehicleSample& x = a[k].real;
      const VehicleSample& y = b[k].real;
      ASSERT_TRUE(x.measured == y.measured && x.true_measured == y.true_measured && x.nu == y.nu &&
                  x.eta == y.eta && x.commanded_rad == y.commanded_rad &&
                  x.applied_rad == y.applied_rad)
          << faults.size() << " faults, dt " << dt << " s, sample " << k;
    }
  }
}

// A recovery switch before the first fault (here on a wrong diagnosis) also ends the mirror: the
// reconfigured autopilot takes over a real loop that has the basis loop's state.
TEST(TwinSimulation, ARecoveryScheduledBeforeTheFaultEndsTheMirrorExactly) {
  const auto real_samples = [](bool zero_sensor) {
    Scenario s = PaperScenario();
    s.maneuver.duration_s = 200.0;
    s.recovery.enabled = true;
    s.faults = {{FaultKind::kSternPlaneJam, 150.0, std::nullopt}};
    if (zero_sensor) {
      s.noise = {{MeasuredVariable::kPitch, NoiseDistribution::kUniform, 0.0, 0.0, 0.0}};
    }
    TwinSimulation twin(s);
    twin.ScheduleRecovery(FaultKind::kRudderJam, 100.0);
    std::vector<VehicleSample> out;
    while (!twin.done()) out.push_back(twin.Step().real);
    EXPECT_TRUE(twin.recovery_switch_t_s().has_value());
    return out;
  };
  const auto a = real_samples(false);
  const auto b = real_samples(true);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_TRUE(a[k].measured == b[k].measured && a[k].eta == b[k].eta &&
                a[k].commanded_rad == b[k].commanded_rad && a[k].applied_rad == b[k].applied_rad)
        << "sample " << k;
  }
}

TEST_F(PaperRunTest, JamHoldsTheSternPlaneAtItsAngleAtTheFaultTime) {
  const std::size_t fault_index = static_cast<std::size_t>(250.0 / 0.125);
  const double jammed = (*samples_)[fault_index - 1].real.applied_rad[Index(Surface::kSternPlane)];
  EXPECT_NE(jammed, 0.0);
  for (std::size_t k = fault_index; k < samples_->size(); ++k) {
    ASSERT_EQ((*samples_)[k].real.applied_rad[Index(Surface::kSternPlane)], jammed);
  }
  // The autopilot keeps commanding; only the surface is stuck.
  EXPECT_NE(samples_->back().real.commanded_rad[Index(Surface::kSternPlane)], jammed);
}

TEST(TwinSimulation, JamAtAGivenAngleWithinASample) {
  Scenario s = PaperScenario();
  s.maneuver.duration_s = 120.0;
  s.faults.push_back({FaultKind::kRudderJam, 100.0625, -2.0 * kDegRad});
  const auto samples = SimulateScenario(s);
  const std::size_t k = static_cast<std::size_t>(100.0 / 0.125);
  EXPECT_NE(samples[k].real.applied_rad[0], -2.0 * kDegRad);      // not yet at 100.0 s
  EXPECT_EQ(samples[k + 1].real.applied_rad[0], -2.0 * kDegRad);  // jammed by 100.125 s
  EXPECT_EQ(samples.back().real.applied_rad[0], -2.0 * kDegRad);
  EXPECT_EQ(samples[k].basis.eta, samples[k].real.eta);
  EXPECT_NE(samples[k + 1].basis.eta, samples[k + 1].real.eta);
}

Scenario NoisyScenario(std::uint64_t seed) {
  Scenario s = PaperScenario();
  s.maneuver.duration_s = 60.0;
  s.noise.push_back({MeasuredVariable::kDepth, NoiseDistribution::kUniform, 0.224 * kFt});
  s.noise_seed = seed;
  return s;
}

TEST(TwinSimulation, SeededNoiseIsReproducibleAndBounded) {
  const auto a = SimulateScenario(NoisyScenario(42));
  const auto b = SimulateScenario(NoisyScenario(42));
  const auto c = SimulateScenario(NoisyScenario(43));
  ASSERT_EQ(a.size(), b.size());
  bool differs_from_other_seed = false;
  double largest = 0.0, sum = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k].real.measured, b[k].real.measured);
    ASSERT_EQ(a[k].real.eta, b[k].real.eta);
    differs_from_other_seed |= a[k].real.measured(0) != c[k].real.measured(0);
    const double noise = a[k].real.measured(0) - a[k].real.true_measured(0);
    largest = std::max(largest, std::abs(noise));
    sum += noise;
    EXPECT_EQ(a[k].real.measured(1), a[k].real.true_measured(1));  // pitch is noise-free
    EXPECT_EQ(a[k].basis.measured, a[k].basis.true_measured);      // basis is noise-free
  }
  EXPECT_TRUE(differs_from_other_seed);
  EXPECT_LE(largest, 0.224 * kFt);
  EXPECT_GT(largest, 0.9 * 0.224 * kFt);
  EXPECT_NEAR(sum / a.size(), 0.0, 0.1 * 0.224 * kFt);
  // The noise reaches the controller, so the real vehicle's motion differs from the basis.
  EXPECT_NE(a.back().real.eta(2), a.back().basis.eta(2));
}

TEST(TwinSimulation, IntegrationConvergesToATighterTolerance) {
  Scenario loose = WithJam(FaultKind::kRudderJam, 200.0);
  loose.maneuver.duration_s = 300.0;
  Scenario tight = loose;
  tight.integrator.relative_tolerance = 1e-11;
  tight.integrator.absolute_tolerances *= 1e-4;
  const auto a = SimulateScenario(loose);
  const auto b = SimulateScenario(tight);
  double depth_error = 0.0, angle_error = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    depth_error = std::max(depth_error, std::abs(a[k].real.eta(2) - b[k].real.eta(2)));
    angle_error = std::max(
        angle_error, (a[k].real.eta.tail<3>() - b[k].real.eta.tail<3>()).cwiseAbs().maxCoeff());
  }
  // Documented accuracy of the default tolerances (README.md, "Integration").
  EXPECT_LT(depth_error, 1e-4);
  EXPECT_LT(angle_error, 1e-6);
  std::ostringstream errors;
  errors << std::scientific << depth_error << " m, " << angle_error << " rad";
  RecordProperty("max_depth_and_angle_error", errors.str());
}

TEST(TwinSimulation, BadScenariosAreRejectedWithTheField) {
  auto expect_rejected = [](Scenario s, const std::string& field) {
    try {
      TwinSimulation sim(s);
      ADD_FAILURE() << "accepted a scenario with a bad " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  Scenario s = PaperScenario();
  s.maneuver.duration_s = -5.0;
  expect_rejected(s, "maneuver.duration_s");
  s = PaperScenario();
  s.sample_time_s = std::nan("");
  expect_rejected(s, "sample_time_s");
  s = PaperScenario();
  s.vehicle_length_m = 1e6;
  expect_rejected(s, "vehicle.length_m");
  s = WithJam(FaultKind::kSternPlaneJam, 2000.0);
  expect_rejected(s, "faults[0].time_s");
  s = PaperScenario();
  s.faults.push_back({FaultKind::kSternPlaneJam, 10.0, 45.0 * kDegRad});
  expect_rejected(s, "faults[0].angle_rad");
  s = PaperScenario();
  s.noise.push_back({MeasuredVariable::kDepth, NoiseDistribution::kGaussian, -1.0});
  expect_rejected(s, "noise");
}

}  // namespace
}  // namespace subfdc::sim
