#pragma once
// Sea and gravity: the constants every force model of sim/ shares, and the depth-dependent
// weight-minus-buoyancy error of the paper (Section 3.A: "neutrally buoyant at the initial depth,
// and a cubic equation was used to compute the weight-buoyancy error as a function of depth").
// SI units throughout: m, kg, s, N.

namespace subfdc::sim {

/// Standard gravity [m/s^2] (ISO 80000-3; the NPS AUV II reference model uses 9.81).
inline constexpr double kGravity = 9.81;
/// Sea-water density [kg/m^3] at the surface, 35 PSU, ~15 C (Healey & Lienard 1993 use 1025).
inline constexpr double kSeaWaterDensity = 1025.0;

inline constexpr double kFeetToMeters = 0.3048;
inline constexpr double kKnotsToMetersPerSecond = 1852.0 / 3600.0;
inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDegToRad = kPi / 180.0;

/// Weight minus buoyancy as a cubic in the depth change dz = z - z_neutral [m], as a fraction of
/// the weight W so that one set of coefficients serves a vehicle of any size:
///   (W - B) / W = k1 dz + k2 dz^2 + k3 dz^3.
/// Positive means heavy (the vehicle sinks). Zero at the depth of neutral buoyancy by construction,
/// so the constant term is absent. Coefficients in 1/m, 1/m^2, 1/m^3.
struct BuoyancyErrorModel {
  double neutral_depth_m = 0.0;
  double k1_per_m = 0.0;
  double k2_per_m2 = 0.0;
  double k3_per_m3 = 0.0;

  /// W - B [N] at depth_m for a vehicle of weight weight_n [N].
  double WeightMinusBuoyancy(double depth_m, double weight_n) const {
    const double dz = depth_m - neutral_depth_m;
    return weight_n * dz * (k1_per_m + dz * (k2_per_m2 + dz * k3_per_m3));
  }
};

}  // namespace subfdc::sim
