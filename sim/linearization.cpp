#include "sim/linearization.h"

#include <array>

namespace subfdc::sim {

namespace {

constexpr double kStep = 1e-6;  // Central-difference step, in each state's SI unit.

// Indices into ConstantSpeedState of each plane's states and inputs.
constexpr std::array<int, 4> kVerticalStates = {kHeave, kPitchRate, kDown, kPitch};
constexpr std::array<int, 2> kVerticalInputs = {kSternPlaneState, kBowPlaneState};
constexpr std::array<int, 5> kHorizontalStates = {kSway, kRollRate, kYawRate, kRoll, kYaw};
constexpr std::array<int, 1> kHorizontalInputs = {kRudderState};
constexpr std::array<MeasuredVariable, 4> kVerticalMeasured = {
    MeasuredVariable::kDepth, MeasuredVariable::kPitch, MeasuredVariable::kDepthRate,
    MeasuredVariable::kPitchRate};
constexpr std::array<MeasuredVariable, 4> kHorizontalMeasured = {
    MeasuredVariable::kRoll, MeasuredVariable::kYaw, MeasuredVariable::kRollRate,
    MeasuredVariable::kYawRate};

// The rows of d(state derivative)/dx in the order of ConstantSpeedState, and d(measured)/dx.
struct Jacobians {
  Eigen::Matrix<double, kConstantSpeedStateSize, kConstantSpeedStateSize> f;
  Eigen::Matrix<double, kMeasuredVariableCount, kConstantSpeedStateSize> h;
};

Jacobians Differentiate(const ConstantSpeedVehicle& vehicle, const ConstantSpeedState& x0) {
  const ActuatorInput hold{};  // No lag in the design model: surfaces are inputs.
  Jacobians j;
  for (int i = 0; i < kConstantSpeedStateSize; ++i) {
    ConstantSpeedState plus = x0, minus = x0;
    plus(i) += kStep;
    minus(i) -= kStep;
    j.f.col(i) = (vehicle.Derivative(plus, hold) - vehicle.Derivative(minus, hold)) / (2 * kStep);
    j.h.col(i) = (vehicle.Measure(plus) - vehicle.Measure(minus)) / (2 * kStep);
  }
  return j;
}

template <std::size_t N, std::size_t M>
PlaneLinearization Extract(const Jacobians& j, const std::array<int, N>& states,
                           const std::array<int, M>& inputs,
                           const std::array<MeasuredVariable, 4>& measured) {
  PlaneLinearization plane{Eigen::MatrixXd(N, N), Eigen::MatrixXd(N, M), Eigen::MatrixXd(4, N)};
  for (std::size_t r = 0; r < N; ++r) {
    for (std::size_t c = 0; c < N; ++c) plane.A(r, c) = j.f(states[r], states[c]);
    for (std::size_t c = 0; c < M; ++c) plane.B(r, c) = j.f(states[r], inputs[c]);
  }
  for (std::size_t r = 0; r < 4; ++r) {
    for (std::size_t c = 0; c < N; ++c) plane.C(r, c) = j.h(Index(measured[r]), states[c]);
  }
  return plane;
}

}  // namespace

LinearizedPlanes LinearizeStraightAndLevel(const ConstantSpeedVehicle& vehicle, double depth_m) {
  const Jacobians j = Differentiate(vehicle, ConstantSpeedVehicle::Level(depth_m, 0.0));
  LinearizedPlanes planes;
  planes.vertical = Extract(j, kVerticalStates, kVerticalInputs, kVerticalMeasured);
  planes.horizontal = Extract(j, kHorizontalStates, kHorizontalInputs, kHorizontalMeasured);
  auto coupling = [&](const auto& rows, const auto& cols) {
    double worst = 0.0;
    for (int r : rows)
      for (int c : cols) worst = std::max(worst, std::abs(j.f(r, c)));
    return worst;
  };
  const double in_plane = std::max({coupling(kVerticalStates, kVerticalStates),
                                    coupling(kVerticalStates, kVerticalInputs),
                                    coupling(kHorizontalStates, kHorizontalStates),
                                    coupling(kHorizontalStates, kHorizontalInputs)});
  planes.cross_coupling = std::max({coupling(kVerticalStates, kHorizontalStates),
                                    coupling(kVerticalStates, kHorizontalInputs),
                                    coupling(kHorizontalStates, kVerticalStates),
                                    coupling(kHorizontalStates, kVerticalInputs)}) /
                          in_plane;
  return planes;
}

}  // namespace subfdc::sim
