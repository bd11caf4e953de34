#include "cli/recovery_report_command.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <thread>

#include "cli/report_format.h"
#include "experiment/campaign.h"
#include "experiment/figure_inputs.h"
#include "experiment/run_experiment.h"
#include "flags/option_table.h"
#include "render/png_codec.h"
#include "render/renderer.h"
#include "sim/reconfigured_autopilot.h"

namespace subfdc::cli {

namespace {

using sim::FaultKind;

constexpr double kFt = sim::kFeetToMeters;
constexpr double kKn = sim::kKnotsToMetersPerSecond;
constexpr double kDeg = sim::kDegToRad;
constexpr double kJamS = 250.0;
// A delay past the run's end: the switch never comes, the figures are those of a run without it.
constexpr double kNoSwitchDelayS = 5000.0;

// The sweeps' fault times: the paper's 50-600 s, every 5 s rather than every 0.25 s, since every
// run flies the whole maneuver once recovery is on.
constexpr double kSweepFirstS = 50.0, kSweepLastS = 600.0, kSweepStepS = 5.0;

struct ReportOptions {
  std::string out = "docs/recovery.md";
  std::string figures_dir = "docs/figures";
  bool quiet = false;
  bool help = false;
};

const flags::OptionTable<ReportOptions>& Flags() {
  static const auto table =
      flags::OptionTable<ReportOptions>()
          .Text("out", &ReportOptions::out, "FILE.md", "the report")
          .Text("figures-dir", &ReportOptions::figures_dir, "DIR", "its figures")
          .Switch("quiet", &ReportOptions::quiet, "no progress output");
  return table;
}

std::string Usage() {
  return R"(usage: subfdc recovery-report [options]

Flies the paper's jams at 250 s with and without the autopilot reconfigured after the detector's
classification (recovery delays, speed reductions, a wrong class), computes the bow planes'
authority over a stern plane jam by speed from the linearization, and writes docs/recovery.md:
every number in it comes from this run.
)" + Flags().Help(ReportOptions{});
}

ReportOptions Parse(const std::vector<std::string>& args) {
  ReportOptions o;
  flags::FlagReader r(args);
  while (r.Next()) {
    if (r.flag() == "--help" || r.flag() == "-h") {
      o.help = true;
    } else if (!Flags().Apply(r, o)) {
      r.Unknown();
    }
  }
  return o;
}

struct Case {
  std::string label;
  double delay_s;
  std::optional<double> speed_kn;
  double ramp_kn_s = 0.1;
};

experiment::RunRequest Request(const Case& c) {
  experiment::RunRequest request = experiment::PaperRunRequest();
  auto& recovery = request.scenario.recovery;
  recovery.enabled = true;
  recovery.delay_s = c.delay_s;
  if (c.speed_kn) recovery.speed_after_m_s = *c.speed_kn * kKn;
  recovery.ramp_m_s2 = c.ramp_kn_s * kKn;
  return request;
}

experiment::RunResult Fly(FaultKind kind, const Case& c) {
  experiment::RunRequest request = Request(c);
  request.scenario.faults = {{kind, kJamS, std::nullopt}};
  return experiment::RunExperiment(request);
}

std::string RecoveryFlags(const Case& c) {
  std::string flags = "--recovery --recovery-delay-s " + Fixed(c.delay_s, 0);
  if (c.speed_kn) {
    flags += " --recovery-speed-kn " + Fixed(*c.speed_kn, 0) + " --recovery-ramp-kn-s " +
             Fixed(c.ramp_kn_s, 1);
  }
  return flags;
}

std::string Command(FaultKind kind, const Case& c) {
  return "`subfdc run --fault " + std::string(sim::FaultKindName(kind)) + "@250 " +
         RecoveryFlags(c) + "`";
}

std::string SwitchTime(const experiment::RecoveryOutcome& r) {
  return r.switch_t_s ? Fixed(*r.switch_t_s, 3) : "none";
}

std::string Return(const experiment::RecoveryOutcome& r) {
  if (!r.return_within_band_s) return "no";
  if (*r.return_within_band_s == 0.0) return "never left it";
  return Fixed(*r.return_within_band_s, 1) + " s after the switch";
}

void SternPlaneTable(std::ostream& md) {
  const std::vector<Case> cases = {
      {"no switch", kNoSwitchDelayS, std::nullopt},
      {"12 kn, delay 0 s", 0.0, std::nullopt},
      {"12 kn, delay 10 s", 10.0, std::nullopt},
      {"12 kn, delay 30 s", 30.0, std::nullopt},
      {"12 kn, delay 60 s", 60.0, std::nullopt},
      {"10 kn, delay 0 s", 0.0, 10.0},
      {"8 kn, delay 0 s", 0.0, 8.0},
      {"8 kn, delay 60 s", 60.0, 8.0},
      {"6 kn, delay 0 s", 0.0, 6.0},
      {"6 kn, delay 10 s", 10.0, 6.0},
      {"6 kn, delay 30 s", 30.0, 6.0},
      {"6 kn, delay 60 s", 60.0, 6.0},
      {"6 kn at 0.5 kn/s, delay 0 s", 0.0, 6.0, 0.5},
      {"4 kn, delay 0 s", 0.0, 4.0},
  };
  md << "| case | switch (s) | peak depth excursion (ft) | cut | depth error at the end (ft) "
        "| back within 50 ft to the end | peak pitch (deg) | peak roll (deg) | bow planes at "
        "the end (deg) | depth rate at the end (ft/s) |\n"
        "|---|---|---|---|---|---|---|---|---|---|\n";
  double unrecovered_m = 0.0;
  std::ostringstream commands;
  for (const Case& c : cases) {
    const experiment::RunResult run = Fly(FaultKind::kSternPlaneJam, c);
    const experiment::RecoveryOutcome& r = *run.recovery;
    if (!r.switch_t_s) unrecovered_m = r.peak_depth_error_m;
    const sim::VehicleSample& last = run.samples.back().real;
    md << "| " << c.label << " | " << SwitchTime(r) << " | " << Fixed(r.peak_depth_error_m / kFt, 1)
       << " | " << Fixed(unrecovered_m / r.peak_depth_error_m, 1) << "x | "
       << Fixed(r.final_depth_error_m / kFt, 1) << " | " << Return(r) << " | "
       << Fixed(r.peak_pitch_rad / kDeg, 2) << " | " << Fixed(r.peak_roll_rad / kDeg, 2) << " | "
       << Fixed(last.applied_rad[sim::Index(sim::Surface::kBowPlane)] / kDeg, 1) << " | "
       << Fixed(last.true_measured(sim::Index(sim::MeasuredVariable::kDepthRate)) / kFt, 3)
       << " |\n";
    commands << "- " << c.label << ": " << Command(FaultKind::kSternPlaneJam, c) << "\n";
  }
  md << "\nEach row is one run (speeds ramp at 0.1 kn/s unless given; \"no switch\" is a delay "
        "past the run's end):\n\n"
     << commands.str();
}

std::string Spread(const experiment::Spread& s, double unit, int digits) {
  return Fixed(s.median / unit, digits) + " / " + Fixed(s.p95 / unit, digits) + " / " +
         Fixed(s.max / unit, digits);
}

// The median over a sweep's switched runs of (peak before the switch) / (peak after the jam).
double MedianShareBeforeSwitch(const experiment::CampaignResult& sweep, bool depth) {
  std::vector<double> shares;
  for (const auto& run : sweep.runs) {
    if (!run.recovery || !run.recovery->switch_t_s) continue;
    const auto& r = *run.recovery;
    const double peak = depth ? r.peak_depth_error_m : r.peak_heading_error_rad;
    const double before = depth ? r.depth_error_before_switch_m : r.heading_error_before_switch_rad;
    if (peak > 0.0) shares.push_back(before / peak);
  }
  return experiment::SpreadOf(std::move(shares)).median;
}

struct SweepCase {
  Case c;
  experiment::CampaignResult result;
};

// The B.1 (stern plane) or B.2 (rudder) sweep flown under each case, its table, and the figure
// of the quantity that jam disturbs.
void SweepTable(std::ostream& md, FaultKind kind, const std::string& name,
                const std::vector<Case>& cases, const std::string& figures_dir,
                const std::string& prefix, const std::string& figure) {
  experiment::FaultTimeSweep sweep;
  sweep.kind = kind;
  sweep.first_fault_s = kSweepFirstS;
  sweep.last_fault_s = kSweepLastS;
  sweep.step_s = kSweepStepS;
  experiment::CampaignOptions options;
  options.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::vector<SweepCase> flown;
  for (const Case& c : cases) {
    flown.push_back(
        {c, experiment::RunCampaign(experiment::PlanSweep(Request(c), sweep), options)});
  }
  md << "| " << name
     << " | runs | detected correctly | switched (to the jam's controller) | back "
        "within 50 ft at the end | peak depth excursion (ft) | before the switch (ft) | peak "
        "heading error (deg) | before the switch (deg) |\n"
        "|---|---|---|---|---|---|---|---|---|\n";
  std::ostringstream commands;
  std::vector<experiment::LabelledCampaign> labelled;
  for (const SweepCase& f : flown) {
    const experiment::RecoverySummary& r = *f.result.recovery;
    md << "| " << f.c.label << " | " << r.runs << " | " << f.result.summary.correct << " | "
       << r.switched << " (" << r.matching_controller << ") | " << r.back_within_band << " | "
       << Spread(r.peak_depth_error_m, kFt, 1) << " | "
       << Spread(r.depth_error_before_switch_m, kFt, 1) << " | "
       << Spread(r.peak_heading_error_rad, kDeg, 1) << " | "
       << Spread(r.heading_error_before_switch_rad, kDeg, 1) << " |\n";
    commands << "- " << f.c.label << ": `subfdc sweep --kind " << sim::FaultKindName(kind)
             << " --first-s " << Fixed(kSweepFirstS, 0) << " --last-s " << Fixed(kSweepLastS, 0)
             << " --step-s " << Fixed(kSweepStepS, 0) << " " << RecoveryFlags(f.c) << "`\n";
    labelled.push_back({f.c.label, &f.result});
  }
  md << "\nEach excursion as median / p95 / max over the sweep's runs, from the jam on. Each row "
        "is one command:\n\n"
     << commands.str();
  const bool depth = kind != FaultKind::kRudderJam;
  md << "\nThe delay's share: the median over the switched runs of the peak before "
        "the switch over the peak after the jam is ";
  for (std::size_t i = 0; i < flown.size(); ++i) {
    if (flown[i].result.recovery->switched == 0) continue;
    md << Fixed(MedianShareBeforeSwitch(flown[i].result, depth), 2) << " (" << flown[i].c.label
       << ")" << (i + 1 < flown.size() ? ", " : ".\n");
  }
  render::Renderer renderer;
  render::WriteFileAtomically(
      (std::filesystem::path(figures_dir) / figure).string(),
      renderer.RenderStudyPng(
          experiment::RecoveryFigure(labelled, depth ? experiment::RecoveryQuantity::kDepthExcursion
                                                     : experiment::RecoveryQuantity::kHeadingError),
          {}));
  md << "\n![" << name << ": " << (depth ? "depth excursion" : "heading error")
     << " after the jam against its fault time](" << prefix << figure << ")\n";
}

void AuthorityTable(std::ostream& md) {
  const sim::Scenario paper = sim::PaperScenario();
  const sim::NpsAuvModel model(
      sim::ScaleToLength(sim::NpsAuv2Definition(), paper.vehicle_length_m));
  const double limit = sim::SurfaceLimits{}.max_deflection_rad[sim::Index(sim::Surface::kBowPlane)];
  md << "| speed (kn) | bow planes per deg of stern plane (deg) | pitch per deg of stern plane "
        "(deg) | largest stern plane jam the bow planes balance (deg) |\n"
        "|---|---|---|---|\n";
  for (int kn = 4; kn <= 12; ++kn) {
    const sim::ConstantSpeedVehicle vehicle(model, kn * kKn, paper.BuoyancyError(), {});
    const sim::ReconfiguredAutopilot r = sim::DesignReconfiguredAutopilot(
        vehicle, paper.maneuver.depth_m.initial, paper.autopilot, paper.sample_time_s,
        FaultKind::kSternPlaneJam, 1.0 * kDeg);
    const double bow = r.trim_rad[sim::Index(sim::Surface::kBowPlane)];
    md << "| " << kn << " | " << Fixed(bow / kDeg, 2) << " | "
       << Fixed(r.reference_offset(sim::Index(sim::MeasuredVariable::kPitch)) / kDeg, 2) << " | "
       << Fixed(limit / std::abs(bow), 2) << " |\n";
  }
}

void WrongClassTable(std::ostream& md) {
  md << "| jam at 250 s | class chosen | controller flown | frozen angle (deg) | peak heading "
        "error "
        "(deg) | heading error at the end (deg) | peak depth excursion (ft) |\n"
        "|---|---|---|---|---|---|---|\n";
  for (const FaultKind kind : {FaultKind::kBowPlaneJam, FaultKind::kRudderJam}) {
    for (const double delay : {kNoSwitchDelayS, 0.0}) {
      const experiment::RunResult run = Fly(kind, {"", delay, std::nullopt});
      const experiment::RecoveryOutcome& r = *run.recovery;
      md << "| " << sim::FaultKindName(kind) << " | "
         << (run.detection ? run.detection->fault_class : std::string("none")) << " | "
         << (r.controller.empty() ? std::string("none (no switch)") : r.controller) << " | "
         << (r.frozen_angle_rad ? Fixed(*r.frozen_angle_rad / kDeg, 2) : std::string("-")) << " | "
         << Fixed(r.peak_heading_error_rad / kDeg, 1) << " | "
         << Fixed(r.final_heading_error_rad / kDeg, 1) << " | "
         << Fixed(r.peak_depth_error_m / kFt, 1) << " |\n";
    }
  }
}

// The stern plane jam at 250 s slowed to 6 kn 30 s after the classification (so that the switch
// stands apart from the detection): its motions and its path, the switch marked.
void SwitchFigures(std::ostream& md, const std::string& figures_dir, const std::string& prefix) {
  const Case slowed{"", 30.0, 6.0};
  const experiment::RunResult run = Fly(FaultKind::kSternPlaneJam, slowed);
  render::Renderer renderer;
  const auto write = [&](const std::string& name, const std::vector<std::uint8_t>& png) {
    render::WriteFileAtomically((std::filesystem::path(figures_dir) / name).string(), png);
  };
  render::TimeSeriesFigureData series = experiment::TimeSeriesFigure(run);
  series.title = "Stern plane jam at 250 s, recovered at 6 kn 30 s after the classification";
  write("recovery_stern_plane_6kn_delay30_timeseries.png",
        renderer.RenderTimeSeriesPng(series, {}));
  render::TrajectoryFigureData path = experiment::TrajectoryFigure(run);
  path.title = "Stern plane jam at 250 s, recovered at 6 kn 30 s after the classification";
  write("recovery_stern_plane_6kn_delay30_trajectory.png", renderer.RenderTrajectoryPng(path, {}));
  md << "The run of the row \"6 kn, delay 30 s\" (`"
     << "subfdc run --fault stern_plane_jam@250 " << RecoveryFlags(slowed) << " --plot-dir DIR"
     << "`), the switch marked:\n\n"
     << "![motions and surfaces, the switch marked](" << prefix
     << "recovery_stern_plane_6kn_delay30_timeseries.png)\n\n"
     << "![the paths, the switch marked](" << prefix
     << "recovery_stern_plane_6kn_delay30_trajectory.png)\n";
}

std::string Report(const ReportOptions& o) {
  std::filesystem::create_directories(o.figures_dir);
  const auto report_dir = std::filesystem::absolute(o.out).parent_path();
  const std::string prefix =
      std::filesystem::relative(std::filesystem::absolute(o.figures_dir), report_dir).string() +
      "/";
  std::ostringstream md;
  md << "# Recovery after the diagnosis\n\n"
        "Generated by `build/bin/subfdc recovery-report` (the CTest `docs.recovery_is_current` "
        "fails when this copy differs); every number is that command's. The paper's scenario and "
        "detector; the fields and the reconfigured controller are described in docs/api.md, "
        "\"Recovery\" (`sim/reconfigured_autopilot.h`). Figures are taken from the jam's time on, "
        "on the true motion; \"cut\" is the run without a switch's peak over the row's.\n\n"
        "## The stern plane jam at 250 s\n\n";
  SternPlaneTable(md);
  md << "\n";
  SwitchFigures(md, o.figures_dir, prefix);
  md << "\n## The B.1 and B.2 sweeps with and without recovery\n\n"
        "The paper's sweeps (Section 3.B) with every run flown to the end of the maneuver "
        "(1000 s): fault times "
     << Fixed(kSweepFirstS, 0) << " to " << Fixed(kSweepLastS, 0) << " s every "
     << Fixed(kSweepStepS, 0)
     << " s. \"No switch\" keeps the nominal autopilot (a recovery delay past the run's end); "
        "the others switch at the classification or 30 s after it, slowing to 6 kn at 0.1 kn/s "
        "where a speed is given. "
        "\"Before the switch\" is the peak from the jam until the switch: what the detection "
        "and decision delay leave to the jam alone; with no switch it is the whole peak. "
        "\"Back within 50 ft at the end\" counts the runs whose last sample lies within 50 ft "
        "of the depth reference (a jam late in the dive may never have left the band).\n\n";
  const std::vector<Case> sweep_cases = {{"no switch", kNoSwitchDelayS, std::nullopt},
                                         {"12 kn, delay 0 s", 0.0, std::nullopt},
                                         {"6 kn, delay 0 s", 0.0, 6.0},
                                         {"6 kn, delay 30 s", 30.0, 6.0}};
  SweepTable(md, FaultKind::kSternPlaneJam, "B.1 (stern plane jam)", sweep_cases, o.figures_dir,
             prefix, "recovery_b1_depth.png");
  md << "\n";
  SweepTable(md, FaultKind::kRudderJam, "B.2 (rudder jam)", sweep_cases, o.figures_dir, prefix,
             "recovery_b2_heading.png");
  md << "\n## What bounds it: the bow planes' authority\n\n"
        "The trim of the reconfigured controller for 1 deg of stern plane, from the "
        "linearization at each speed (`DesignReconfiguredAutopilot`), and the largest jam the "
        "bow planes balance within their 25 deg limit. Hydrodynamic moments scale with U^2 and "
        "the hydrostatic restoring moment does not: where the bow planes' steady effect on depth "
        "changes sign, between two of these speeds, they can balance almost nothing.\n\n";
  AuthorityTable(md);
  md << "\n## A wrong class, and a jam with nothing left to steer\n\n"
        "The paper's detector has no bow plane group; the class it chooses picks the controller "
        "(delay 0), against the run without a switch:\n\n";
  WrongClassTable(md);
  md << "\n## Not in this report\n\n"
        "Recovery driven by a calibration's residual methods (only the paper's detector drives "
        "the switch), the propeller of the surge-dynamics model as the speed lever (the "
        "constant-speed model's U is ramped instead), and heading control after a rudder jam "
        "(no input is left for it).\n";
  return md.str();
}

}  // namespace

int RunRecoveryReportCommand(const std::vector<std::string>& args, std::ostream& out,
                             std::ostream& err) {
  const ReportOptions o = Parse(args);
  if (o.help) {
    out << Usage();
    return 0;
  }
  const std::string report = Report(o);
  const auto dir = std::filesystem::path(o.out).parent_path();
  if (!dir.empty()) std::filesystem::create_directories(dir);
  std::ofstream file(o.out);
  file << report;
  if (!file) {
    err << "subfdc recovery-report: cannot write " << o.out << "\n";
    return 1;
  }
  if (!o.quiet) out << "wrote " << o.out << "\n";
  return 0;
}

}  // namespace subfdc::cli
