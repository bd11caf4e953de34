// Speed mode (b): the constant-U constraint and the reduced equations of motion.

#include <gtest/gtest.h>

#include <cmath>

#include "rng/xoshiro256.h"
#include "sim/constant_speed_vehicle.h"
#include "sim/linearization.h"
#include "sim/scenario.h"

namespace subfdc::sim {
namespace {

class ConstantSpeedVehicleTest : public ::testing::Test {
 protected:
  NpsAuvModel model_{ScaleToLength(NpsAuv2Definition(), 53.0)};
  BuoyancyErrorModel buoyancy_{60.0, 5e-6, 1e-8, 1e-10};
  ConstantSpeedVehicle vehicle_{model_, 6.2, buoyancy_, {}};

  ConstantSpeedState RandomState(rng::Xoshiro256StarStar& rng) {
    ConstantSpeedState x;
    auto uniform = [&](double half) { return half * (2.0 * rng.NextUniform() - 1.0); };
    x << uniform(0.5), uniform(0.5), uniform(0.01), uniform(0.01), uniform(0.01), uniform(100),
        uniform(100), 60 + uniform(50), uniform(0.1), uniform(0.1), uniform(3.0), uniform(0.3),
        uniform(0.3), uniform(0.3);
    return x;
  }
};

TEST_F(ConstantSpeedVehicleTest, SurgeSatisfiesTheSpeedConstraint) {
  rng::Xoshiro256StarStar rng(7);
  for (int k = 0; k < 100; ++k) {
    const ConstantSpeedState x = RandomState(rng);
    const Vector6 nu = vehicle_.BodyVelocity(x);
    EXPECT_NEAR(nu.head<3>().norm(), 6.2, 1e-12);
    EXPECT_GT(nu(0), 0.0);
  }
}

TEST_F(ConstantSpeedVehicleTest, AccelerationsSolveTheConstrainedEquations) {
  // The five kept rows of M nu_dot = tau hold with u_dot taken from d/dt(U^2) = 0, and the
  // total speed is then constant to first order: u u_dot + v v_dot + w w_dot = 0.
  rng::Xoshiro256StarStar rng(11);
  for (int k = 0; k < 50; ++k) {
    const ConstantSpeedState x = RandomState(rng);
    const ConstantSpeedState x_dot = vehicle_.Derivative(x, {});
    const Vector6 nu = vehicle_.BodyVelocity(x);
    Vector6 nu_dot;
    nu_dot << -(nu(1) * x_dot(kSway) + nu(2) * x_dot(kHeave)) / nu(0), x_dot.head<5>();
    const SurfaceDeflections d{x(kRudderState), x(kSternPlaneState), x(kBowPlaneState),
                               x(kBowPlaneState)};
    const Vector6 tau =
        model_.TotalForce(nu, EulerTrigonometry(x.segment<6>(kNorth)), d, PropellerState{},
                          buoyancy_.WeightMinusBuoyancy(x(kDown), model_.vehicle().weight_n));
    const Vector6 residual = model_.MassMatrix() * nu_dot - tau;
    EXPECT_LE(residual.tail<5>().cwiseAbs().maxCoeff(),
              1e-9 * tau.tail<5>().cwiseAbs().maxCoeff() + 1e-6);
    EXPECT_NEAR(nu.head<3>().dot(nu_dot.head<3>()), 0.0, 1e-12);
  }
}

TEST_F(ConstantSpeedVehicleTest, ImpossibleCrossFlowIsADomainError) {
  ConstantSpeedState x = ConstantSpeedVehicle::Level(60.0, 0.0);
  x(kSway) = 5.0;
  x(kHeave) = 5.0;
  EXPECT_THROW(vehicle_.Surge(x), std::domain_error);
}

TEST_F(ConstantSpeedVehicleTest, LevelFlightAtNeutralDepthIsAnEquilibrium) {
  const ConstantSpeedState x_dot = vehicle_.Derivative(ConstantSpeedVehicle::Level(60.0, 0.3), {});
  EXPECT_LE(x_dot.head<5>().cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(x_dot(kNorth), 6.2 * std::cos(0.3), 1e-12);
  EXPECT_NEAR(x_dot(kEast), 6.2 * std::sin(0.3), 1e-12);
}

TEST_F(ConstantSpeedVehicleTest, PlanesDecoupleAtStraightAndLevel) {
  const LinearizedPlanes planes = LinearizeStraightAndLevel(vehicle_, 60.0);
  EXPECT_LE(planes.cross_coupling, 1e-3);
  EXPECT_GT(planes.cross_coupling, 0.0);  // the products of inertia
  // Depth rate of the linearized kinematics: zdot = w - U theta.
  EXPECT_NEAR(planes.vertical.C(2, 0), 1.0, 1e-8);
  EXPECT_NEAR(planes.vertical.C(2, 3), -6.2, 1e-8);
  // Signs of the reference implementation: positive stern plane pitches the nose down
  // (q_dot < 0); positive rudder turns to port (r_dot < 0).
  EXPECT_LT(planes.vertical.B(1, 0), 0.0);
  EXPECT_LT(planes.horizontal.B(2, 0), 0.0);
}

}  // namespace
}  // namespace subfdc::sim
