#pragma once

#include <Eigen/Dense>
#include <cstdint>

#include "rng/xoshiro256.h"

namespace subfdc::detect {

using rng::StandardNormal;
using rng::Xoshiro256StarStar;

/// A rows x cols matrix of independent standard normal draws, filled row by row.
Eigen::MatrixXd RandomNormalMatrix(Eigen::Index rows, Eigen::Index cols, Xoshiro256StarStar& rng);

}  // namespace subfdc::detect
