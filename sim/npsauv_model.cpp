#include "sim/npsauv_model.h"

namespace subfdc::sim {

namespace {

Eigen::Matrix3d Skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d s;
  s << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return s;
}

}  // namespace

NpsAuvModel::NpsAuvModel(const VehicleDefinition& vehicle, double water_density_kg_m3,
                         double gravity_m_s2)
    : vehicle_(vehicle), rho_(water_density_kg_m3), gravity_(gravity_m_s2) {
  vehicle_.Validate();
  const double L = vehicle_.length_m;
  mass_kg_ = vehicle_.weight_n / gravity_;
  r2_ = 0.5 * rho_ * L * L;
  r3_ = r2_ * L;
  r4_ = r3_ * L;
  r5_ = r4_ * L;

  const auto& v = vehicle_;
  const Eigen::Vector3d r_g(v.x_g_m, v.y_g_m, v.z_g_m);
  Eigen::Matrix3d inertia;
  inertia << v.i_x_kgm2, -v.i_xy_kgm2, -v.i_xz_kgm2,  //
      -v.i_xy_kgm2, v.i_y_kgm2, -v.i_yz_kgm2,         //
      -v.i_xz_kgm2, -v.i_yz_kgm2, v.i_z_kgm2;
  Matrix6 rigid_body;
  rigid_body << mass_kg_ * Eigen::Matrix3d::Identity(), -mass_kg_ * Skew(r_g), mass_kg_ * Skew(r_g),
      inertia;

  const auto& h = v.hydro;
  Matrix6 added;  // Non-dimensional, then scaled by rho/2 L^3 T M T with T = diag(1,1,1,L,L,L).
  added << h.Xudot, 0, 0, 0, 0, 0,         //
      0, h.Yvdot, 0, h.Ypdot, 0, h.Yrdot,  //
      0, 0, h.Zwdot, 0, h.Zqdot, 0,        //
      0, h.Kvdot, 0, h.Kpdot, 0, h.Krdot,  //
      0, 0, h.Mwdot, 0, h.Mqdot, 0,        //
      0, h.Nvdot, 0, h.Npdot, 0, h.Nrdot;
  const Eigen::DiagonalMatrix<double, 6> t(1.0, 1.0, 1.0, L, L, L);
  mass_matrix_ = rigid_body - r3_ * (t * added * t);
  mass_lu_.compute(mass_matrix_);

  const double dx = L / v.strip_count;
  for (int i = 0; i <= v.strip_count; ++i) stations_m_.push_back(-L / 2.0 + i * dx);
  cross_flow_y_coefficient_ = v.cd_y * v.mean_height_m;
  cross_flow_z_coefficient_ = v.cd_z * v.mean_breadth_m;
}

}  // namespace subfdc::sim
