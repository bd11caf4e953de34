#include "sim/model_mismatch.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "rng/xoshiro256.h"
#include "validation/field_error.h"

namespace subfdc::sim {

namespace {

void RequireWithin(const char* member, double value, double lo, double hi) {
  if (!std::isfinite(value) || value < lo || value > hi) {
    throw FieldError({member}, "model_mismatch." + std::string(member) + " = " +
                                   std::to_string(value) + ": must lie in [" + std::to_string(lo) +
                                   ", " + std::to_string(hi) + "]");
  }
}

}  // namespace

void ModelMismatch::Validate() const {
  RequireWithin("coefficient_fraction", coefficient_fraction, 0.0, kMaxCoefficientFraction);
  RequireWithin("weight_offset_fraction", weight_offset_fraction, -kMaxWeightOffsetFraction,
                kMaxWeightOffsetFraction);
}

std::uint64_t ModelMismatchSeed(const ModelMismatch& mismatch, std::uint64_t noise_seed) {
  return mismatch.seed ? *mismatch.seed : rng::DeriveSeed(noise_seed, kModelMismatchStreamTag);
}

VehicleDefinition MismatchedDefinition(const VehicleDefinition& nominal,
                                       const ModelMismatch& mismatch, std::uint64_t seed) {
  mismatch.Validate();
  VehicleDefinition real = nominal;
  if (!mismatch.active()) return real;
  rng::Xoshiro256StarStar stream(seed);
  for (const auto& f : HydrodynamicDerivativeFields()) {
    const double e = mismatch.coefficient_fraction * (2.0 * stream.NextUniform() - 1.0);
    real.hydro.*f.field *= 1.0 + e;
  }
  real.buoyancy_n -= mismatch.weight_offset_fraction * real.weight_n;
  return real;
}

}  // namespace subfdc::sim
