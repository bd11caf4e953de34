#include "cli/campaign_command.h"

#include <unistd.h>

#include <fstream>
#include <optional>
#include <thread>

#include "api/calibration_json.h"
#include "api/campaign_json.h"
#include "cli/calibration_file.h"
#include "cli/figure_output.h"
#include "cli/progress.h"
#include "cli/request_flags.h"
#include "cli/robust_report.h"
#include "experiment/campaign_table.h"
#include "experiment/figure_inputs.h"
#include "flags/flag_reader.h"
#include "render/png_codec.h"
#include "render/renderer.h"

namespace subfdc::cli {

namespace {

struct CampaignCommandOptions {
  experiment::RunRequest base = experiment::PaperRunRequest();
  experiment::FaultTimeSweep sweep;
  experiment::ParameterStudy study;
  experiment::NoiseStudy noise;
  std::string records_out, plot_out, calibration_file, residual_out;
  render::RenderOptions render;
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  bool quiet = false;
  bool help = false;
};

sim::FaultKind ParseKind(const std::string& flag, const std::string& text) {
  for (const auto kind :
       {sim::FaultKind::kSternPlaneJam, sim::FaultKind::kRudderJam, sim::FaultKind::kBowPlaneJam}) {
    if (text == sim::FaultKindName(kind)) return kind;
  }
  flags::Reject(flag, text, "must be stern_plane_jam, rudder_jam or bow_plane_jam");
}

template <typename T>
std::vector<T> ParseList(const std::string& flag, const std::string& text) {
  std::vector<T> values;
  for (const auto& part : flags::SplitOn(text, ','))
    values.push_back(flags::ParseNumber<T>(flag, part));
  return values;
}

std::string Usage(const std::string& command) {
  std::string specific;
  if (command == "sweep") {
    specific = R"(usage: subfdc sweep [options]

A fault-time sweep (the paper's B.1 and B.2): one run per fault time, each jamming the surface at
its current angle. Defaults: stern_plane_jam from 50 s to 600 s every 0.25 s (2,201 runs).
  --kind KIND                      stern_plane_jam, rudder_jam or bow_plane_jam
  --first-s T --last-s T --step-s DT   the fault times
)";
  } else if (command == "study") {
    specific = R"(usage: subfdc study [options]

A parameter study (the paper's Fig. 4): one run per (n_var, n_obsv - n_var, alpha) at one fault.
Defaults: stern_plane_jam at 250 s, n_var 1,2; n_obsv - n_var 10,15,20,25,30,40,60; alpha 0.05,0.01.
  --kind KIND --fault-time-s T
  --n-var-list 1,2 --extra-obsv-list 10,15,... --alpha-list 0.05,0.01
)";
  } else {
    specific = R"(usage: subfdc noise-study [options]

A noise study (the paper's Section 3.C): for each of N noise seeds, a stern plane jam, a rudder jam
and a run without fault. Without --noise/--depth-noise-ft it uses the paper's uniform +-0.224 ft
on depth. Defaults: 10 seeds from 1, faults at 250 s.
  --seeds N --first-seed S --fault-time-s T
)";
  }
  return specific +
         R"(  --threads N                      worker threads (default: the number of cores)
  --records-out FILE.csv           one row per run (units in the column names)
  --plot FILE.png                  the sweep figure (Fig. 3) or the study figure (Fig. 4)
  --quiet                          no progress line
  --calibration FILE.json          also judge every run by the residual methods of the
                                   calibration `subfdc calibrate` wrote; the request flags must
                                   give its scenario (the same flags as the calibration's)
  --residual-out FILE.json         with --calibration: each run's verdicts and the summaries
)" + RenderFlagsUsage() +
         "\n" + RequestFlagsUsage() + RecoveryFlagsUsage() +
         "  With --recovery every run flies to the end of the maneuver (no stop at the detection)\n"
         "  and the records and the summary carry the recovery figures; not with --calibration.\n" +
         "\nExit status: 0 on success, 2 on bad flags, 1 if the campaign fails.\n";
}

CampaignCommandOptions Parse(const std::string& command, const std::vector<std::string>& args) {
  CampaignCommandOptions o;
  flags::FlagReader r(args);
  while (r.Next()) {
    const std::string& f = r.flag();
    if (f == "--help" || f == "-h") {
      o.help = true;
    } else if (f == "--threads") {
      o.threads = flags::ParseInRange<int>(f, r.Value(), 1, 256);
    } else if (f == "--records-out") {
      o.records_out = r.Value();
    } else if (f == "--plot") {
      o.plot_out = r.Value();
    } else if (f == "--quiet") {
      r.NoValue();
      o.quiet = true;
    } else if (f == "--calibration") {
      o.calibration_file = r.Value();
    } else if (f == "--residual-out") {
      o.residual_out = r.Value();
    } else if (command == "sweep" && f == "--kind") {
      o.sweep.kind = ParseKind(f, r.Value());
    } else if (command == "sweep" && f == "--first-s") {
      o.sweep.first_fault_s = flags::ParseNumber<double>(f, r.Value());
    } else if (command == "sweep" && f == "--last-s") {
      o.sweep.last_fault_s = flags::ParseNumber<double>(f, r.Value());
    } else if (command == "sweep" && f == "--step-s") {
      o.sweep.step_s = flags::ParseNumber<double>(f, r.Value());
    } else if (command == "study" && f == "--kind") {
      o.study.kind = ParseKind(f, r.Value());
    } else if (command == "study" && f == "--fault-time-s") {
      o.study.fault_time_s = flags::ParseNumber<double>(f, r.Value());
    } else if (command == "study" && f == "--n-var-list") {
      o.study.n_var = ParseList<int>(f, r.Value());
    } else if (command == "study" && f == "--extra-obsv-list") {
      o.study.n_obsv_minus_n_var = ParseList<int>(f, r.Value());
    } else if (command == "study" && f == "--alpha-list") {
      o.study.alpha = ParseList<double>(f, r.Value());
    } else if (command == "noise-study" && f == "--seeds") {
      o.noise.seeds = flags::ParseNumber<int>(f, r.Value());
    } else if (command == "noise-study" && f == "--first-seed") {
      o.noise.first_seed = flags::ParseNumber<std::uint64_t>(f, r.Value());
    } else if (command == "noise-study" && f == "--fault-time-s") {
      o.noise.fault_time_s = flags::ParseNumber<double>(f, r.Value());
    } else if (!ApplyRequestFlag(r, o.base) && !ApplyRecoveryFlag(r, o.base.scenario.recovery) &&
               !ApplyRenderFlag(r, o.render)) {
      r.Unknown();
    }
  }
  if (!o.residual_out.empty() && o.calibration_file.empty()) {
    throw flags::UsageError("--residual-out needs --calibration");
  }
  if (o.base.scenario.recovery.enabled && !o.calibration_file.empty()) {
    throw flags::UsageError(
        "--recovery with --calibration: the calibrated methods judge the real vehicle without "
        "the switch");
  }
  if (command == "noise-study" && o.base.scenario.noise.empty()) {
    o.base.scenario.noise.push_back({sim::MeasuredVariable::kDepth,
                                     sim::NoiseDistribution::kUniform, 0.224 * sim::kFeetToMeters});
  }
  return o;
}

}  // namespace

int RunCampaignCommand(const std::string& command, const std::vector<std::string>& args,
                       std::ostream& out, std::ostream& err, const CampaignExecution* execution) {
  const CampaignCommandOptions o = Parse(command, args);
  if (o.help) {
    out << Usage(command);
    return 0;
  }
  std::vector<experiment::PlannedRun> plan =
      command == "sweep"   ? experiment::PlanSweep(o.base, o.sweep)
      : command == "study" ? experiment::PlanParameterStudy(o.base, o.study)
                           : experiment::PlanNoiseStudy(o.base, o.noise);
  for (const auto& p : plan) p.request.Validate();
  std::optional<experiment::Calibration> calibration;
  if (!o.calibration_file.empty()) {
    calibration = ReadCalibrationFile(o.calibration_file);
    const std::string calibrated = api::ScenarioHash(calibration->scenario);
    if (api::ScenarioHash(o.base.scenario) != calibrated) {
      throw flags::UsageError("the request flags give another scenario than the one " +
                              o.calibration_file +
                              " was calibrated on (apart from faults and noise seed): pass the "
                              "flags the calibration was made with");
    }
  }
  ProgressLine progress(err, "runs", !o.quiet && isatty(STDERR_FILENO));
  auto options = ReportingTo<experiment::CampaignOptions>(progress, o.threads);
  if (calibration) options.calibration = &*calibration;
  const auto started = std::chrono::steady_clock::now();
  std::optional<experiment::CampaignResult> gathered;
  if (execution) {
    gathered = execution->run(plan, options);
    if (!gathered) return 0;  // Another process writes the outputs.
  } else {
    gathered = experiment::RunCampaign(std::move(plan), options);
  }
  const experiment::CampaignResult& result = *gathered;
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  experiment::WriteCampaignSummary(out, result.summary);
  if (result.recovery) experiment::WriteRecoverySummary(out, *result.recovery);
  if (calibration) {
    out << "\nresidual methods of " << o.calibration_file << ":\n"
        << MethodOutcomeTable(result.residual_summaries);
  }
  out << "wall time " << wall_s << " s on ";
  if (execution && execution->processes > 1) out << execution->processes << " processes of ";
  out << o.threads << " threads";
  if (execution && execution->detail) out << execution->detail();
  out << '\n';
  if (!o.residual_out.empty()) {
    std::ofstream file(o.residual_out);
    file << nlohmann::json{{"methods", api::MethodSummariesToJson(result.residual_summaries)},
                           {"runs", api::CampaignResidualRunsToJson(result)}}
                .dump(1)
         << '\n';
    if (!file) throw flags::UsageError("cannot write " + o.residual_out);
  }
  if (!o.records_out.empty()) {
    std::ofstream file(o.records_out);
    if (!file) throw flags::UsageError("cannot write " + o.records_out);
    experiment::WriteCampaignRecordsCsv(file, result.runs);
  }
  if (!o.plot_out.empty()) {
    render::Renderer renderer;
    render::WriteFileAtomically(
        o.plot_out, command == "study"
                        ? renderer.RenderStudyPng(experiment::StudyFigure(result), o.render)
                        : renderer.RenderSweepPng(experiment::SweepFigure(result), o.render));
  }
  return 0;
}

}  // namespace subfdc::cli
