#pragma once
// Model error between the basis and the real vehicle. The basis vehicle and the autopilot design
// use the nominal vehicle definition (the designer's model); the real vehicle flies a perturbed
// one: every hydrodynamic derivative c of HydrodynamicDerivatives becomes c (1 + e_c), e_c drawn
// uniformly in [-p, p] per derivative, and its weight minus buoyancy gains a constant fraction f
// of its weight (buoyancy B becomes B - f W, acting at the centre of buoyancy: f > 0 is heavy).
// With p = 0 and f = 0 the real vehicle is the nominal one, bit for bit.

#include <cstdint>
#include <optional>

#include "sim/vehicle_definition.h"

namespace subfdc::sim {

/// Bounds of ModelMismatch's fields.
inline constexpr double kMaxCoefficientFraction = 0.5;
inline constexpr double kMaxWeightOffsetFraction = 0.01;
/// The tag of the model-mismatch stream within a run's seed (rng::DeriveSeed).
inline constexpr std::uint64_t kModelMismatchStreamTag = 2;

struct ModelMismatch {
  double coefficient_fraction = 0.0;  ///< p, in [0, kMaxCoefficientFraction].
  double weight_offset_fraction =
      0.0;  ///< f = (W - B) offset / W, |f| <= kMaxWeightOffsetFraction.
  /// Seed of the draws of e_c. Absent: derived from the run's noise seed, so each seed of a
  /// campaign flies a different real vehicle; given: the same real vehicle under every noise seed.
  std::optional<std::uint64_t> seed;

  bool active() const { return coefficient_fraction != 0.0 || weight_offset_fraction != 0.0; }
  /// Throws FieldError naming the field (model_mismatch.coefficient_fraction, ...), its value and
  /// the rule; the path is {"coefficient_fraction"} or {"weight_offset_fraction"}.
  void Validate() const;
  bool operator==(const ModelMismatch&) const = default;
};

/// The seed of the e_c draws of a run: mismatch.seed, or DeriveSeed(noise_seed,
/// kModelMismatchStreamTag) when it is absent.
std::uint64_t ModelMismatchSeed(const ModelMismatch& mismatch, std::uint64_t noise_seed);

/// The real vehicle's definition: `nominal` with each derivative of HydrodynamicDerivativeFields()
/// multiplied by (1 + p (2 u_k - 1)), u_k the k-th uniform on [0, 1) of a xoshiro256** stream
/// seeded with `seed` (one draw per derivative in that order, zero derivatives included), and
/// buoyancy_n reduced by f weight_n. Returns `nominal` unchanged when !mismatch.active(). Throws
/// std::invalid_argument as ModelMismatch::Validate.
VehicleDefinition MismatchedDefinition(const VehicleDefinition& nominal,
                                       const ModelMismatch& mismatch, std::uint64_t seed);

}  // namespace subfdc::sim
