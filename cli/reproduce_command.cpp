#include "cli/reproduce_command.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <tuple>

#include "cli/calibration_flags.h"
#include "cli/progress.h"
#include "cli/reproduction_report.h"
#include "detect/block_detector.h"
#include "experiment/csv_text.h"
#include "experiment/figure_inputs.h"
#include "experiment/parallel_for.h"
#include "flags/flag_reader.h"
#include "render/png_codec.h"
#include "render/renderer.h"
#include "sim/environment.h"

namespace subfdc::cli {

namespace {

struct ReproduceOptions {
  std::string out = "docs/reproduction.md";
  std::string figures_dir = "docs/figures";
  double sweep_step_s = 0.25;
  int noise_seeds = 20;
  RunControl control;
  bool help = false;
};

std::string Usage() {
  const ReproduceOptions defaults;
  return R"(usage: subfdc reproduce [options]

Runs the paper's experiments and writes a report with the paper's figures beside ours, every
number in it from this run: B.1 (2,201 stern plane jams, 50-600 s every 0.25 s), B.2 (the same
for the rudder), the Fig. 4 parameter study, Figs. 5-7, the Section 3.C noise study (uniform
+-0.224 ft on depth), the measurement-resolution extension and the sensitivity of the agreement
to our modelling choices. It also writes the figures of README.md (a stern plane jam at 250 s).
  --out FILE.md            the report (default )" +
         defaults.out + ")\n  --figures-dir DIR        its figures (default " +
         defaults.figures_dir +
         ")\n  --sweep-step-s DT        fault-time step of B.1 and B.2; the paper's by default (" +
         experiment::FormatNumber(defaults.sweep_step_s) +
         ")\n  --noise-seeds N          seeds per case in the noise study (default " +
         std::to_string(defaults.noise_seeds) + ")\n" + RunControlUsage();
}

ReproduceOptions Parse(const std::vector<std::string>& args) {
  ReproduceOptions o;
  flags::FlagReader r(args);
  while (r.Next()) {
    const std::string& f = r.flag();
    if (f == "--help" || f == "-h") {
      o.help = true;
    } else if (f == "--out") {
      o.out = r.Value();
    } else if (f == "--figures-dir") {
      o.figures_dir = r.Value();
    } else if (f == "--sweep-step-s") {
      o.sweep_step_s = flags::ParseNumber<double>(f, r.Value());
    } else if (f == "--noise-seeds") {
      o.noise_seeds = flags::ParseNumber<int>(f, r.Value());
    } else if (ApplyRunControlFlag(r, o.control)) {
    } else {
      r.Unknown();
    }
  }
  return o;
}

/// Runs the campaigns of the report, with a progress line and the wall time on stderr (the
/// report itself holds nothing that depends on the machine).
class CampaignRunner {
 public:
  CampaignRunner(const RunControl& control, std::ostream& err) : control_(control), err_(err) {}

  experiment::CampaignResult operator()(std::vector<experiment::PlannedRun> plan,
                                        const std::string& label) {
    const auto start = std::chrono::steady_clock::now();
    ProgressLine progress(err_, label + ": runs", !control_.quiet);
    auto options = ReportingTo<experiment::CampaignOptions>(progress, control_.threads);
    const std::size_t runs = plan.size();
    experiment::CampaignResult result = experiment::RunCampaign(std::move(plan), options);
    const double wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!control_.quiet) err_ << label << ": " << runs << " runs, " << wall_s << " s\n";
    return result;
  }

 private:
  const RunControl& control_;
  std::ostream& err_;
};

experiment::RunRequest WithFault(experiment::RunRequest request, sim::FaultKind kind,
                                 double time_s) {
  sim::Fault fault;
  fault.kind = kind;
  fault.time_s = time_s;
  request.scenario.faults = {fault};
  return request;
}

void SetResolution(experiment::DetectorSettings& detector, const ResolutionSetting& r) {
  detector.resolution(sim::Index(sim::MeasuredVariable::kDepth)) = r.depth_ft * sim::kFeetToMeters;
  for (const auto v :
       {sim::MeasuredVariable::kPitch, sim::MeasuredVariable::kRoll, sim::MeasuredVariable::kYaw}) {
    detector.resolution(sim::Index(v)) = r.angle_deg * sim::kDegToRad;
  }
}

/// The basis vehicle's measurements of samples first..last (rows) in columns a and b.
Eigen::MatrixX2d BasisColumns(const std::vector<sim::Sample>& samples, long first, long last, int a,
                              int b) {
  Eigen::MatrixX2d m(last - first + 1, 2);
  for (long k = first; k <= last; ++k) {
    m(k - first, 0) = samples[static_cast<std::size_t>(k)].basis.measured(a);
    m(k - first, 1) = samples[static_cast<std::size_t>(k)].basis.measured(b);
  }
  return m;
}

/// A full run (samples and blocks kept), examined at its first detection.
DetectionProbe Probe(const experiment::RunRequest& request, bool measure_integrator) {
  DetectionProbe p{request, experiment::RunExperiment(request), 0.0, 0.0, 0.0, 0.0, 0.0, -1.0};
  if (!p.run.detection) return p;
  const double t_s = p.run.detection->t_s;
  const int depth = sim::Index(sim::MeasuredVariable::kDepth);
  const int pitch = sim::Index(sim::MeasuredVariable::kPitch);
  const auto& samples = p.run.samples;
  const auto at = std::find_if(samples.begin(), samples.end(),
                               [&](const sim::Sample& s) { return s.t_s == t_s; });
  if (at == samples.end()) return p;
  p.depth_difference_m = at->real.measured(depth) - at->basis.measured(depth);
  p.pitch_difference_rad = at->real.measured(pitch) - at->basis.measured(pitch);
  for (const auto& block : p.run.blocks) {
    if (block.t_end_s != t_s) continue;
    const Eigen::MatrixX2d m =
        BasisColumns(samples, block.first_sample, block.last_sample, depth, pitch);
    const Eigen::MatrixX2d centred = m.rowwise() - m.colwise().mean();
    const Eigen::Matrix2d covariance =
        centred.transpose() * centred / static_cast<double>(m.rows() - 1);
    p.block_depth_sd_m = std::sqrt(covariance(0, 0));
    p.block_pitch_sd_rad = std::sqrt(covariance(1, 1));
    p.block_correlation = covariance(0, 1) / (p.block_depth_sd_m * p.block_pitch_sd_rad);
  }
  if (measure_integrator) {
    experiment::RunRequest tight = request;
    auto& integrator = tight.scenario.integrator;
    integrator.method = sim::OdeIntegrator::Method::kRungeKutta23;  // Error-controlled.
    integrator.relative_tolerance *= 1e-4;
    integrator.absolute_tolerance *= 1e-4;
    integrator.absolute_tolerances *= 1e-4;
    tight.scenario.maneuver.duration_s = t_s;
    const auto reference = experiment::RunExperiment(tight);
    double largest = 0.0;
    for (std::size_t k = 0; k < reference.samples.size() && k < samples.size(); ++k) {
      largest = std::max(largest, std::abs(reference.samples[k].real.measured(depth) -
                                           samples[k].real.measured(depth)));
    }
    p.integrator_depth_error_m = largest;
  }
  return p;
}

/// The choices of ours the paper does not fix, each moved one way and the other.
std::vector<std::pair<std::string, std::function<void(sim::Scenario&)>>> SensitivityChoices() {
  using sim::Scenario;
  return {
      {"vehicle length 40 m", [](Scenario& s) { s.vehicle_length_m = 40.0; }},
      {"vehicle length 70 m", [](Scenario& s) { s.vehicle_length_m = 70.0; }},
      {"LQR: acceptable errors x 0.5 (tighter loops)",
       [](Scenario& s) { s.autopilot.max_error *= 0.5; }},
      {"LQR: acceptable errors x 2 (looser loops)",
       [](Scenario& s) { s.autopilot.max_error *= 2.0; }},
      {"buoyancy cubic off (neutral at every depth)",
       [](Scenario& s) {
         s.buoyancy_k1_per_m = 0.0;
         s.buoyancy_k2_per_m2 = 0.0;
         s.buoyancy_k3_per_m3 = 0.0;
       }},
      {"buoyancy cubic x 10",
       [](Scenario& s) {
         s.buoyancy_k1_per_m *= 10.0;
         s.buoyancy_k2_per_m2 *= 10.0;
         s.buoyancy_k3_per_m3 *= 10.0;
       }},
      {"references: trapezoidal rates (constant-rate plateaus, ramps of a quarter window)",
       [](Scenario& s) {
         for (auto* t : {&s.maneuver.depth_m, &s.maneuver.heading_rad}) {
           t->shape = sim::RateShape::kTrapezoid;
           t->ramp_fraction = 0.25;
         }
       }},
      {"integrator: fixed step halved (0.0625 s, two steps a sample)",
       [](Scenario& s) { s.integrator.max_step_s /= 2.0; }},
      {"integrator: adaptive Bogacki-Shampine 3(2) (ERKStep), relative tolerance 1e-7",
       [](Scenario& s) { s.integrator.method = sim::OdeIntegrator::Method::kRungeKutta23; }},
      {"integrator: adaptive Dormand-Prince 5(4) (ERKStep), relative tolerance 1e-7",
       [](Scenario& s) { s.integrator.method = sim::OdeIntegrator::Method::kRungeKutta45; }},
      {"integrator: adaptive 3(2), tolerances x 100 (relative 1e-5)",
       [](Scenario& s) {
         s.integrator.method = sim::OdeIntegrator::Method::kRungeKutta23;
         s.integrator.relative_tolerance *= 100.0;
         s.integrator.absolute_tolerance *= 100.0;
         s.integrator.absolute_tolerances *= 100.0;
       }},
      {"integrator: adaptive 3(2), tolerances x 0.01 (relative 1e-9)",
       [](Scenario& s) {
         s.integrator.method = sim::OdeIntegrator::Method::kRungeKutta23;
         s.integrator.relative_tolerance *= 0.01;
         s.integrator.absolute_tolerance *= 0.01;
         s.integrator.absolute_tolerances *= 0.01;
       }},
  };
}

/// The real vehicle's measurements of noisy no-fault runs, seeds 1..n (n_samples x 8 each), and
/// their times.
struct NoisyRecords {
  std::vector<Eigen::MatrixXd> measured;
  Eigen::VectorXd t_s;
};

NoisyRecords SimulateNoisy(const experiment::RunRequest& noisy, int n, int threads) {
  NoisyRecords out;
  out.measured.resize(static_cast<std::size_t>(n));
  std::vector<Eigen::VectorXd> times(static_cast<std::size_t>(n));
  experiment::ParallelFor(static_cast<std::size_t>(n), threads, nullptr, {}, [&](std::size_t i) {
    experiment::RunRequest request = noisy;
    request.scenario.noise_seed = i + 1;
    const auto run = experiment::RunExperiment(request);
    Eigen::MatrixXd m(static_cast<Eigen::Index>(run.samples.size()), sim::kMeasuredVariableCount);
    Eigen::VectorXd t(m.rows());
    for (Eigen::Index k = 0; k < m.rows(); ++k) {
      m.row(k) = run.samples[static_cast<std::size_t>(k)].real.measured.transpose();
      t(k) = run.samples[static_cast<std::size_t>(k)].t_s;
    }
    out.measured[i] = std::move(m);
    times[i] = std::move(t);
  });
  out.t_s = times.front();
  return out;
}

/// The detector on pairs of those runs, seeds (2k - 1, 2k): the first as basis, the second as
/// new data.
NoisyBasisFalseAlarms NoisyBasis(const experiment::RunRequest& noisy, const NoisyRecords& records,
                                 int n_var, double alpha) {
  experiment::DetectorSettings settings = noisy.detector;
  settings.components = detect::FixedComponents{n_var};
  settings.alpha = alpha;
  const detect::DetectorConfig config = settings.ToDetectorConfig();
  const int pairs = static_cast<int>(records.measured.size() / 2);
  NoisyBasisFalseAlarms out{n_var, alpha, pairs, {}, {}, {}};
  for (const auto& g : settings.groups) out.groups.push_back(g.name);
  out.decided.assign(out.groups.size(), 0);
  out.exceeded.assign(out.groups.size(), 0);
  for (int i = 0; i < pairs; ++i) {
    const auto detection = detect::DetectAll(records.measured[2 * static_cast<std::size_t>(i)],
                                             records.measured[2 * static_cast<std::size_t>(i) + 1],
                                             records.t_s, config);
    for (const auto& block : detection.blocks) {
      for (std::size_t g = 0; g < block.groups.size(); ++g) {
        if (!block.groups[g].t2_sum) continue;
        ++out.decided[g];
        if (block.groups[g].exceeded) ++out.exceeded[g];
      }
    }
  }
  return out;
}

ReproductionResults RunEverything(const ReproduceOptions& o, std::ostream& err) {
  CampaignRunner run(o.control, err);
  ReproductionResults r;
  r.base = experiment::PaperRunRequest();
  r.sweep_step_s = o.sweep_step_s;
  r.noise_seeds = o.noise_seeds;
  const experiment::RunRequest& base = r.base;

  experiment::FaultTimeSweep b1;
  b1.step_s = o.sweep_step_s;
  experiment::FaultTimeSweep b2 = b1;
  b2.kind = sim::FaultKind::kRudderJam;
  r.b1 = run(experiment::PlanSweep(base, b1), "B.1 stern plane jams");
  r.b2 = run(experiment::PlanSweep(base, b2), "B.2 rudder jams");
  r.study = run(experiment::PlanParameterStudy(base, {}), "Fig. 4 study");
  experiment::ParameterStudy rudder_study;
  rudder_study.kind = sim::FaultKind::kRudderJam;
  r.rudder_study = run(experiment::PlanParameterStudy(base, rudder_study), "Fig. 4 study, rudder");

  experiment::RunRequest noisy = base;
  noisy.scenario.noise = {{sim::MeasuredVariable::kDepth, sim::NoiseDistribution::kUniform,
                           0.224 * sim::kFeetToMeters}};
  experiment::NoiseStudy ns;
  ns.seeds = o.noise_seeds;
  for (const int n_var : {2, 1}) {
    experiment::RunRequest request = noisy;
    request.detector.components = detect::FixedComponents{n_var};
    NoiseStudyCase c{n_var, request.detector.n_obsv, request.detector.alpha, {}, {}};
    c.result = run(experiment::PlanNoiseStudy(request, ns),
                   "noise study n_var = " + std::to_string(n_var));
    r.noise.push_back(std::move(c));
  }

  r.stern250 = Probe(WithFault(base, sim::FaultKind::kSternPlaneJam, 250.0), false);
  r.rudder250 = Probe(WithFault(base, sim::FaultKind::kRudderJam, 250.0), false);
  r.stern600 = Probe(WithFault(base, sim::FaultKind::kSternPlaneJam, 600.0), true);
  r.noise_false_alarm = Probe(noisy, false);
  experiment::RunRequest noisy_one = noisy;
  noisy_one.detector.components = detect::FixedComponents{1};
  r.noisy_stern250 = Probe(WithFault(noisy_one, sim::FaultKind::kSternPlaneJam, 250.0), false);
  r.noisy_rudder250 = Probe(WithFault(noisy_one, sim::FaultKind::kRudderJam, 250.0), false);
  experiment::RunRequest resolved = WithFault(base, sim::FaultKind::kSternPlaneJam, 600.0);
  SetResolution(resolved.detector, {0.01, 0.01});
  r.stern600_resolved = Probe(resolved, false);

  // The resolution extension: noise-free sweeps at each resolution, then the noise study.
  experiment::FaultTimeSweep rb1 = b1;
  rb1.step_s = r.resolution_step_s;
  experiment::FaultTimeSweep rb2 = b2;
  rb2.step_s = r.resolution_step_s;
  for (const double res : {0.0, 1e-3, 1e-2, 1e-1}) {
    experiment::RunRequest request = base;
    ResolutionSweeps s;
    s.resolution = {res, res};
    SetResolution(request.detector, s.resolution);
    const std::string label = "resolution " + std::to_string(res);
    s.b1 = run(experiment::PlanSweep(request, rb1), "B.1, " + label);
    s.b2 = run(experiment::PlanSweep(request, rb2), "B.2, " + label);
    s.stern250 = Probe(WithFault(request, sim::FaultKind::kSternPlaneJam, 250.0), false);
    r.resolution_sweeps.push_back(std::move(s));
  }
  const double noise_sd_ft = 0.224 / std::sqrt(3.0);
  const std::vector<ResolutionSetting> noise_resolutions = {
      {0.0, 0.0},   {noise_sd_ft, 0.0},  {0.0, 0.01},         {0.01, 0.01},
      {0.05, 0.01}, {noise_sd_ft, 1e-3}, {noise_sd_ft, 0.01}, {noise_sd_ft, 0.1}};
  experiment::NoiseStudy rns;
  rns.seeds = r.resolution_noise_seeds;
  for (const int n_var : {1, 2}) {
    for (const auto& res : noise_resolutions) {
      experiment::RunRequest request = noisy;
      request.detector.components = detect::FixedComponents{n_var};
      SetResolution(request.detector, res);
      NoiseStudyCase c{n_var, request.detector.n_obsv, request.detector.alpha, res, {}};
      c.result = run(experiment::PlanNoiseStudy(request, rns),
                     "noise study with resolution, n_var = " + std::to_string(n_var));
      r.resolution_noise.push_back(std::move(c));
    }
  }

  // Parallel analysis in place of n_var = 2.
  {
    experiment::RunRequest request = base;
    request.detector.components = detect::ParallelAnalysis{};
    r.parallel_b1 = run(experiment::PlanSweep(request, b1), "B.1, parallel analysis");
    r.parallel_b2 = run(experiment::PlanSweep(request, b2), "B.2, parallel analysis");
    r.parallel_no_fault = Probe(request, false);
  }
  // Fig. 4 over a sweep of fault times.
  {
    experiment::FaultTimeSweep sweep = b1;
    sweep.step_s = r.averaged_step_s;
    const experiment::ParameterStudy grid;
    for (const int n_var : grid.n_var) {
      for (const double alpha : grid.alpha) {
        for (const int m : grid.n_obsv_minus_n_var) {
          experiment::RunRequest request = base;
          request.detector.components = detect::FixedComponents{n_var};
          request.detector.n_obsv = n_var + m;
          request.detector.alpha = alpha;
          AveragedStudyCell cell{n_var, m, alpha, {}};
          cell.sweep = run(experiment::PlanSweep(request, sweep), "Fig. 4 over fault times");
          r.averaged_study.push_back(std::move(cell));
        }
      }
    }
  }
  // The noise study over block lengths and alphas.
  for (const int n_var : {1, 2}) {
    for (const int m : {15, 30, 60}) {
      for (const double alpha : {0.05, 0.01}) {
        experiment::RunRequest request = noisy;
        request.detector.components = detect::FixedComponents{n_var};
        request.detector.n_obsv = n_var + m;
        request.detector.alpha = alpha;
        NoiseStudyCase c{n_var, n_var + m, alpha, {}, {}};
        c.result = run(experiment::PlanNoiseStudy(request, ns), "noise study over n_obsv, alpha");
        r.noise_grid.push_back(std::move(c));
      }
    }
  }
  const NoisyRecords records = SimulateNoisy(noisy, 2 * r.noisy_basis_pairs, o.control.threads);
  for (const int n_var : {1, 2}) {
    for (const double alpha : {0.05, 0.01}) {
      r.noisy_basis.push_back(NoisyBasis(noisy, records, n_var, alpha));
    }
  }

  for (const auto& [choice, change] : SensitivityChoices()) {
    experiment::RunRequest request = base;
    change(request.scenario);
    SensitivityCase c{choice, {}, {}};
    c.b1 = run(experiment::PlanSweep(request, b1), "B.1, " + choice);
    c.b2 = run(experiment::PlanSweep(request, b2), "B.2, " + choice);
    r.sensitivity.push_back(std::move(c));
  }
  return r;
}

/// Every figure of the report and of README.md, written to the figures folder.
void WriteFigures(const ReproduceOptions& o, const ReproductionResults& r) {
  std::filesystem::create_directories(o.figures_dir);
  const auto write = [&](const std::string& name, const std::vector<std::uint8_t>& png) {
    render::WriteFileAtomically((std::filesystem::path(o.figures_dir) / name).string(), png);
  };
  render::Renderer renderer;
  write("reproduction_b1_sweep.png", renderer.RenderSweepPng(experiment::SweepFigure(r.b1), {}));
  write("reproduction_b2_sweep.png", renderer.RenderSweepPng(experiment::SweepFigure(r.b2), {}));
  write("reproduction_study.png", renderer.RenderStudyPng(experiment::StudyFigure(r.study), {}));

  // README's figures: what `subfdc run --fault stern_plane_jam@250 --plot-dir DIR` draws.
  const auto& stern = r.stern250;
  write("trajectory.png",
        renderer.RenderTrajectoryPng(experiment::TrajectoryFigure(stern.run), {}));
  write("statistics.png", renderer.RenderStatisticsPng(
                              experiment::StatisticsFigure(stern.run, stern.request.detector), {}));
  write("timeseries.png",
        renderer.RenderTimeSeriesPng(experiment::TimeSeriesFigure(stern.run), {}));

  auto rudder = experiment::StatisticsFigure(r.rudder250.run, r.rudder250.request.detector);
  rudder.title = "Rudder jam at 250 s";
  write("reproduction_rudder_jam_statistics.png", renderer.RenderStatisticsPng(rudder, {}));

  // Fig. 5: the stern plane statistic against its 95 % and 99 % thresholds (the statistic itself
  // does not depend on alpha; the threshold is Eq. 6 at alpha = 0.01).
  experiment::DetectorSettings strict = stern.request.detector;
  strict.alpha = 0.01;
  experiment::RunRequest strict_request = stern.request;
  strict_request.detector = strict;
  const auto strict_run = experiment::RunExperiment(strict_request);
  render::StatisticsFigureData fig5 =
      experiment::StatisticsFigure(stern.run, stern.request.detector);
  const render::StatisticsFigureData fig5_strict = experiment::StatisticsFigure(strict_run, strict);
  fig5.groups.resize(1);
  fig5.groups[0].name += ", alpha = 0.05";
  render::GroupSeries at_99 = fig5_strict.groups[0];
  at_99.name += ", alpha = 0.01";
  fig5.groups.push_back(at_99);
  fig5.title = "Fig. 5: stern plane jam at 250 s, T²_{sum} at 95 % and 99 %";
  write("reproduction_fig5_thresholds.png", renderer.RenderStatisticsPng(fig5, {}));

  // Figs. 6 and 7: the jams under the paper's depth noise with one retained component.
  for (const auto& [probe, name, title] :
       {std::tuple{&r.noisy_stern250, "reproduction_fig6_noisy_stern_jam.png",
                   "Fig. 6: stern plane jam at 250 s, noisy depth, n_{var} = 1"},
        std::tuple{&r.noisy_rudder250, "reproduction_fig7_noisy_rudder_jam.png",
                   "Fig. 7: rudder jam at 250 s, noisy depth, n_{var} = 1"}}) {
    auto figure = experiment::StatisticsFigure(probe->run, probe->request.detector);
    figure.title = title;
    write(name, renderer.RenderStatisticsPng(figure, {}));
  }
}

}  // namespace

int RunReproduceCommand(const std::vector<std::string>& args, std::ostream& out,
                        std::ostream& err) {
  const ReproduceOptions o = Parse(args);
  if (o.help) {
    out << Usage();
    return 0;
  }
  ReproductionResults results = RunEverything(o, err);
  auto report_dir = std::filesystem::path(o.out).parent_path();
  if (report_dir.empty()) report_dir = ".";
  results.figures_prefix =
      std::filesystem::relative(std::filesystem::path(o.figures_dir), report_dir).string() + "/";
  WriteFigures(o, results);
  std::ofstream file(o.out);
  file << ReproductionReport(results);
  if (!file) throw flags::UsageError("cannot write " + o.out);
  out << "wrote " << o.out << '\n';
  return 0;
}

}  // namespace subfdc::cli
