#include "demo_data.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>

namespace subfdc::render::demo {
namespace {

constexpr double kFt = 0.3048;
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kSpeed_m_s = 12 * 0.514444;
constexpr double kStart_s = 10.0, kEnd_s = 560.0, kFault_s = 250.0, kDetect_s = 254.25;
constexpr double kStep_s = 0.125;

// Integral of a raised-cosine bell over [kStart_s, kEnd_s], normalized to go from 0 to 1.
double SmoothStep(double t) {
  const double tau = std::clamp((t - kStart_s) / (kEnd_s - kStart_s), 0.0, 1.0);
  return tau - std::sin(2 * std::numbers::pi * tau) / (2 * std::numbers::pi);
}
double SmoothRate(double t) {
  const double tau = (t - kStart_s) / (kEnd_s - kStart_s);
  if (tau < 0 || tau > 1) return 0.0;
  return (1 - std::cos(2 * std::numbers::pi * tau)) / (kEnd_s - kStart_s);
}

// A portable uniform deviate in [0, 1) (std::mt19937's sequence is fixed by the standard; the
// distributions are not, so they are not used).
class Uniform {
 public:
  explicit Uniform(std::uint32_t seed) : state_(seed) {}
  double operator()() {
    state_ = state_ * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state_ >> 11) / 9007199254740992.0;
  }

 private:
  std::uint64_t state_;
};

struct Motion {
  double depth_m, pitch, roll, yaw, rudder, stern, bow;
};

Motion Basis(double t) {
  const double dive_m = 400 * kFt;
  const double zdot = dive_m * SmoothRate(t);
  const double yaw_rate = 120 * kDeg * SmoothRate(t);
  Motion m;
  m.depth_m = 200 * kFt + dive_m * SmoothStep(t);
  m.pitch = -std::asin(zdot / kSpeed_m_s);
  m.yaw = 120 * kDeg * SmoothStep(t);
  m.roll = 4.0 * yaw_rate * 20;  // banks into the turn, about 1 degree at the peak
  m.rudder = -yaw_rate * 180;
  m.stern = 0.9 * m.pitch + 0.5 * kDeg * std::sin(t / 40);
  m.bow = -0.6 * m.pitch;
  return m;
}

// The real vehicle: identical to the basis until the stern plane jams at kFault_s, then the
// pitch and depth drift away from the reference.
Motion Real(double t) {
  Motion m = Basis(t);
  if (t > kFault_s) {
    const double dt = t - kFault_s;
    m.stern = Basis(kFault_s).stern;
    m.pitch += -1.5 * kDeg * (1 - std::exp(-dt / 30));
    m.depth_m += 0.02 * dt * dt / (1 + dt / 30);
    m.bow = std::clamp(m.bow + 0.002 * dt, -25 * kDeg, 25 * kDeg);
  }
  return m;
}

}  // namespace

TimeSeriesFigureData TimeSeries() {
  TimeSeriesFigureData d;
  for (double t = 0; t <= 700 + 1e-9; t += kStep_s) {
    d.t_s.push_back(t);
    for (auto [v, m] : {std::pair{&d.basis, Basis(t)}, std::pair{&d.real, Real(t)}}) {
      v->depth_m.push_back(m.depth_m);
      v->pitch_rad.push_back(m.pitch);
      v->roll_rad.push_back(m.roll);
      v->yaw_rad.push_back(m.yaw);
      v->rudder_rad.push_back(m.rudder);
      v->stern_plane_rad.push_back(m.stern);
      v->bow_plane_rad.push_back(m.bow);
    }
  }
  d.fault_time_s = kFault_s;
  d.detection_time_s = kDetect_s;
  d.title = "Basis and real vehicle, stern plane jam at 250 s (synthetic)";
  return d;
}

TrajectoryFigureData Trajectory() {
  TrajectoryFigureData d;
  double xb = 0, yb = 0, xr = 0, yr = 0;
  for (double t = 0; t <= 700 + 1e-9; t += kStep_s) {
    const Motion b = Basis(t), r = Real(t);
    d.basis.push_back({xb, yb, b.depth_m});
    d.real.push_back({xr, yr, r.depth_m});
    if (std::abs(t - kFault_s) < 1e-9) d.fault_point = d.real.back();
    if (std::abs(t - kDetect_s) < 1e-9) d.detection_point = d.real.back();
    xb += kSpeed_m_s * std::cos(b.yaw) * std::cos(b.pitch) * kStep_s;
    yb += kSpeed_m_s * std::sin(b.yaw) * std::cos(b.pitch) * kStep_s;
    xr += kSpeed_m_s * std::cos(r.yaw) * std::cos(r.pitch) * kStep_s;
    yr += kSpeed_m_s * std::sin(r.yaw) * std::cos(r.pitch) * kStep_s;
  }
  d.title = "Trajectory at 12 knots, stern plane jam at 250 s (synthetic)";
  return d;
}

StatisticsFigureData Statistics() {
  StatisticsFigureData d;
  Uniform u(7);
  // Eq. (6) with n_obsv = 17, n_var = 2, alpha = 0.05: 17 ln(T²_threshold), T²_threshold = 8.31.
  const double threshold = 17 * std::log(8.3125);
  GroupSeries vertical{"vertical plane (depth, pitch)", "stern plane jam", {}, {}, {}};
  GroupSeries horizontal{"horizontal plane (roll, yaw)", "rudder jam", {}, {}, {}};
  const double block_s = 17 * kStep_s;
  for (double t = block_s; t <= kDetect_s + 1e-9; t += block_s) {
    for (GroupSeries* g : {&vertical, &horizontal}) {
      double sum = 0;
      for (int i = 0; i < 17; ++i) sum += std::log(-2 * std::log(1 - u()) + 1e-12);
      if (g == &vertical && t > kFault_s) sum += 30 * (t - kFault_s);
      if (g == &horizontal && t > kFault_s) sum += 2 * (t - kFault_s);
      // A nearly steady basis block: T² collapses towards zero and ln makes it very negative.
      if (std::abs(t - 102) < 1.1) sum = -420;
      g->block_end_t_s.push_back(t);
      g->t2_sum.push_back(sum);
      g->threshold.push_back(threshold);
    }
  }
  d.groups = {vertical, horizontal};
  d.fault_time_s = kFault_s;
  d.detection_time_s = vertical.block_end_t_s.back();
  d.detected_class = "stern plane jam";
  d.title = "T²_{sum} per block, n_{var} = 2, n_{obsv} = 17, α = 0.05 (synthetic)";
  return d;
}

SweepFigureData Sweep() {
  SweepFigureData d;
  Uniform u(11);
  const double block_s = 17 * kStep_s;
  for (int k = 0; k <= 2200; ++k) {
    const double tf = 50 + 0.25 * k;
    // Detection at the end of the first or second block after the fault, later near the times
    // the stern plane reverses (310-320 s and 460-470 s in the paper).
    double delay = std::ceil(tf / block_s) * block_s - tf + block_s * (u() < 0.5 ? 1 : 0);
    const bool slow = (tf > 310 && tf < 320) || (tf > 460 && tf < 470);
    if (slow) delay += 4 + 6 * u();
    SweepRun run{tf, delay, SweepOutcome::kCorrect};
    if (slow && u() < 0.12) run.outcome = SweepOutcome::kMisclassified;
    if (tf > 461.5 && tf < 462.5) run = {tf, std::nullopt, SweepOutcome::kMissed};
    d.runs.push_back(run);
  }
  d.title = "Stern plane jams: detection delay against fault time (synthetic)";
  return d;
}

StudyFigureData Study() {
  StudyFigureData d;
  const double xs[] = {10, 15, 20, 25, 30, 40, 60};
  for (int n_var : {1, 2}) {
    for (double alpha : {0.05, 0.01}) {
      StudySeries s;
      char label[64];
      std::snprintf(label, sizeof label, "n_{var} = %d, α = %.2f", n_var, alpha);
      s.label = label;
      for (double x : xs) {
        const double block_s = (x + n_var) * kStep_s;
        // Detection after one or two blocks; the 99 % threshold needs a block more for the
        // short blocks at n_var = 1, as in the paper's Fig. 4.
        double blocks = n_var == 2 ? 1.0 : 2.0;
        if (n_var == 1 && alpha == 0.01 && x <= 25) blocks += 1.0;
        s.n_obsv_minus_n_var.push_back(x);
        s.detection_delay_s.push_back(blocks * block_s - 0.6);
      }
      d.series.push_back(s);
    }
  }
  d.title = "Stern plane jam at 250 s: detection delay against block length (synthetic)";
  return d;
}

}  // namespace subfdc::render::demo
