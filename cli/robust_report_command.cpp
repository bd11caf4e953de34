#include "cli/robust_report_command.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "cli/calibration_flags.h"
#include "cli/progress.h"
#include "cli/robust_report.h"
#include "experiment/figure_inputs.h"
#include "experiment/robust_evaluation.h"
#include "flags/flag_reader.h"
#include "render/png_codec.h"
#include "render/renderer.h"
#include "sim/environment.h"

namespace subfdc::cli {

namespace {

struct ReportOptions {
  std::string out = "docs/robust-detection.md";
  std::string figures_dir = "docs/figures";
  experiment::CalibrationSettings calibration;
  experiment::EvaluationSettings evaluation;
  std::size_t calibration_memory_bytes = experiment::CalibrationOptions{}.max_kept_residual_bytes;
  RunControl control;
  bool help = false;
  ReportOptions() {
    evaluation.seeds = 3000;
    evaluation.fault_seeds = 1000;
  }
};

std::string Usage() {
  const ReportOptions defaults;
  return R"(usage: subfdc robust-report [options]

Calibrates and evaluates the residual detectors beside the paper's on each documented case (the
paper's noise: uniform +-0.224 ft on depth; the realistic preset: sensor models on every channel
and 5 % model mismatch) and writes docs/robust-detection.md: every number in it comes from this
run.
  --out FILE.md            the report (default )" +
         defaults.out + ")\n  --figures-dir DIR        its figures (default " +
         defaults.figures_dir + ")\n" + CalibrationFlagsUsage(defaults.calibration) +
         EvaluationFlagsUsage(defaults.evaluation) + RunControlUsage();
}

ReportOptions Parse(const std::vector<std::string>& args) {
  ReportOptions o;
  flags::FlagReader r(args);
  while (r.Next()) {
    const std::string& f = r.flag();
    if (f == "--help" || f == "-h") {
      o.help = true;
    } else if (f == "--out") {
      o.out = r.Value();
    } else if (f == "--figures-dir") {
      o.figures_dir = r.Value();
    } else if (ApplyCalibrationFlag(r, o.calibration) ||
               ApplyCalibrationMemoryFlag(r, o.calibration_memory_bytes) ||
               ApplyEvaluationFlag(r, o.evaluation) || ApplyRunControlFlag(r, o.control)) {
    } else {
      r.Unknown();
    }
  }
  return o;
}

/// One documented case: a name, what it is, its goals and its scenario.
struct ReportCase {
  std::string slug;  ///< Names its figure.
  std::string title;
  std::string description;
  RobustGoals goals;
  sim::Scenario scenario;
};

std::vector<ReportCase> Cases() {
  RobustGoals paper_goals;
  paper_goals.delay_kinds = {sim::FaultKind::kSternPlaneJam, sim::FaultKind::kRudderJam};
  ReportCase paper{"paper_noise", "The paper's noise",
                   "uniform noise of +-0.224 ft on depth only, fed to the real vehicle's "
                   "autopilot (Section 3.C); the real vehicle's model is the basis vehicle's",
                   paper_goals, sim::PaperScenario()};
  paper.scenario.noise = {{sim::MeasuredVariable::kDepth, sim::NoiseDistribution::kUniform,
                           0.224 * sim::kFeetToMeters}};
  RobustGoals realistic_goals;
  realistic_goals.min_correct = 0.97;
  realistic_goals.max_median_s = 15.0;
  realistic_goals.max_p95_s = 0.0;
  ReportCase realistic{"realistic", "The realistic preset",
                       "the \"realistic\" preset (docs/sensor-models.md): noise, quantization and "
                       "a seeded bias on all eight channels, and the real vehicle's hydrodynamic "
                       "coefficients each off by up to 5 % (drawn per seed)",
                       realistic_goals, sim::RealisticScenario()};
  return {paper, realistic};
}

}  // namespace

int RunRobustReportCommand(const std::vector<std::string>& args, std::ostream& out,
                           std::ostream& err) {
  const ReportOptions o = Parse(args);
  if (o.help) {
    out << Usage();
    return 0;
  }
  std::vector<RobustCaseResult> results;
  for (const ReportCase& c : Cases()) {
    const experiment::CalibrationSettings& settings = o.calibration;
    experiment::EvaluationSettings evaluation = o.evaluation;
    evaluation.fault_seeds = std::min(evaluation.FaultSeeds(), evaluation.seeds);
    RobustCaseResult result{c.title, c.description, c.goals, {}, {}, ""};
    {
      ProgressLine progress(err, c.title + ": calibration runs", !o.control.quiet);
      auto options = ReportingTo<experiment::CalibrationOptions>(progress, o.control.threads);
      options.max_kept_residual_bytes = o.calibration_memory_bytes;
      result.calibration = experiment::Calibrate(c.scenario, settings, options);
    }
    {
      ProgressLine progress(err, c.title + ": evaluation seeds", !o.control.quiet);
      auto options = ReportingTo<experiment::EvaluationOptions>(progress, o.control.threads);
      result.evaluation = experiment::Evaluate(result.calibration, evaluation, options);
    }
    std::filesystem::create_directories(o.figures_dir);
    const auto path =
        std::filesystem::path(o.figures_dir) / ("robust_" + c.slug + "_operating_curves.png");
    render::Renderer renderer;
    render::WriteFileAtomically(
        path.string(),
        renderer.RenderStudyPng(experiment::OperatingCurvesFigure(result.evaluation), {}));
    auto report_dir = std::filesystem::path(o.out).parent_path();
    if (report_dir.empty()) report_dir = ".";
    result.figure = std::filesystem::relative(path, report_dir).string();
    results.push_back(std::move(result));
  }
  std::ofstream file(o.out);
  file << RobustReport(results);
  if (!file) {
    err << "subfdc robust-report: cannot write " << o.out << "\n";
    return 1;
  }
  out << "wrote " << o.out << "\n";
  return 0;
}

}  // namespace subfdc::cli
