#include "experiment/robust_evaluation.h"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <numeric>
#include <stdexcept>
#include <string>

#include "detect/block_detector.h"
#include "detect/threshold.h"
#include "experiment/command_following_twin.h"
#include "experiment/parallel_for.h"
#include "experiment/real_vehicle.h"
#include "experiment/spread.h"
#include "validation/field_error.h"

namespace subfdc::experiment {

void EvaluationSettings::Validate() const {
  if (seeds < 1 || static_cast<std::size_t>(seeds) * (kinds.size() + 1) > kMaxCalibrationRuns) {
    throw FieldError({"seeds"}, "EvaluationSettings.seeds = " + std::to_string(seeds) +
                                    ": must be >= 1 with seeds x (kinds + 1) at most " +
                                    std::to_string(kMaxCalibrationRuns) + " runs");
  }
  if (FaultSeeds() < 0 || FaultSeeds() > seeds) {
    throw FieldError({"fault_seeds"},
                     "EvaluationSettings.fault_seeds = " + std::to_string(FaultSeeds()) +
                         ": must lie in [0, seeds = " + std::to_string(seeds) + "]");
  }
  for (std::size_t i = 0; i < kinds.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (kinds[i] == kinds[j]) {
        throw FieldError({"kinds", i}, "EvaluationSettings.kinds[" + std::to_string(i) +
                                           "] repeats a kind: each may appear once");
      }
    }
  }
  if (!(first_fault_s >= 0.0 && first_fault_s <= last_fault_s && std::isfinite(last_fault_s))) {
    throw FieldError(
        {first_fault_s >= 0.0 && std::isfinite(first_fault_s) ? "last_fault_s" : "first_fault_s"},
        "EvaluationSettings: first_fault_s = " + std::to_string(first_fault_s) +
            ", last_fault_s = " + std::to_string(last_fault_s) + ": need 0 <= first <= last");
  }
  if (!(undetectable_window_s >= 0.0 && undetectable_window_s <= 1000.0)) {
    throw FieldError({"undetectable_window_s"}, "EvaluationSettings.undetectable_window_s = " +
                                                    std::to_string(undetectable_window_s) +
                                                    ": must lie in [0, 1000]");
  }
  ValidateWithin({"paper"}, [&] { paper.Validate(); });
}

DelaySummary SummarizeDelays(std::vector<double> delays_s) {
  const Spread spread = SpreadOf(std::move(delays_s));
  return {spread.count, spread.median, spread.p95, spread.max};
}

namespace {

/// The fault time of (seed, kind): uniform in [first, last] from a stream of its own, so that it
/// does not depend on which other kinds are evaluated.
double FaultTime(std::uint64_t seed, sim::FaultKind kind, const EvaluationSettings& s) {
  rng::Xoshiro256StarStar stream(seed * 8 + static_cast<std::uint64_t>(kind) + 0x5eed);
  return s.first_fault_s + (s.last_fault_s - s.first_fault_s) * stream.NextUniform();
}

/// The sample in force at time_s: the last one at or before it.
std::size_t SampleInForce(const std::vector<double>& t_s, double time_s) {
  std::size_t k =
      static_cast<std::size_t>(std::upper_bound(t_s.begin(), t_s.end(), time_s) - t_s.begin());
  return k == 0 ? 0 : k - 1;
}

}  // namespace

/// The thresholds of every curve point, computed once per judge or evaluation. Not in the
/// anonymous namespace: CalibrationJudge::Shared, declared in the header, holds one.
struct CurveThresholds {
  std::vector<std::array<double, kCurvePoints>> residual;  ///< Per calibrated method.
  /// The paper's block summary threshold (Eq. 6) per n_var (index) and alpha.
  std::vector<std::array<double, kCurvePoints>> paper;

  CurveThresholds(const Calibration& c, const DetectorSettings& paper_settings) {
    for (const auto& m : c.methods) {
      std::array<double, kCurvePoints> h{};
      for (std::size_t p = 0; p < kCurvePoints; ++p) {
        h[p] = detect::GumbelThreshold(m.fit, kCurveProbabilities[p]);
      }
      residual.push_back(h);
    }
    for (int n_var = 0; n_var < paper_settings.n_obsv; ++n_var) {
      std::array<double, kCurvePoints> h{};
      for (std::size_t p = 0; p < kCurvePoints && n_var > 0; ++p) {
        h[p] = detect::SummaryThreshold(n_var, paper_settings.n_obsv, kCurveAlphas[p]);
      }
      paper.push_back(h);
      if (n_var > sim::kMeasuredVariableCount) break;
    }
  }
};

/// What the runs judged by one calibration share: built once per CalibrationJudge, and once per
/// Evaluate.
struct CalibrationJudge::Shared {
  Shared(const Calibration& c, const DetectorSettings& p)
      : calibration(c),
        paper(Validated(p)),
        twin(c.scenario),
        basis(SimulateBasis(twin)),
        curves(c, paper),
        posteriors(MakeRunEffectPosteriors(c)) {}

  static const DetectorSettings& Validated(const DetectorSettings& p) {
    p.Validate();
    return p;
  }

  const Calibration& calibration;
  const DetectorSettings paper;
  const sim::TwinSimulation twin;
  const BasisTrajectory basis;
  const CurveThresholds curves;
  const RunEffectPosteriors posteriors;
};

namespace {

/// Every method's judgement of one run so far, fed sample by sample; copied at a fault sample to
/// judge the faulted branch from there.
struct RunJudge {
  RunJudge(const Calibration& c, const RunEffectPosteriors& posteriors,
           const DetectorSettings& paper_settings, const CurveThresholds& curves,
           std::size_t samples)
      : calibration(&c),
        thresholds(&curves),
        monitor(c, posteriors),
        paper(paper_settings.ToDetectorConfig(), sim::kMeasuredVariableCount),
        alarm(c.methods.size()),
        curve_alarm(c.methods.size() + 1) {
    paper_exceeded.assign(paper_settings.groups.size(), 0);
    const auto m = static_cast<Eigen::Index>(c.settings.channels.size());
    for (auto& e : row) e.resize(m);
    recording.measured.resize(samples);
    recording.commanded_rad.resize(samples);
    recording.twin_state.resize(samples);
    recording.innovation.resize(static_cast<Eigen::Index>(samples), m);
  }

  /// Sample k of the real vehicle; `follower` is the command-following twin before its Step(k).
  void Push(std::size_t k, const BasisTrajectory& basis, const sim::VehicleSample& y,
            CommandFollowingTwin& follower) {
    recording.twin_state[k] = follower.Snapshot();
    const sim::Measurement innovation = follower.Step(basis.t_s[k], y.measured, y.commanded_rad);
    const auto& channels = calibration->settings.channels;
    for (std::size_t c = 0; c < channels.size(); ++c) {
      const int v = sim::Index(channels[c]);
      row[0](static_cast<Eigen::Index>(c)) = y.measured(v) - basis.measured[k](v);
      row[1](static_cast<Eigen::Index>(c)) = innovation(v);
    }
    recording.measured[k] = y.measured;
    recording.commanded_rad[k] = y.commanded_rad;
    recording.innovation.row(static_cast<Eigen::Index>(k)) = row[1].transpose();
    recording.samples = k + 1;
    monitor.Push(row, statistics);
    for (std::size_t j = 0; j < alarm.size(); ++j) {
      if (!alarm[j] && statistics[j] > calibration->methods[j].threshold) alarm[j] = k;
      for (std::size_t p = 0; p < kCurvePoints; ++p) {
        if (!curve_alarm[j][p] && statistics[j] > thresholds->residual[j][p]) {
          curve_alarm[j][p] = basis.t_s[k];
        }
      }
    }
    const auto block =
        paper.Push(basis.measured[k].transpose(), y.measured.transpose(), basis.t_s[k]);
    if (block) CountBlock(*block);
  }

  /// The paper's curve and its per-block exceedances from one block.
  void CountBlock(const detect::BlockResult& block) {
    ++paper_blocks;
    auto& curve = curve_alarm.back();
    for (std::size_t g = 0; g < block.groups.size(); ++g) {
      const auto& group = block.groups[g];
      if (group.exceeded) ++paper_exceeded[g];
      if (!group.t2_sum || group.n_var < 1 ||
          static_cast<std::size_t>(group.n_var) >= thresholds->paper.size()) {
        continue;
      }
      for (std::size_t p = 0; p < kCurvePoints; ++p) {
        if (!curve[p] && *group.t2_sum > thresholds->paper[group.n_var][p]) {
          curve[p] = block.t_end_s;
        }
      }
    }
  }

  bool Decided(std::size_t k, std::size_t wait) const {
    std::size_t latest = 0;
    for (const auto& a : alarm) {
      if (!a) return false;
      latest = std::max(latest, *a);
    }
    for (const auto& curve : curve_alarm) {
      for (const auto& a : curve) {
        if (!a) return false;
      }
    }
    return paper.first_detection().has_value() && k >= latest + wait;
  }

  const Calibration* calibration;
  const CurveThresholds* thresholds;
  ResidualMonitor monitor;
  detect::BlockDetector paper;
  std::vector<std::optional<std::size_t>> alarm;
  std::vector<std::array<std::optional<double>, kCurvePoints>> curve_alarm;  ///< Then "paper".
  long paper_blocks = 0;
  std::vector<long> paper_exceeded;  ///< Per group.
  std::vector<double> statistics;
  std::array<Eigen::VectorXd, kResidualSourceCount> row;
  RunRecording recording;  ///< For the diagnosis.
};

/// What judging one run from t = 0 needs beside the shared parts: the signature classifier, the
/// command-following twin and the methods' judge, all fresh.
struct RunParts {
  explicit RunParts(const CalibrationJudge::Shared& s)
      : classifier(s.twin, s.basis.t_s, s.calibration),
        follower(s.twin.vehicle(), s.calibration.scenario),
        judge(s.calibration, s.posteriors, s.paper, s.curves, s.basis.t_s.size()) {}

  SignatureClassifier classifier;
  CommandFollowingTwin follower;
  RunJudge judge;
};

/// The verdicts of every method on one run.
std::vector<MethodVerdict> Verdicts(const Calibration& c, const BasisTrajectory& basis,
                                    const RunJudge& judge, SignatureClassifier& classifier,
                                    std::optional<double> fault_time_s,
                                    const std::string& expected) {
  auto diagnoses = classifier.Diagnose(judge.recording, judge.alarm);
  const double run_end_s = c.scenario.maneuver.duration_s;
  std::vector<MethodVerdict> out;
  for (std::size_t j = 0; j < c.methods.size(); ++j) {
    MethodVerdict v;
    std::optional<double> t;
    std::string detected;
    if (judge.alarm[j]) {
      v.alarm_time_s = basis.t_s[*judge.alarm[j]];
      t = v.alarm_time_s;
      if (diagnoses[j]) {
        detected = std::string(sim::FaultKindName(diagnoses[j]->kind));
        t = diagnoses[j]->decision_time_s;  // A detection names its class.
      }
    }
    v.record = detect::MakeRunRecord(fault_time_s, expected, t, detected, run_end_s);
    v.diagnosis = std::move(diagnoses[j]);
    out.push_back(std::move(v));
  }
  MethodVerdict p;
  const auto& d = judge.paper.first_detection();
  p.record = detect::MakeRunRecord(fault_time_s, expected,
                                   d ? std::optional<double>(d->t_s) : std::nullopt,
                                   d ? d->fault_class : std::string(), run_end_s);
  out.push_back(std::move(p));
  return out;
}

}  // namespace

Evaluation Evaluate(const Calibration& calibration, const EvaluationSettings& settings,
                    const EvaluationOptions& options) {
  settings.Validate();
  const auto& cal = calibration.settings;
  const std::uint64_t cal_first = cal.first_seed;
  const std::uint64_t cal_end =
      cal_first + static_cast<std::uint64_t>(cal.model_runs + cal.threshold_runs);
  const std::uint64_t eval_end = settings.first_seed + static_cast<std::uint64_t>(settings.seeds);
  if (settings.first_seed < cal_end && cal_first < eval_end) {
    throw std::invalid_argument(
        "EvaluationSettings.first_seed = " + std::to_string(settings.first_seed) + ": seeds " +
        std::to_string(settings.first_seed) + " .. " + std::to_string(eval_end - 1) +
        " overlap the calibration's " + std::to_string(cal_first) + " .. " +
        std::to_string(cal_end - 1) + "; evaluation seeds must be fresh");
  }
  Evaluation out;
  out.settings = settings;
  for (const auto& m : calibration.methods) out.method_names.push_back(m.method.name);
  out.method_names.push_back("paper");

  const CalibrationJudge::Shared shared(calibration, settings.paper);
  const sim::TwinSimulation& twin = shared.twin;
  const BasisTrajectory& basis = shared.basis;
  const std::size_t per_seed = settings.kinds.size() + 1;
  out.paper_blocks.alpha = settings.paper.alpha;
  for (const auto& g : settings.paper.groups) out.paper_blocks.groups.push_back(g.name);
  out.paper_blocks.exceeded.assign(settings.paper.groups.size(), 0);
  std::mutex blocks_mutex;
  out.runs.resize(static_cast<std::size_t>(settings.seeds) * per_seed);
  const double dt = calibration.scenario.sample_time_s;
  const auto window = static_cast<std::size_t>(std::lround(settings.undetectable_window_s / dt));

  std::vector<std::size_t> seeds(static_cast<std::size_t>(settings.seeds));
  std::iota(seeds.begin(), seeds.end(), std::size_t{0});
  if (options.only_seeds) {
    for (std::size_t t = 0; t < options.only_seeds->size(); ++t) {
      const std::size_t i = (*options.only_seeds)[t];
      if (i >= seeds.size() || (t > 0 && i <= (*options.only_seeds)[t - 1])) {
        throw std::invalid_argument("EvaluationOptions.only_seeds: seed index " +
                                    std::to_string(i) + " of " + std::to_string(seeds.size()) +
                                    ": indices must ascend and be below settings.seeds");
      }
    }
    seeds = *options.only_seeds;
  }
  ParallelFor(
      seeds.size(), options.threads, options.cancel,
      [&](std::size_t done) {
        if (options.on_progress) options.on_progress(done, seeds.size());
      },
      [&](std::size_t t) {
        const std::size_t i = seeds[t];
        const std::uint64_t seed = settings.first_seed + i;
        const std::size_t n = basis.t_s.size();
        // The no-fault run, kept whole: the faulted runs branch from it.
        RunParts parts(shared);
        SignatureClassifier& classifier = parts.classifier;
        CommandFollowingTwin& follower = parts.follower;
        RunJudge& judge = parts.judge;
        // Where each kind's fault falls: the judges and the twin are saved there.
        std::vector<double> fault_s(settings.kinds.size());
        std::vector<std::size_t> fault_k(settings.kinds.size());
        const std::size_t kinds =
            i < static_cast<std::size_t>(settings.FaultSeeds()) ? settings.kinds.size() : 0;
        fault_s.resize(kinds);
        fault_k.resize(kinds);
        for (std::size_t c = 0; c < kinds; ++c) {
          fault_s[c] = FaultTime(seed, settings.kinds[c], settings);
          fault_k[c] = SampleInForce(basis.t_s, fault_s[c]);
        }
        std::vector<std::optional<RunJudge>> saved_judge(settings.kinds.size());
        std::vector<CommandFollowingTwin::State> saved_twin(settings.kinds.size());

        // The no-fault run's residuals, for the faulted runs' signatures.
        std::array<Eigen::MatrixXd, kResidualSourceCount> healthy_rows;
        if (kinds > 0) {
          for (auto& rows : healthy_rows) {
            rows.resize(static_cast<Eigen::Index>(n),
                        static_cast<Eigen::Index>(cal.channels.size()));
          }
        }
        const RealTrajectory healthy = SimulateReal(
            twin, calibration.scenario, seed, basis, 0, nullptr, {}, true, n,
            [&](std::size_t k, const sim::VehicleSample& y) {
              for (std::size_t c = 0; c < fault_k.size(); ++c) {
                if (fault_k[c] == k) {
                  saved_judge[c].emplace(judge);
                  saved_twin[c] = follower.Snapshot();
                }
              }
              judge.Push(k, basis, y, follower);
              if (kinds > 0) {
                for (int r = 0; r < kResidualSourceCount; ++r) {
                  healthy_rows[r].row(static_cast<Eigen::Index>(k)) = judge.row[r].transpose();
                }
              }
              return false;
            });
        EvaluationRun& none = out.runs[i * per_seed];
        none.seed = seed;
        none.verdicts = Verdicts(calibration, basis, judge, classifier, std::nullopt, "");
        none.curve_alarm_s = judge.curve_alarm;
        {
          const std::lock_guard lock(blocks_mutex);
          out.paper_blocks.blocks += judge.paper_blocks;
          for (std::size_t g = 0; g < judge.paper_exceeded.size(); ++g) {
            out.paper_blocks.exceeded[g] += judge.paper_exceeded[g];
          }
        }

        for (std::size_t c = 0; c < kinds; ++c) {
          const sim::FaultKind kind = settings.kinds[c];
          EvaluationRun& run = out.runs[i * per_seed + 1 + c];
          run.seed = seed;
          run.kind = kind;
          run.fault_time_s = fault_s[c];
          const std::size_t k_fault = fault_k[c];
          const int s = sim::Index(sim::JammedSurface(kind));
          // The surface holds the command in force at the fault: that of sample k_fault, or of
          // the sample before when the fault falls on a sample time (it acts before the command).
          const std::size_t k_held =
              basis.t_s[k_fault] < fault_s[c] || k_fault == 0 ? k_fault : k_fault - 1;
          run.jam_angle_rad = healthy.commanded_rad[k_held][s];
          const std::size_t k_last = std::min(n - 1, k_fault + window);
          for (std::size_t k = k_fault + 1; k <= k_last; ++k) {
            run.healthy_departure_rad =
                std::max(run.healthy_departure_rad,
                         std::abs(healthy.commanded_rad[k][s] - run.jam_angle_rad));
          }
          run.undetectable = run.healthy_departure_rad <= calibration.noise_equivalent_angle_rad[s];

          RunJudge& branch = *saved_judge[c];
          follower.Restore(saved_twin[c]);
          const std::vector<sim::Fault> faults = {sim::Fault{kind, fault_s[c], std::nullopt}};
          // The signature: both runs whitened alike (the whitening is affine, so the difference
          // of the whitened residuals is the whitened difference), over the window.
          std::array<Eigen::VectorXd, kResidualSourceCount> previous, z_faulted, z_healthy;
          std::array<double, kResidualSourceCount> energy{};
          for (int r = 0; r < kResidualSourceCount; ++r) {
            if (k_fault > 0) {
              previous[r] = healthy_rows[r].row(static_cast<Eigen::Index>(k_fault) - 1).transpose();
            }
          }
          SimulateReal(twin, calibration.scenario, seed, basis, k_fault, &healthy.state[k_fault],
                       faults, false, n, [&](std::size_t k, const sim::VehicleSample& y) {
                         branch.Push(k, basis, y, follower);
                         if (k <= k_last) {
                           for (int r = 0; r < kResidualSourceCount; ++r) {
                             const auto& w = calibration.whitening[r];
                             const auto kk = static_cast<long>(k);
                             const bool first = k == 0;
                             const Eigen::VectorXd healthy_now =
                                 healthy_rows[r].row(static_cast<Eigen::Index>(k)).transpose();
                             const Eigen::VectorXd healthy_before =
                                 first ? healthy_now
                                       : Eigen::VectorXd(healthy_rows[r]
                                                             .row(static_cast<Eigen::Index>(k) - 1)
                                                             .transpose());
                             w.Whiten(detect::WhiteningForm::kInnovation, kk, branch.row[r],
                                      first ? nullptr : &previous[r], z_faulted[r]);
                             w.Whiten(detect::WhiteningForm::kInnovation, kk, healthy_now,
                                      first ? nullptr : &healthy_before, z_healthy[r]);
                             energy[r] += (z_faulted[r] - z_healthy[r]).squaredNorm();
                             previous[r] = branch.row[r];
                           }
                         }
                         return k >= k_last && branch.Decided(k, classifier.WaitSamples());
                       });
          for (int r = 0; r < kResidualSourceCount; ++r) {
            run.signature_snr[r] = std::sqrt(energy[r]);
          }
          run.verdicts = Verdicts(calibration, basis, branch, classifier, fault_s[c],
                                  std::string(sim::FaultKindName(kind)));
          run.curve_alarm_s = branch.curve_alarm;
          saved_judge[c].reset();
        }
      });
  // Seeds beyond fault_seeds left their fault slots empty.
  out.runs.erase(std::remove_if(out.runs.begin(), out.runs.end(),
                                [](const EvaluationRun& r) { return r.verdicts.empty(); }),
                 out.runs.end());
  out.summaries = SummarizeEvaluation(out.method_names, settings.kinds, out.runs);
  return out;
}

Evaluation MergeEvaluationShares(std::vector<Evaluation> shares) {
  if (shares.empty()) throw std::invalid_argument("MergeEvaluationShares: no shares");
  Evaluation out = std::move(shares[0]);
  for (std::size_t p = 1; p < shares.size(); ++p) {
    Evaluation& share = shares[p];
    if (share.paper_blocks.exceeded.size() != out.paper_blocks.exceeded.size()) {
      throw std::invalid_argument("MergeEvaluationShares: share " + std::to_string(p) + " has " +
                                  std::to_string(share.paper_blocks.exceeded.size()) +
                                  " block groups, the first " +
                                  std::to_string(out.paper_blocks.exceeded.size()));
    }
    out.paper_blocks.blocks += share.paper_blocks.blocks;
    for (std::size_t g = 0; g < share.paper_blocks.exceeded.size(); ++g) {
      out.paper_blocks.exceeded[g] += share.paper_blocks.exceeded[g];
    }
    for (auto& run : share.runs) out.runs.push_back(std::move(run));
  }
  for (std::size_t r = 1; r < out.runs.size(); ++r) {
    if (out.runs[r].seed < out.runs[r - 1].seed) {
      throw std::invalid_argument(
          "MergeEvaluationShares: seed " + std::to_string(out.runs[r].seed) + " after seed " +
          std::to_string(out.runs[r - 1].seed) + ": shares must come in seed order");
    }
  }
  out.summaries = SummarizeEvaluation(out.method_names, out.settings.kinds, out.runs);
  return out;
}

CalibrationJudge::CalibrationJudge(const Calibration& calibration, const DetectorSettings& paper)
    : shared_(std::make_unique<const Shared>(calibration, paper)) {}

CalibrationJudge::~CalibrationJudge() = default;

std::size_t CalibrationJudge::MemoryBytes() const {
  const BasisTrajectory& b = shared_->basis;
  std::size_t bytes = sizeof(Shared) + b.t_s.capacity() * sizeof(double) +
                      (b.reference.capacity() + b.measured.capacity()) * sizeof(sim::Measurement) +
                      b.commanded_rad.capacity() * sizeof(sim::SurfaceAngles) +
                      b.state.capacity() * sizeof(sim::VehicleLoopState);
  for (const auto& posterior : shared_->posteriors) {
    if (posterior) bytes += posterior->MemoryBytes();
  }
  return bytes;
}

std::vector<MethodVerdict> CalibrationJudge::JudgeRun(
    std::uint64_t seed, const std::vector<sim::Fault>& faults,
    std::vector<std::vector<double>>* statistics) const {
  const Shared& s = *shared_;
  const Calibration& calibration = s.calibration;
  const BasisTrajectory& basis = s.basis;
  const std::size_t n = basis.t_s.size();
  RunParts parts(s);
  RunJudge& judge = parts.judge;
  if (statistics) statistics->assign(calibration.methods.size(), std::vector<double>(n, 0.0));
  SimulateReal(s.twin, calibration.scenario, seed, basis, 0, nullptr, faults, false, n,
               [&](std::size_t k, const sim::VehicleSample& y) {
                 judge.Push(k, basis, y, parts.follower);
                 if (statistics) {
                   for (std::size_t j = 0; j < judge.statistics.size(); ++j) {
                     (*statistics)[j][k] = judge.statistics[j];
                   }
                 }
                 return false;
               });
  std::optional<double> fault_time_s;
  std::string expected;
  if (!faults.empty()) {
    const auto first = std::min_element(
        faults.begin(), faults.end(),
        [](const sim::Fault& a, const sim::Fault& b) { return a.time_s < b.time_s; });
    fault_time_s = first->time_s;
    expected = std::string(sim::FaultKindName(first->kind));
  }
  return Verdicts(calibration, basis, judge, parts.classifier, fault_time_s, expected);
}

std::vector<MethodVerdict> CalibrationJudge::JudgeMeasurements(
    const std::vector<sim::Measurement>& measured,
    const std::vector<sim::SurfaceAngles>& commanded_rad) const {
  const Shared& s = *shared_;
  const Calibration& calibration = s.calibration;
  const BasisTrajectory& basis = s.basis;
  const std::size_t n = basis.t_s.size();
  if (measured.size() != commanded_rad.size() || measured.empty() || measured.size() > n) {
    throw std::invalid_argument(
        "CalibrationJudge::JudgeMeasurements: " + std::to_string(measured.size()) +
        " measurements and " + std::to_string(commanded_rad.size()) +
        " commands: must be as many, from 1 to the scenario's " + std::to_string(n) + " samples");
  }
  RunParts parts(s);
  sim::VehicleSample y;
  for (std::size_t k = 0; k < measured.size(); ++k) {
    y.measured = measured[k];
    y.commanded_rad = commanded_rad[k];
    parts.judge.Push(k, basis, y, parts.follower);
  }
  return Verdicts(calibration, basis, parts.judge, parts.classifier, std::nullopt, "");
}

std::vector<MethodSummary> SummarizeEvaluation(const std::vector<std::string>& method_names,
                                               const std::vector<sim::FaultKind>& kinds,
                                               const std::vector<EvaluationRun>& runs) {
  std::vector<MethodSummary> out;
  for (std::size_t j = 0; j < method_names.size(); ++j) {
    MethodSummary m;
    m.name = method_names[j];
    std::vector<double> all_delays;
    for (sim::FaultKind kind : kinds) {
      KindSummary k;
      k.kind = kind;
      std::vector<double> delays;
      for (const auto& run : runs) {
        if (run.kind != kind || j >= run.verdicts.size()) continue;
        const detect::RunRecord& rec = run.verdicts[j].record;
        ++k.runs;
        if (run.undetectable) {
          if (rec.detection_time_s) ++k.undetectable_detected;
          continue;
        }
        ++k.detectable;
        switch (rec.outcome) {
          case detect::RunOutcome::kCorrect:
            ++k.correct;
            delays.push_back(*rec.detection_time_s - *rec.fault_time_s);
            break;
          case detect::RunOutcome::kMisclassified:
            ++k.misclassified;
            break;
          case detect::RunOutcome::kMissed:
            ++k.missed;
            break;
          default:
            ++k.premature;
            break;
        }
      }
      all_delays.insert(all_delays.end(), delays.begin(), delays.end());
      k.correct_delay = SummarizeDelays(delays);
      m.detectable += k.detectable;
      m.correct += k.correct;
      m.kinds.push_back(k);
    }
    for (const auto& run : runs) {
      if (run.kind || j >= run.verdicts.size()) continue;
      ++m.no_fault_runs;
      if (run.verdicts[j].record.detection_time_s) ++m.false_alarms;
    }
    if (m.no_fault_runs > 0) {
      m.false_alarm_upper_bound = detect::BinomialUpperBound(m.false_alarms, m.no_fault_runs);
    }
    m.correct_delay = SummarizeDelays(all_delays);
    const bool paper = j + 1 == method_names.size();
    for (std::size_t p = 0; p < kCurvePoints; ++p) {
      OperatingPoint point;
      point.nominal = paper ? kCurveAlphas[p] : kCurveProbabilities[p];
      std::vector<double> delays;
      for (const auto& run : runs) {
        if (j >= run.curve_alarm_s.size()) continue;
        const std::optional<double>& alarm = run.curve_alarm_s[j][p];
        if (!run.kind) {
          ++point.no_fault_runs;
          if (alarm) ++point.false_alarms;
          continue;
        }
        if (run.undetectable) continue;
        ++point.detectable;
        if (alarm && *alarm >= *run.fault_time_s) {
          ++point.detected;
          delays.push_back(*alarm - *run.fault_time_s);
        }
      }
      if (point.no_fault_runs > 0) {
        point.false_alarm_upper_bound =
            detect::BinomialUpperBound(point.false_alarms, point.no_fault_runs);
      }
      point.delay = SummarizeDelays(delays);
      m.curve.push_back(point);
    }
    out.push_back(std::move(m));
  }
  return out;
}

}  // namespace subfdc::experiment
