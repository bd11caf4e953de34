#pragma once
// The definitions of NpsAuvModel's force terms and kinematics and of EulerTrigonometry's
// constructor, included by sim/npsauv_model.h. They are inline so that a vehicle's right-hand
// side, which calls every one of them, compiles into one function: out of line, each term was a
// call that returned its six forces through memory, 10-15 % of a right-hand side
// (docs/performance.md#one-function-for-the-right-hand-side-2026-12-21). Inlining keeps every
// operation and its order (no fast-math, and no FMA to contract into on the x86-64 target:
// sim/CMakeLists.txt), so the bits are those of the calls. It includes sim/npsauv_model.h itself
// only so that it reads alone.

#include <cmath>

#include "sim/npsauv_model.h"

namespace subfdc::sim {

inline EulerTrigonometry::EulerTrigonometry(double roll_rad, double pitch_rad, double yaw_rad)
    : cos_roll(std::cos(roll_rad)),
      sin_roll(std::sin(roll_rad)),
      cos_pitch(std::cos(pitch_rad)),
      sin_pitch(std::sin(pitch_rad)),
      cos_yaw(std::cos(yaw_rad)),
      sin_yaw(std::sin(yaw_rad)) {}

inline Vector6 NpsAuvModel::RigidBodyCoriolis(const Vector6& nu) const {
  const double u = nu(0), v = nu(1), w = nu(2), p = nu(3), q = nu(4), r = nu(5);
  const auto& b = vehicle_;
  const double m = mass_kg_, xg = b.x_g_m, yg = b.y_g_m, zg = b.z_g_m;
  Vector6 tau;
  tau(0) = m * (v * r - w * q + xg * (q * q + r * r) - yg * p * q - zg * p * r);
  tau(1) = -m * (u * r - w * p + xg * p * q - yg * (p * p + r * r) + zg * q * r);
  tau(2) = m * (v * p - u * q + xg * p * r + yg * q * r - zg * (p * p + q * q));
  tau(3) = (b.i_y_kgm2 - b.i_z_kgm2) * q * r - b.i_xy_kgm2 * p * r - (r * r - q * q) * b.i_yz_kgm2 +
           b.i_xz_kgm2 * p * q - m * (yg * (v * p - u * q) - zg * (u * r - w * p));
  tau(4) = -(b.i_z_kgm2 - b.i_x_kgm2) * p * r + b.i_xy_kgm2 * q * r - b.i_yz_kgm2 * p * q -
           (p * p - r * r) * b.i_xz_kgm2 + m * (xg * (v * p - u * q) - zg * (w * q - v * r));
  tau(5) = (b.i_x_kgm2 - b.i_y_kgm2) * p * q + (p * p - q * q) * b.i_xy_kgm2 + b.i_yz_kgm2 * p * r -
           b.i_xz_kgm2 * q * r - m * (xg * (u * r - w * p) - yg * (w * q - v * r));
  return tau;
}

inline Vector6 NpsAuvModel::HydrodynamicForces(const Vector6& nu) const {
  const double u = nu(0), v = nu(1), w = nu(2), p = nu(3), q = nu(4), r = nu(5);
  const auto& h = vehicle_.hydro;
  Vector6 tau;
  tau(0) = r2_ * (h.Xvv * v * v + h.Xww * w * w) +
           r3_ * (h.Xvr * v * r + h.Xwq * w * q + h.Xvp * v * p) +
           r4_ * (h.Xqq * q * q + h.Xrr * r * r + h.Xpr * p * r + h.Xpp * p * p);
  tau(1) = r2_ * (h.Yv * u * v + h.Yvw * v * w) +
           r3_ * (h.Yp * u * p + h.Yr * u * r + h.Yvq * v * q + h.Ywp * w * p + h.Ywr * w * r) +
           r4_ * (h.Ypq * p * q + h.Yqr * q * r);
  tau(2) = r2_ * (h.Zw * w * u + h.Zvv * v * v) +
           r3_ * (h.Zq * u * q + h.Zvp * v * p + h.Zvr * v * r) +
           r4_ * (h.Zpp * p * p + h.Zpr * p * r + h.Zrr * r * r);
  tau(3) = r3_ * (h.Kv * u * v + h.Kvw * v * w) +
           r4_ * (h.Kp * u * p + h.Kr * u * r + h.Kvq * v * q + h.Kwp * w * p + h.Kwr * w * r) +
           r5_ * (h.Kpq * p * q + h.Kqr * q * r);
  tau(4) = r3_ * (h.Muw * u * w + h.Mvv * v * v) +
           r4_ * (h.Muq * u * q + h.Mvp * v * p + h.Mvr * v * r) +
           r5_ * (h.Mpp * p * p + h.Mpr * p * r + h.Mrr * r * r);
  tau(5) = r3_ * (h.Nv * u * v + h.Nvw * v * w) +
           r4_ * (h.Np * u * p + h.Nr * u * r + h.Nvq * v * q + h.Nwp * w * p + h.Nwr * w * r) +
           r5_ * (h.Npq * p * q + h.Nqr * q * r);
  return tau;
}

inline Vector6 NpsAuvModel::SurfaceForces(const Vector6& nu, const SurfaceDeflections& d) const {
  const double u = nu(0), v = nu(1), w = nu(2), q = nu(4), r = nu(5);
  const auto& h = vehicle_.hydro;
  const double dr = d.rudder_rad, ds = d.stern_plane_rad;
  const double db = d.bow_plane_port_rad + d.bow_plane_starboard_rad;
  const double uu = u * u;
  Vector6 tau;
  tau(0) = r3_ * (h.Xrdr * u * r * dr + (h.Xqds * ds + h.Xqdb2 * db) * u * q) +
           r2_ * (h.Xvdr * u * v * dr + (h.Xwds * ds + h.Xwdb2 * db) * u * w +
                  (h.Xdsds * ds * ds + h.Xdrdr * dr * dr) * uu);
  tau(1) = r2_ * h.Ydr * uu * dr;
  tau(2) = r2_ * uu * (h.Zds * ds + h.Zdb2 * db);
  tau(3) = r3_ * uu * h.Kdb2 * db;
  tau(4) = r3_ * uu * (h.Mds * ds + h.Mdb2 * db);
  tau(5) = r3_ * uu * h.Ndr * dr;
  return tau;
}

inline PropellerState NpsAuvModel::Propeller(double u, double n_rad_s) const {
  // The small offsets keep the reference's formulas finite at u = 0; they match npsauv.m.
  constexpr double kSpeedOffset = 1e-10;
  const auto& b = vehicle_;
  const double L = b.length_m;
  const double eta = b.prop_advance_coefficient * n_rad_s / (u + kSpeedOffset);
  const double ct = b.prop_thrust_coefficient * L * L * std::abs(eta) * eta / 2.0;
  const double ct_design = b.prop_thrust_coefficient * L * L / 2.0;
  PropellerState state;
  state.surge_coefficient = b.cd0 * (std::abs(eta) * eta - 1.0);
  state.epsilon = -1.0 + Sign(n_rad_s) / Sign(u + kSpeedOffset) * (std::sqrt(ct + 1.0) - 1.0) /
                             (std::sqrt(ct_design + 1.0) - 1.0 + kSpeedOffset);
  return state;
}

inline Vector6 NpsAuvModel::PropulsionForces(const Vector6& nu, const SurfaceDeflections& d,
                                             const PropellerState& propeller) const {
  const double u = nu(0), w = nu(2), p = nu(3), q = nu(4);
  const auto& h = vehicle_.hydro;
  const double ds = d.stern_plane_rad, uu = u * u, eps = propeller.epsilon;
  Vector6 tau;
  if (eps == 0.0 && propeller.surge_coefficient == 0.0) {
    // At the design advance ratio (the constant-speed model) every term but the propeller's
    // torque and yaw moment is a product with zero; skipping them leaves every sum of finite
    // terms as it was (up to the sign of a zero sum).
    tau << 0.0, 0.0, 0.0, r3_ * uu * u * h.Kprop, 0.0, r3_ * uu * h.Nprop;
    return tau;
  }
  tau(0) = r3_ * h.Xqdsn * u * q * ds * eps +
           r2_ * (h.Xwdsn * u * w * ds + h.Xdsdsn * uu * ds * ds) * eps +
           r2_ * uu * propeller.surge_coefficient;
  tau(1) = 0.0;
  tau(2) = r3_ * h.Zqn * u * q * eps + r2_ * (h.Zwn * u * w + h.Zdsn * uu * ds) * eps;
  tau(3) = r4_ * h.Kpn * u * p * eps + r3_ * uu * u * h.Kprop;
  tau(4) = r4_ * h.Mqn * u * q * eps + r3_ * (h.Mwn * w * u + h.Mdsn * uu * ds) * eps;
  tau(5) = r3_ * uu * h.Nprop;
  return tau;
}

inline Vector6 NpsAuvModel::CrossFlowDrag(const Vector6& nu) const {
  // As in the reference: the integrand is summed at strip_count + 1 stations, each weighted
  // L / strip_count, and the pitch moment takes the local heave velocity as w + x q.
  //
  // A square root and a division per station are this loop's costliest instructions, so the
  // stations go two at a time through Eigen's packet arithmetic (one sqrtpd and one divpd per pair
  // with SSE2). Each station's operations are the scalar formula's, in its order, and the sums are
  // taken station by station as before: the result is the scalar loop's, bit for bit.
  const double v = nu(1), w = nu(2), q = nu(4), r = nu(5);
  const double c_y = cross_flow_y_coefficient_, c_z = cross_flow_z_coefficient_;
  double cy = 0.0, cz = 0.0, cm = 0.0, cn = 0.0;
  const auto add_station = [&](double drag_per_flow, double v_local, double w_local, double x,
                               double w_pitch) {
    cy += drag_per_flow * v_local;
    cz += drag_per_flow * w_local;
    cm += drag_per_flow * w_pitch * x;
    cn += drag_per_flow * v_local * x;
  };
  const std::size_t count = stations_m_.size();
  std::size_t i = 0;
  for (; i + 1 < count; i += 2) {
    const Eigen::Array2d x = Eigen::Map<const Eigen::Array2d>(&stations_m_[i]);
    const Eigen::Array2d v_local = v + x * r;
    const Eigen::Array2d w_local = w - x * q;
    const Eigen::Array2d flow = (v_local * v_local + w_local * w_local).sqrt() + kCrossFlowOffset;
    const Eigen::Array2d drag = c_y * v_local * v_local + c_z * w_local * w_local;
    const Eigen::Array2d drag_per_flow = drag / flow;
    const Eigen::Array2d w_pitch = w + x * q;
    add_station(drag_per_flow(0), v_local(0), w_local(0), x(0), w_pitch(0));
    add_station(drag_per_flow(1), v_local(1), w_local(1), x(1), w_pitch(1));
  }
  for (; i < count; ++i) {
    const double x = stations_m_[i];
    const double v_local = v + x * r;
    const double w_local = w - x * q;
    const double flow = std::sqrt(v_local * v_local + w_local * w_local) + kCrossFlowOffset;
    const double drag = c_y * v_local * v_local + c_z * w_local * w_local;
    add_station(drag / flow, v_local, w_local, x, w + x * q);
  }
  // The strip width dx is common to every station's weight.
  const double dx = vehicle_.length_m / vehicle_.strip_count;
  cy *= dx;
  cz *= dx;
  cm *= dx;
  cn *= dx;
  const double half_rho = rho_ / 2.0;
  Vector6 tau;
  tau << 0.0, -half_rho * cy, -half_rho * cz, 0.0, -half_rho * cm, -half_rho * cn;
  return tau;
}

inline Vector6 NpsAuvModel::Restoring(double weight, double buoyancy,
                                      const EulerTrigonometry& angles) const {
  const auto& b = vehicle_;
  const double sth = angles.sin_pitch, cth = angles.cos_pitch;
  const double sphi = angles.sin_roll, cphi = angles.cos_roll;
  const double xw = b.x_g_m * weight - b.x_b_m * buoyancy;
  const double yw = b.y_g_m * weight - b.y_b_m * buoyancy;
  const double zw = b.z_g_m * weight - b.z_b_m * buoyancy;
  const double net = weight - buoyancy;
  Vector6 g;
  g << net * sth, -net * cth * sphi, -net * cth * cphi, -yw * cth * cphi + zw * cth * sphi,
      zw * sth + xw * cth * cphi, -xw * cth * sphi - yw * sth;
  return -g;
}

inline Vector6 NpsAuvModel::TotalForce(const Vector6& nu, const EulerTrigonometry& angles,
                                       const SurfaceDeflections& delta,
                                       const PropellerState& propeller,
                                       double weight_minus_buoyancy_n) const {
  const double weight = vehicle_.weight_n;
  const double buoyancy = vehicle_.buoyancy_n - weight_minus_buoyancy_n;
  return SurfaceForces(nu, delta) + PropulsionForces(nu, delta, propeller) + RigidBodyCoriolis(nu) +
         HydrodynamicForces(nu) + CrossFlowDrag(nu) + Restoring(weight, buoyancy, angles);
}

inline Vector6 NpsAuvModel::Kinematics(const EulerTrigonometry& angles, const Vector6& nu) {
  // J(eta) nu row by row. Each row groups its three products as Eigen's 3 x 3 matrix-vector
  // product did when this was one (SSE2: rows 0 and 1 (a + b) + c, row 2 a + (b + c)), so that
  // writing it out moved no trajectory by a bit; the zero entries of the angular block are left
  // out (0 p + y is y for a finite p, up to the sign of a zero y).
  const double cphi = angles.cos_roll, sphi = angles.sin_roll;
  const double cth = angles.cos_pitch, sth = angles.sin_pitch;
  const double cpsi = angles.cos_yaw, spsi = angles.sin_yaw;
  const double u = nu(0), v = nu(1), w = nu(2), p = nu(3), q = nu(4), r = nu(5);
  Vector6 eta_dot;
  eta_dot(0) = (cpsi * cth * u + (-spsi * cphi + cpsi * sth * sphi) * v) +
               (spsi * sphi + cpsi * cphi * sth) * w;
  eta_dot(1) = (spsi * cth * u + (cpsi * cphi + sphi * sth * spsi) * v) +
               (-cpsi * sphi + sth * spsi * cphi) * w;
  eta_dot(2) = DepthRate(angles, nu);
  eta_dot(3) = (p + sphi * sth / cth * q) + cphi * sth / cth * r;
  eta_dot(4) = cphi * q + -sphi * r;
  eta_dot(5) = sphi / cth * q + cphi / cth * r;
  return eta_dot;
}

inline double NpsAuvModel::DepthRate(const EulerTrigonometry& angles, const Vector6& nu) {
  const double cth = angles.cos_pitch;
  return -angles.sin_pitch * nu(0) +
         (cth * angles.sin_roll * nu(1) + cth * angles.cos_roll * nu(2));
}

}  // namespace subfdc::sim
