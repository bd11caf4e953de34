#include "experiment/residual_detection.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <mutex>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "experiment/command_following_twin.h"
#include "experiment/parallel_for.h"
#include "experiment/real_vehicle.h"
#include "validation/field_error.h"

namespace subfdc::experiment {

std::string_view ResidualSourceName(ResidualSource source) {
  return source == ResidualSource::kClosedLoopTwin ? "closed_loop_twin" : "command_following_twin";
}

std::vector<ResidualMethod> DefaultResidualMethods() {
  using detect::ChartKind;
  using detect::WhiteningForm;
  detect::ChartSettings mewma;
  mewma.kind = ChartKind::kMewma;
  detect::ChartSettings mcusum;
  mcusum.kind = ChartKind::kMcusum;
  detect::ChartSettings window;
  window.kind = ChartKind::kWindowT2;
  detect::ChartSettings slow_mewma = mewma;
  slow_mewma.lambda = 0.01;
  constexpr auto kClosed = ResidualSource::kClosedLoopTwin;
  constexpr auto kFollowing = ResidualSource::kCommandFollowingTwin;
  constexpr auto kInnovation = WhiteningForm::kInnovation;
  return {{"closed_loop_mewma", kClosed, kInnovation, mewma},
          {"closed_loop_mcusum", kClosed, kInnovation, mcusum},
          {"closed_loop_window_t2", kClosed, kInnovation, window},
          {"closed_loop_static_mewma", kClosed, WhiteningForm::kStatic, mewma},
          {"command_following_mewma", kFollowing, kInnovation, mewma},
          {"command_following_mcusum", kFollowing, kInnovation, mcusum},
          {"command_following_window_t2", kFollowing, kInnovation, window},
          {"closed_loop_run_effects_mewma", kClosed, kInnovation, slow_mewma, true},
          {"command_following_run_effects_mewma", kFollowing, kInnovation, mewma, true}};
}

void SignatureSettings::Validate() const {
  if (!(step_s > 0.0) || !std::isfinite(step_s)) {
    throw FieldError({"step_s"}, "SignatureSettings.step_s = " + std::to_string(step_s) +
                                     ": must be finite and > 0");
  }
  if (!(search_s >= 0.0 && search_s <= 600.0)) {
    throw FieldError({"search_s"}, "SignatureSettings.search_s = " + std::to_string(search_s) +
                                       ": must lie in [0, 600]");
  }
  if (search_s / step_s > 1000.0) {
    throw FieldError({"search_s"},
                     "SignatureSettings: search_s / step_s = " + std::to_string(search_s / step_s) +
                         ": at most 1000 jam times");
  }
  if (!(decision_margin >= 0.0 && decision_margin <= 1000.0)) {
    throw FieldError({"decision_margin"},
                     "SignatureSettings.decision_margin = " + std::to_string(decision_margin) +
                         ": must lie in [0, 1000]");
  }
  if (!(max_wait_s >= 0.0 && max_wait_s <= 600.0)) {
    throw FieldError({"max_wait_s"}, "SignatureSettings.max_wait_s = " +
                                         std::to_string(max_wait_s) + ": must lie in [0, 600]");
  }
  if (!(angle_step_rad > 0.0 && angle_step_rad < 0.1)) {
    throw FieldError({"angle_step_rad"},
                     "SignatureSettings.angle_step_rad = " + std::to_string(angle_step_rad) +
                         ": must lie in (0, 0.1)");
  }
}

void CalibrationSettings::Validate() const {
  if (channels.empty() || channels.size() > static_cast<std::size_t>(sim::kMeasuredVariableCount)) {
    throw FieldError({"channels"}, "CalibrationSettings.channels has " +
                                       std::to_string(channels.size()) +
                                       " entries: must be 1 to 8");
  }
  for (std::size_t i = 0; i < channels.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (channels[i] == channels[j]) {
        throw FieldError({"channels", i}, "CalibrationSettings.channels[" + std::to_string(i) +
                                              "] repeats a channel: each may appear once");
      }
    }
  }
  if (segment_samples < 1 || segment_samples > 10000) {
    throw FieldError({"segment_samples"},
                     "CalibrationSettings.segment_samples = " + std::to_string(segment_samples) +
                         ": must lie in [1, 10000]");
  }
  if (model_runs < 10 || threshold_runs < 10 ||
      static_cast<std::size_t>(model_runs) + static_cast<std::size_t>(threshold_runs) >
          kMaxCalibrationRuns) {
    throw FieldError({threshold_runs < 10 && model_runs >= 10 ? "threshold_runs" : "model_runs"},
                     "CalibrationSettings.model_runs = " + std::to_string(model_runs) +
                         ", threshold_runs = " + std::to_string(threshold_runs) +
                         ": each must be >= 10 and together at most " +
                         std::to_string(kMaxCalibrationRuns));
  }
  if (!(false_alarm_per_run > 0.0 && false_alarm_per_run < 1.0)) {
    throw FieldError({"false_alarm_per_run"}, "CalibrationSettings.false_alarm_per_run = " +
                                                  std::to_string(false_alarm_per_run) +
                                                  ": must lie in (0, 1)");
  }
  if (methods.empty() || methods.size() > kMaxMethods) {
    throw FieldError({"methods"}, "CalibrationSettings.methods has " +
                                      std::to_string(methods.size()) + " entries: must be 1 to " +
                                      std::to_string(kMaxMethods));
  }
  for (std::size_t i = 0; i < methods.size(); ++i) {
    if (methods[i].name.empty()) {
      throw FieldError({"methods", i, "name"},
                       "CalibrationSettings.methods[" + std::to_string(i) + "].name is empty");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (methods[i].name == methods[j].name) {
        throw FieldError({"methods", i, "name"},
                         "CalibrationSettings.methods[" + std::to_string(i) +
                             "].name = " + methods[i].name + ": names must be unique");
      }
    }
    ValidateWithin({"methods", i, "chart"}, [&] { methods[i].chart.Validate(); });
    if (methods[i].remove_run_effects &&
        methods[i].whitening != detect::WhiteningForm::kInnovation) {
      throw FieldError({"methods", i, "remove_run_effects"},
                       "CalibrationSettings.methods[" + std::to_string(i) +
                           "].remove_run_effects = true: needs the innovation whitening");
    }
  }
  if (run_effect_modes < 1 || run_effect_modes > 64) {
    throw FieldError({"run_effect_modes"},
                     "CalibrationSettings.run_effect_modes = " + std::to_string(run_effect_modes) +
                         ": must lie in [1, 64]");
  }
  ValidateWithin({"signature"}, [&] { signature.Validate(); });
}

bool CalibrationSettings::RemovesRunEffects(ResidualSource source) const {
  for (const auto& method : methods) {
    if (method.remove_run_effects && method.source == source) return true;
  }
  return false;
}

std::size_t CalibrationSettings::PassRuns() const {
  const bool corrects = RemovesRunEffects(ResidualSource::kClosedLoopTwin) ||
                        RemovesRunEffects(ResidualSource::kCommandFollowingTwin);
  return static_cast<std::size_t>(model_runs) * (corrects ? 2 : 1) +
         static_cast<std::size_t>(threshold_runs);
}

BasisTrajectory SimulateBasis(const sim::TwinSimulation& twin) {
  const sim::Scenario& scenario = twin.scenario();
  const std::size_t n = scenario.SampleCount();
  BasisTrajectory out;
  out.t_s.resize(n);
  out.reference.resize(n);
  out.measured.resize(n);
  out.commanded_rad.resize(n);
  out.state.resize(n);
  sim::VehicleLoop basis(twin.vehicle(), twin.autopilot(), scenario, {}, {});
  for (std::size_t k = 0; k < n; ++k) {
    out.t_s[k] = static_cast<double>(k) * scenario.sample_time_s;  // As TwinSimulation::Step.
    out.reference[k] = scenario.maneuver.At(out.t_s[k]);
    out.state[k] = basis.Snapshot();
    const sim::VehicleSample s = basis.Step(out.t_s[k], out.reference[k]);
    out.measured[k] = s.measured;
    out.commanded_rad[k] = s.commanded_rad;
  }
  return out;
}

RunResiduals ComputeResiduals(const sim::ConstantSpeedVehicle& vehicle,
                              const sim::Scenario& scenario, const BasisTrajectory& basis,
                              const RealTrajectory& real,
                              const std::vector<sim::MeasuredVariable>& channels) {
  const auto n = static_cast<Eigen::Index>(real.measured.size());
  const auto m = static_cast<Eigen::Index>(channels.size());
  RunResiduals out;
  for (auto& rows : out.rows) rows.resize(n, m);
  CommandFollowingTwin twin(vehicle, scenario);
  for (Eigen::Index k = 0; k < n; ++k) {
    const auto i = static_cast<std::size_t>(k);
    const sim::Measurement nu = twin.Step(basis.t_s[i], real.measured[i], real.commanded_rad[i]);
    for (Eigen::Index c = 0; c < m; ++c) {
      const int v = sim::Index(channels[static_cast<std::size_t>(c)]);
      out.rows[0](k, c) = real.measured[i](v) - basis.measured[i](v);
      out.rows[1](k, c) = nu(v);
    }
  }
  return out;
}

namespace {

sim::Scenario WithoutFaults(sim::Scenario scenario) {
  scenario.faults.clear();
  return scenario;
}

/// The residual of one run, samples x m, corrected sample by sample as a monitor corrects it.
Eigen::MatrixXd CorrectRunEffects(std::shared_ptr<const detect::RunEffectPosterior> posterior,
                                  const Eigen::MatrixXd& e) {
  detect::RunEffectCorrection correction(std::move(posterior));
  Eigen::MatrixXd out(e.rows(), e.cols());
  Eigen::VectorXd row, corrected;
  for (Eigen::Index k = 0; k < e.rows(); ++k) {
    row = e.row(k).transpose();
    correction.Correct(row, corrected);
    out.row(k) = corrected.transpose();
  }
  return out;
}

/// body(r) for each residual source on up to `threads` threads; the exception of the lowest
/// source whose body threw passes on as thrown.
void ForEachSource(int threads, const std::function<void(std::size_t)>& body) {
  ParallelFor(kResidualSourceCount, threads, nullptr, nullptr, body, ItemFailure::kRethrowAsThrown);
}

/// The posterior of one source's run-effect model, null when the source has none.
std::shared_ptr<const detect::RunEffectPosterior> MakeRunEffectPosterior(
    const std::optional<detect::RunEffectModel>& model) {
  if (!model) return nullptr;
  return std::make_shared<const detect::RunEffectPosterior>(*model);
}

bool IsKept(const std::array<Eigen::MatrixXd, kResidualSourceCount>& residuals) {
  return std::any_of(residuals.begin(), residuals.end(),
                     [](const Eigen::MatrixXd& e) { return e.size() > 0; });
}

}  // namespace

CalibrationPasses::CalibrationPasses(const sim::Scenario& scenario,
                                     const CalibrationSettings& settings) {
  settings.Validate();
  calibration_.scenario = WithoutFaults(scenario);
  calibration_.settings = settings;
  for (const auto& method : settings.methods) calibration_.methods.push_back({method, {}, {}, 0.0});
  twin_ = std::make_unique<sim::TwinSimulation>(calibration_.scenario);
  basis_ = SimulateBasis(*twin_);
  const auto n_samples = static_cast<int>(basis_.t_s.size());
  const auto m = static_cast<int>(settings.channels.size());
  for (int r = 0; r < kResidualSourceCount; ++r) {
    corrects_[r] = settings.RemovesRunEffects(static_cast<ResidualSource>(r));
    if (corrects_[r]) segment_means_[r].resize(static_cast<std::size_t>(settings.model_runs));
  }
  moments_.assign(kResidualSourceCount,
                  detect::ResidualMomentAccumulator(m, n_samples, settings.segment_samples));
  corrected_moments_ = moments_;
  maxima_.assign(settings.methods.size(),
                 std::vector<double>(static_cast<std::size_t>(settings.threshold_runs), 0.0));
  if (corrects_[0] || corrects_[1]) {
    kept_residuals_.resize(static_cast<std::size_t>(settings.model_runs));
  }
}

std::vector<CalibrationPass> CalibrationPasses::Passes() const {
  if (corrects_[0] || corrects_[1]) {
    return {CalibrationPass::kModel, CalibrationPass::kCorrectedModel, CalibrationPass::kThreshold};
  }
  return {CalibrationPass::kModel, CalibrationPass::kThreshold};
}

std::size_t CalibrationPasses::Runs(CalibrationPass pass) const {
  const auto& s = calibration_.settings;
  switch (pass) {
    case CalibrationPass::kModel:
      return static_cast<std::size_t>(s.model_runs);
    case CalibrationPass::kCorrectedModel:
      return corrects_[0] || corrects_[1] ? static_cast<std::size_t>(s.model_runs) : 0;
    default:
      return static_cast<std::size_t>(s.threshold_runs);
  }
}

std::size_t CalibrationPasses::RunsBefore(CalibrationPass pass) const {
  std::size_t before = 0;
  for (CalibrationPass p : Passes()) {
    if (p == pass) break;
    before += Runs(p);
  }
  return before;
}

void CalibrationPasses::Adopt(const Calibration& fitted) {
  if (fitted.methods.size() != calibration_.methods.size()) {
    throw std::invalid_argument(
        "CalibrationPasses::Adopt: " + std::to_string(fitted.methods.size()) +
        " methods, expected " + std::to_string(calibration_.methods.size()));
  }
  calibration_.whitening = fitted.whitening;
  calibration_.run_effects = fitted.run_effects;
  calibration_.corrected_whitening = fitted.corrected_whitening;
  calibration_.noise_equivalent_angle_rad = fitted.noise_equivalent_angle_rad;
  posteriors_ = MakeRunEffectPosteriors(calibration_);
  for (std::size_t j = 0; j < fitted.methods.size(); ++j) {
    calibration_.methods[j].maxima = fitted.methods[j].maxima;
    calibration_.methods[j].fit = fitted.methods[j].fit;
    calibration_.methods[j].threshold = fitted.methods[j].threshold;
  }
}

std::size_t CalibrationPasses::KeptRuns() const {
  return static_cast<std::size_t>(
      std::count_if(kept_residuals_.begin(), kept_residuals_.end(), IsKept));
}

void CalibrationPasses::RunShare(
    CalibrationPass pass, const std::vector<std::size_t>& runs, const CalibrationOptions& options,
    const std::function<void(std::size_t, const CalibrationRunData&)>& on_run) {
  const std::size_t total = Runs(pass);
  for (std::size_t t = 0; t < runs.size(); ++t) {
    if (runs[t] >= total || (t > 0 && runs[t] <= runs[t - 1])) {
      throw std::invalid_argument("CalibrationPasses::RunShare: run " + std::to_string(runs[t]) +
                                  " of " + std::to_string(total) +
                                  ": runs must ascend and be below the pass's count");
    }
  }
  const CalibrationSettings& settings = calibration_.settings;
  const sim::Scenario& scenario = calibration_.scenario;
  const auto model_runs = static_cast<std::uint64_t>(settings.model_runs);
  // The first `keep` runs of a model share keep the residuals the corrected pass corrects.
  std::size_t keep = 0;
  if (pass == CalibrationPass::kModel && !kept_residuals_.empty()) {
    const std::size_t sources = (corrects_[0] ? 1 : 0) + (corrects_[1] ? 1 : 0);
    const std::size_t run_bytes =
        basis_.t_s.size() * settings.channels.size() * sizeof(double) * sources;
    // Every kept run holds run_bytes: the residual of each corrected source.
    const std::size_t kept_bytes = KeptRuns() * run_bytes;
    const std::size_t room =
        options.max_kept_residual_bytes - std::min(options.max_kept_residual_bytes, kept_bytes);
    keep = run_bytes == 0 ? runs.size() : std::min(runs.size(), room / run_bytes);
  }
  // Whatever a corrected share did not read is no longer needed.
  if (pass == CalibrationPass::kThreshold) {
    for (auto& kept : kept_residuals_) kept = {};
  }
  // Runs finish in any order; they are handed on in index order.
  std::vector<std::optional<CalibrationRunData>> waiting(runs.size());
  std::size_t next = 0;
  std::mutex merge;
  auto progress = [&](std::size_t done) {
    if (options.on_progress) options.on_progress(done, runs.size());
  };
  // The thread that finishes a run hands on every run up to the next still running, so on_run's
  // exception may come from another run than the thread's own: it is kept as that run's failure,
  // and nothing is handed on after it (a later hand_on would hand the same run again).
  std::exception_ptr on_run_failure;
  std::size_t on_run_failed = 0;  ///< The index into `runs` on_run failed at.
  auto hand_on = [&](std::size_t t, CalibrationRunData&& d) {
    const std::lock_guard lock(merge);
    if (on_run_failure) return;
    waiting[t] = std::move(d);
    for (; next < runs.size() && waiting[next]; ++next) {
      try {
        on_run(runs[next], *waiting[next]);
      } catch (...) {
        on_run_failure = std::current_exception();
        on_run_failed = next;
        throw;  // Stops ParallelFor's taking of further runs.
      }
      // on_run has read the model run's residuals: the corrected pass takes them from here.
      for (int r = 0; r < kResidualSourceCount && next < keep; ++r) {
        if (corrects_[r]) kept_residuals_[runs[next]][r] = std::move(waiting[next]->residual[r]);
      }
      waiting[next].reset();
    }
  };
  const auto run = [&](std::size_t t) {
    const std::size_t i = runs[t];
    const std::uint64_t seed =
        settings.first_seed + (pass == CalibrationPass::kThreshold ? model_runs : 0) + i;
    CalibrationRunData d;
    if (pass == CalibrationPass::kCorrectedModel && IsKept(kept_residuals_[i])) {
      // A task touches only its own run's slot, so the slots need no lock.
      for (int r = 0; r < kResidualSourceCount; ++r) {
        if (!corrects_[r]) continue;
        const Eigen::MatrixXd kept = std::exchange(kept_residuals_[i][r], Eigen::MatrixXd());
        d.residual[r] = CorrectRunEffects(posteriors_[r], kept);
      }
      hand_on(t, std::move(d));
      return;
    }
    const RealTrajectory real = SimulateReal(*twin_, scenario, seed, basis_, 0, {}, {});
    RunResiduals e = ComputeResiduals(twin_->vehicle(), scenario, basis_, real, settings.channels);
    if (pass == CalibrationPass::kModel) {
      for (std::size_t k = 0; k < real.commanded_rad.size(); ++k) {
        for (int s = 0; s < sim::kSurfaceCount; ++s) {
          const double diff = real.commanded_rad[k][s] - basis_.commanded_rad[k][s];
          d.jitter_sum_sq[s] += diff * diff;
        }
      }
      d.jitter_samples = static_cast<double>(real.commanded_rad.size());
      d.residual = std::move(e.rows);
    } else if (pass == CalibrationPass::kCorrectedModel) {
      for (int r = 0; r < kResidualSourceCount; ++r) {
        if (corrects_[r]) d.residual[r] = CorrectRunEffects(posteriors_[r], e.rows[r]);
      }
    } else {
      ResidualMonitor monitor(calibration_, posteriors_);
      std::vector<double> statistics;
      d.maxima.assign(settings.methods.size(), 0.0);
      std::array<Eigen::VectorXd, kResidualSourceCount> row;
      for (Eigen::Index k = 0; k < e.rows[0].rows(); ++k) {
        for (int r = 0; r < kResidualSourceCount; ++r) row[r] = e.rows[r].row(k).transpose();
        monitor.Push(row, statistics);
        for (std::size_t j = 0; j < d.maxima.size(); ++j) {
          d.maxima[j] = std::max(d.maxima[j], statistics[j]);
        }
      }
    }
    hand_on(t, std::move(d));
  };
  try {
    ParallelFor(runs.size(), options.threads, options.cancel, progress, run);
  } catch (...) {
    if (!on_run_failure) throw;
    // Named as ParallelFor names a run's own failure, by its index in `runs`.
    RethrowNamingTheItem(on_run_failed, on_run_failure);
  }
}

void CalibrationPasses::Add(CalibrationPass pass, std::size_t index,
                            const CalibrationRunData& data) {
  const auto p = static_cast<std::size_t>(pass);
  if (index != added_[p] || index >= Runs(pass)) {
    throw std::invalid_argument("CalibrationPasses::Add: run " + std::to_string(index) +
                                " of pass " + std::to_string(p) + ", expected run " +
                                std::to_string(added_[p]) + " of " + std::to_string(Runs(pass)));
  }
  const CalibrationSettings& settings = calibration_.settings;
  if (pass == CalibrationPass::kModel) {
    // AddRun checks the residuals' sizes.
    for (int r = 0; r < kResidualSourceCount; ++r) {
      moments_[r].AddRun(data.residual[r]);
      if (corrects_[r]) {
        segment_means_[r][index] = detect::SegmentMeans(data.residual[r], settings.segment_samples);
      }
    }
    for (int s = 0; s < sim::kSurfaceCount; ++s) jitter_sum_sq_[s] += data.jitter_sum_sq[s];
    jitter_count_ += data.jitter_samples;
  } else if (pass == CalibrationPass::kCorrectedModel) {
    for (int r = 0; r < kResidualSourceCount; ++r) {
      if (corrects_[r]) corrected_moments_[r].AddRun(data.residual[r]);
    }
  } else {
    if (data.maxima.size() != maxima_.size()) {
      throw std::invalid_argument("CalibrationPasses::Add: " + std::to_string(data.maxima.size()) +
                                  " maxima, expected one per method (" +
                                  std::to_string(maxima_.size()) + ")");
    }
    for (std::size_t j = 0; j < maxima_.size(); ++j) maxima_[j][index] = data.maxima[j];
  }
  ++added_[p];
}

void CalibrationPasses::Finish(CalibrationPass pass, int threads) {
  const auto p = static_cast<std::size_t>(pass);
  if (added_[p] != Runs(pass)) {
    throw std::invalid_argument("CalibrationPasses::Finish: " + std::to_string(added_[p]) +
                                " of the pass's " + std::to_string(Runs(pass)) + " runs added");
  }
  const CalibrationSettings& settings = calibration_.settings;
  Calibration& out = calibration_;
  if (pass == CalibrationPass::kModel) {
    for (int s = 0; s < sim::kSurfaceCount; ++s) {
      out.noise_equivalent_angle_rad[s] = 2.0 * std::sqrt(jitter_sum_sq_[s] / jitter_count_);
    }
    // The run effects are fitted on the model runs' segment means; the corrected pass reads the
    // residuals the model pass kept and simulates the other seeds again (a run is deterministic
    // from its seed). With thousands of runs the fit's Gram matrix and eigen decomposition take
    // seconds, so the sources are fitted side by side.
    ForEachSource(threads, [&](std::size_t r) {
      out.whitening[r] = detect::ResidualWhitening(moments_[r]);
      if (!corrects_[r]) return;
      out.run_effects[r] = detect::FitRunEffects(segment_means_[r], settings.segment_samples,
                                                 settings.run_effect_modes);
      segment_means_[r].clear();
      posteriors_[r] = MakeRunEffectPosterior(out.run_effects[r]);
    });
  } else if (pass == CalibrationPass::kCorrectedModel) {
    ForEachSource(threads, [&](std::size_t r) {
      if (corrects_[r])
        out.corrected_whitening[r] = detect::ResidualWhitening(corrected_moments_[r]);
    });
  } else {
    for (std::size_t j = 0; j < out.methods.size(); ++j) {
      out.methods[j].maxima = maxima_[j];
      out.methods[j].fit = detect::FitGumbel(out.methods[j].maxima);
      out.methods[j].threshold =
          detect::GumbelThreshold(out.methods[j].fit, settings.false_alarm_per_run);
    }
  }
}

Calibration Calibrate(const sim::Scenario& scenario, const CalibrationSettings& settings,
                      const CalibrationOptions& options) {
  CalibrationPasses passes(scenario, settings);
  const std::size_t total = settings.PassRuns();
  for (CalibrationPass pass : passes.Passes()) {
    std::vector<std::size_t> runs(passes.Runs(pass));
    std::iota(runs.begin(), runs.end(), std::size_t{0});
    CalibrationOptions share = options;
    const std::size_t before = passes.RunsBefore(pass);
    share.on_progress = [&](std::size_t done, std::size_t) {
      if (options.on_progress) options.on_progress(before + done, total);
    };
    passes.RunShare(pass, runs, share,
                    [&](std::size_t i, const CalibrationRunData& d) { passes.Add(pass, i, d); });
    passes.Finish(pass, options.threads);
  }
  return passes.calibration();
}

RunEffectPosteriors MakeRunEffectPosteriors(const Calibration& calibration) {
  RunEffectPosteriors out;
  for (int r = 0; r < kResidualSourceCount; ++r) {
    out[r] = MakeRunEffectPosterior(calibration.run_effects[r]);
  }
  return out;
}

ResidualMonitor::ResidualMonitor(const Calibration& calibration)
    : ResidualMonitor(calibration, MakeRunEffectPosteriors(calibration)) {}

ResidualMonitor::ResidualMonitor(const Calibration& calibration,
                                 const RunEffectPosteriors& posteriors)
    : calibration_(calibration) {
  const int m = calibration.whitening[0].channels();
  for (const auto& method : calibration.methods) charts_.emplace_back(method.method.chart, m);
  for (int r = 0; r < kResidualSourceCount; ++r) {
    previous_[r] = z_static_[r] = z_innovation_[r] = Eigen::VectorXd::Zero(m);
    corrected_[r] = previous_corrected_[r] = z_corrected_[r] = Eigen::VectorXd::Zero(m);
    if (!calibration.run_effects[r]) continue;
    if (!posteriors[r]) {
      throw std::invalid_argument("ResidualMonitor: residual " + std::to_string(r) +
                                  " has run effects and no posterior");
    }
    correction_[r].emplace(posteriors[r]);
  }
}

void ResidualMonitor::Reset() {
  for (auto& chart : charts_) chart.Reset();
  for (auto& correction : correction_) {
    if (correction) correction->Reset();
  }
  samples_ = 0;
}

void ResidualMonitor::Push(const std::array<Eigen::VectorXd, kResidualSourceCount>& e,
                           std::vector<double>& statistics) {
  for (int r = 0; r < kResidualSourceCount; ++r) {
    const auto& w = calibration_.whitening[r];
    const Eigen::VectorXd* previous = samples_ > 0 ? &previous_[r] : nullptr;
    w.Whiten(detect::WhiteningForm::kStatic, samples_, e[r], previous, z_static_[r]);
    w.Whiten(detect::WhiteningForm::kInnovation, samples_, e[r], previous, z_innovation_[r]);
    if (correction_[r]) {
      correction_[r]->Correct(e[r], corrected_[r]);
      calibration_.corrected_whitening[r].Whiten(
          detect::WhiteningForm::kInnovation, samples_, corrected_[r],
          samples_ > 0 ? &previous_corrected_[r] : nullptr, z_corrected_[r]);
    }
  }
  statistics.resize(charts_.size());
  for (std::size_t j = 0; j < charts_.size(); ++j) {
    const auto& method = calibration_.methods[j].method;
    const auto r = static_cast<std::size_t>(method.source);
    const bool innovation = method.whitening == detect::WhiteningForm::kInnovation;
    statistics[j] = charts_[j].Update(method.remove_run_effects ? z_corrected_[r]
                                      : innovation              ? z_innovation_[r]
                                                                : z_static_[r]);
  }
  for (int r = 0; r < kResidualSourceCount; ++r) {
    previous_[r] = e[r];
    previous_corrected_[r] = corrected_[r];
  }
  ++samples_;
}

}  // namespace subfdc::experiment
