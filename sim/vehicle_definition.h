#pragma once
// The vehicle definition: every coefficient of the NPS AUV II model, read from a data file
// (sim/data/npsauv2.vehicle names the source of each group), and its geometric scaling to any
// length. SI units; hydrodynamic derivatives non-dimensional in the prime system of
// Healey & Lienard (1993).

#include <span>
#include <string>
#include <string_view>

namespace subfdc::sim {

/// Non-dimensional hydrodynamic derivatives of Healey & Lienard (1993), Table I. Names follow the
/// paper: X_uq is `Xuq`; `db2` is one bow plane (there are two, port and starboard); a trailing `n`
/// marks a propeller-induced term multiplied by epsilon(n, u).
struct HydrodynamicDerivatives {
  // Surge.
  double Xpp, Xqq, Xrr, Xpr, Xudot, Xwq, Xvp, Xvr, Xqds, Xqdb2, Xrdr, Xvv, Xww, Xvdr, Xwds, Xwdb2,
      Xdsds, Xdrdr, Xqdsn, Xwdsn, Xdsdsn;
  // Sway.
  double Ypdot, Yrdot, Ypq, Yqr, Yvdot, Yp, Yr, Yvq, Ywp, Ywr, Yv, Yvw, Ydr;
  // Heave.
  double Zqdot, Zpp, Zpr, Zrr, Zwdot, Zq, Zvp, Zvr, Zw, Zvv, Zds, Zdb2, Zqn, Zwn, Zdsn;
  // Roll.
  double Kpdot, Krdot, Kpq, Kqr, Kvdot, Kp, Kr, Kvq, Kwp, Kwr, Kv, Kvw, Kdb2, Kpn, Kprop;
  // Pitch.
  double Mqdot, Mpp, Mpr, Mrr, Mwdot, Muq, Mvp, Mvr, Muw, Mvv, Mds, Mdb2, Mqn, Mwn, Mdsn;
  // Yaw.
  double Npdot, Nrdot, Npq, Nqr, Nvdot, Np, Nr, Nvq, Nwp, Nwr, Nv, Nvw, Ndr, Nprop;
};

/// One hydrodynamic derivative: its key in a vehicle definition file (the paper's name) and its
/// member of HydrodynamicDerivatives.
struct HydrodynamicDerivativeField {
  const char* key;
  double HydrodynamicDerivatives::*field;
};

/// Every member of HydrodynamicDerivatives once, in the order of its declaration (surge, sway,
/// heave, roll, pitch, yaw): 93 entries.
std::span<const HydrodynamicDerivativeField> HydrodynamicDerivativeFields();

/// A vehicle's rigid body, hull and propeller at one length. Invariants (checked by
/// `Validate`): length, weight, buoyancy, the principal inertias and the strip count are
/// positive; every value is finite.
struct VehicleDefinition {
  std::string name;
  double length_m;
  double weight_n;
  double buoyancy_n;
  double x_g_m, y_g_m, z_g_m;  ///< Centre of gravity in the body frame (origin at CB).
  double x_b_m, y_b_m, z_b_m;  ///< Centre of buoyancy in the body frame.
  double i_x_kgm2, i_y_kgm2, i_z_kgm2;
  double i_xy_kgm2, i_yz_kgm2, i_xz_kgm2;
  double cd_y, cd_z;                     ///< Cross-flow drag coefficients, sway and heave.
  double mean_height_m, mean_breadth_m;  ///< Hull section size used by the cross-flow integral.
  int strip_count;                       ///< Strips of the cross-flow integral (stations - 1).
  double cd0;                            ///< Hull drag coefficient of the propeller model.
  double prop_advance_coefficient;       ///< eta = coefficient * n[rad/s] / u[m/s].
  double prop_thrust_coefficient;        ///< Ct = coefficient * L^2 * |eta| eta / 2.
  HydrodynamicDerivatives hydro;

  /// Throws FieldError naming the first field that breaks an invariant (path {"length_m"},
  /// {"hydro", "x_uu"}: the key of the vehicle file).
  void Validate() const;
};

/// Parses the `key = value` text of a vehicle definition file. `source_name` labels errors
/// ("npsauv2.vehicle:17: ..."). Throws std::invalid_argument for a malformed line, an unknown,
/// duplicate or missing key, or a value that is not a finite number.
VehicleDefinition ParseVehicleDefinition(std::string_view text, std::string_view source_name);

/// The NPS AUV II at its own length (5.3 m), from the data file compiled into the library.
const VehicleDefinition& NpsAuv2Definition();

/// A geometrically similar vehicle of `length_m`: with s = length_m / L0, weight and buoyancy
/// scale by s^3, inertias by s^5, every length by s; non-dimensional derivatives are unchanged.
/// The propeller's advance coefficient scales by s (diameter ~ L), so the same n * L gives the
/// same advance ratio. Throws std::invalid_argument unless length_m is finite and positive.
VehicleDefinition ScaleToLength(const VehicleDefinition& vehicle, double length_m);

}  // namespace subfdc::sim
