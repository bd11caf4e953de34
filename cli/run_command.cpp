#include "cli/run_command.h"

#include <filesystem>
#include <fstream>

#include "api/results_json.h"
#include "api/run_request_json.h"
#include "cli/figure_output.h"
#include "cli/request_flags.h"
#include "experiment/figure_inputs.h"
#include "experiment/sample_table.h"
#include "flags/flag_reader.h"
#include "render/png_codec.h"
#include "render/renderer.h"

namespace subfdc::cli {

namespace {

struct RunCommandOptions {
  experiment::RunRequest request = experiment::PaperRunRequest();
  std::string samples_out, blocks_out, plot_dir;
  render::RenderOptions render;
  bool help = false;
  bool print_request = false;
};

std::string Usage() {
  return "usage: subfdc run [options]\n\n"
         "Simulates the basis and the real vehicle on the paper's maneuver, runs the T^2 detector\n"
         "block by block and prints the detection time, the class and the outcome.\n\n" +
         RequestFlagsUsage() + RecoveryFlagsUsage() +
         R"(Output:
  --samples-out FILE.csv           every sample of both vehicles (units in the column names)
  --blocks-out FILE.csv            T^2_sum and threshold per group and block, and the decision
  --plot-dir DIR                   write trajectory.png, statistics.png and timeseries.png
  --print-request                  print the run request as JSON, every default spelled out, and
                                   exit (edit it and pass it back with --request)
)" + RenderFlagsUsage() +
         "\nExit status: 0 on success (fault detected or not), 2 on bad flags or scenario, 1 if "
         "the\n"
         "simulation fails.\n";
}

RunCommandOptions Parse(const std::vector<std::string>& args) {
  RunCommandOptions o;
  flags::FlagReader r(args);
  while (r.Next()) {
    if (r.flag() == "--help" || r.flag() == "-h") {
      o.help = true;
    } else if (r.flag() == "--paper") {
      r.NoValue();
    } else if (r.flag() == "--print-request") {
      r.NoValue();
      o.print_request = true;
    } else if (r.flag() == "--samples-out") {
      o.samples_out = r.Value();
    } else if (r.flag() == "--blocks-out") {
      o.blocks_out = r.Value();
    } else if (r.flag() == "--plot-dir") {
      o.plot_dir = r.Value();
    } else if (!ApplyRequestFlag(r, o.request) &&
               !ApplyRecoveryFlag(r, o.request.scenario.recovery) &&
               !ApplyRenderFlag(r, o.render)) {
      r.Unknown();
    }
  }
  return o;
}

std::ofstream OpenOutput(const std::string& path) {
  std::ofstream out(path);
  if (!out) throw flags::UsageError("cannot write " + path);
  return out;
}

void PrintSummary(std::ostream& out, const experiment::RunResult& r) {
  const auto& rec = r.record;
  out << "fault: ";
  if (rec.fault_time_s) {
    out << rec.expected_class << " at " << *rec.fault_time_s << " s\n";
  } else {
    out << "none\n";
  }
  out << "detection: ";
  if (rec.detection_time_s) {
    out << rec.detected_class << " at " << *rec.detection_time_s << " s";
    if (rec.fault_time_s)
      out << " (" << *rec.detection_time_s - *rec.fault_time_s << " s after the fault)";
    out << '\n';
  } else {
    out << "none by " << rec.run_end_s << " s\n";
  }
  out << "outcome: " << detect::ToString(rec.outcome) << '\n';
  out << "blocks: " << r.blocks.size() << ", samples: " << r.samples_simulated << '\n';
  if (r.recovery) out << "recovery: " << api::RecoveryToJson(*r.recovery).dump() << '\n';
}

}  // namespace

int RunRunCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream&) {
  RunCommandOptions o = Parse(args);
  if (o.help) {
    out << Usage();
    return 0;
  }
  o.request.Validate();
  if (o.print_request) {
    out << api::ToJson(o.request).dump(2) << '\n';
    return 0;
  }
  const experiment::RunResult result = experiment::RunExperiment(o.request);
  PrintSummary(out, result);
  if (!o.samples_out.empty()) {
    auto file = OpenOutput(o.samples_out);
    experiment::WriteSamplesCsv(file, result.samples);
  }
  if (!o.blocks_out.empty()) {
    auto file = OpenOutput(o.blocks_out);
    experiment::WriteBlocksCsv(file, result.blocks, api::GroupNames(o.request.detector));
  }
  if (!o.plot_dir.empty()) {
    std::filesystem::create_directories(o.plot_dir);
    render::Renderer renderer;
    const std::filesystem::path dir(o.plot_dir);
    render::WriteFileAtomically(
        (dir / "trajectory.png").string(),
        renderer.RenderTrajectoryPng(experiment::TrajectoryFigure(result), o.render));
    render::WriteFileAtomically(
        (dir / "statistics.png").string(),
        renderer.RenderStatisticsPng(experiment::StatisticsFigure(result, o.request.detector),
                                     o.render));
    render::WriteFileAtomically(
        (dir / "timeseries.png").string(),
        renderer.RenderTimeSeriesPng(experiment::TimeSeriesFigure(result), o.render));
  }
  return 0;
}

}  // namespace subfdc::cli
