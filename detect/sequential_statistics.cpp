#include "detect/sequential_statistics.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "validation/field_error.h"

namespace subfdc::detect {

std::string_view ChartKindName(ChartKind kind) {
  switch (kind) {
    case ChartKind::kMewma:
      return "mewma";
    case ChartKind::kMcusum:
      return "mcusum";
    case ChartKind::kWindowT2:
      return "window_t2";
  }
  return "unknown";
}

void ChartSettings::Validate() const {
  switch (kind) {
    case ChartKind::kMewma:
      if (!(lambda > 0.0 && lambda <= 1.0)) {
        throw FieldError({"lambda"}, "ChartSettings.lambda = " + std::to_string(lambda) +
                                         ": must lie in (0, 1]");
      }
      return;
    case ChartKind::kMcusum:
      if (!(reference >= 0.0) || !std::isfinite(reference)) {
        throw FieldError({"reference"}, "ChartSettings.reference = " + std::to_string(reference) +
                                            ": must be finite and >= 0");
      }
      return;
    case ChartKind::kWindowT2:
      if (window < 1) {
        throw FieldError({"window"},
                         "ChartSettings.window = " + std::to_string(window) + ": must be >= 1");
      }
      return;
  }
  throw FieldError({"kind"}, "ChartSettings.kind is not a chart kind");
}

SequentialChart::SequentialChart(ChartSettings settings, int channels) : settings_(settings) {
  settings_.Validate();
  if (channels < 1) {
    throw std::invalid_argument("SequentialChart: channels = " + std::to_string(channels) +
                                ": must be >= 1");
  }
  state_ = Eigen::VectorXd::Zero(channels);
  if (settings_.kind == ChartKind::kWindowT2) {
    window_ = Eigen::MatrixXd::Zero(channels, settings_.window);
  }
}

void SequentialChart::Reset() {
  state_.setZero();
  window_.setZero();
  decay_power_ = 1.0;
  samples_ = 0;
}

double SequentialChart::Update(const Eigen::VectorXd& z) {
  ++samples_;
  switch (settings_.kind) {
    case ChartKind::kMewma: {
      const double lambda = settings_.lambda;
      state_ = lambda * z + (1.0 - lambda) * state_;
      decay_power_ *= (1.0 - lambda) * (1.0 - lambda);
      const double variance = lambda / (2.0 - lambda) * (1.0 - decay_power_);
      return state_.squaredNorm() / variance;
    }
    case ChartKind::kMcusum: {
      state_ += z;
      const double c = state_.norm();
      if (c <= settings_.reference) {
        state_.setZero();
        return 0.0;
      }
      state_ *= 1.0 - settings_.reference / c;
      return c - settings_.reference;
    }
    case ChartKind::kWindowT2: {
      const auto slot = static_cast<Eigen::Index>((samples_ - 1) % settings_.window);
      state_ += z - window_.col(slot);
      window_.col(slot) = z;
      const double n = static_cast<double>(std::min<long>(samples_, settings_.window));
      return state_.squaredNorm() / n;
    }
  }
  return 0.0;
}

}  // namespace subfdc::detect
