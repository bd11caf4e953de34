#include "cli/recovery_report_command.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "cli/arguments.h"
#include "cli/report_format.h"
#include "experiment/run_experiment.h"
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

struct ReportOptions {
  std::string out = "docs/recovery.md";
  bool quiet = false;
  bool help = false;
};

std::string Usage() {
  return R"(usage: subfdc recovery-report [options]

Flies the paper's jams at 250 s with and without the autopilot reconfigured after the detector's
classification (recovery delays, speed reductions, a wrong class), computes the bow planes'
authority over a stern plane jam by speed from the linearization, and writes docs/recovery.md:
every number in it comes from this run.
  --out FILE.md            the report (default docs/recovery.md)
  --quiet                  no progress output
)";
}

ReportOptions Parse(const std::vector<std::string>& args) {
  ReportOptions o;
  FlagReader r(args);
  while (r.Next()) {
    if (r.flag() == "--help" || r.flag() == "-h") {
      o.help = true;
    } else if (r.flag() == "--out") {
      o.out = r.Value();
    } else if (r.flag() == "--quiet") {
      r.NoValue();
      o.quiet = true;
    } else {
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

experiment::RunResult Fly(FaultKind kind, const Case& c) {
  experiment::RunRequest request = experiment::PaperRunRequest();
  request.scenario.faults = {{kind, kJamS, std::nullopt}};
  auto& recovery = request.scenario.recovery;
  recovery.enabled = true;
  recovery.delay_s = c.delay_s;
  if (c.speed_kn) recovery.speed_after_m_s = *c.speed_kn * kKn;
  recovery.ramp_m_s2 = c.ramp_kn_s * kKn;
  return experiment::RunExperiment(request);
}

std::string Command(FaultKind kind, const Case& c) {
  std::string command = "`subfdc run --fault " + std::string(sim::FaultKindName(kind)) + "@250 " +
                        "--recovery --recovery-delay-s " + Fixed(c.delay_s, 0);
  if (c.speed_kn) {
    command += " --recovery-speed-kn " + Fixed(*c.speed_kn, 0) + " --recovery-ramp-kn-s " +
               Fixed(c.ramp_kn_s, 1);
  }
  return command + "`";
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

std::string Report() {
  std::ostringstream md;
  md << "# Recovery after the diagnosis\n\n"
        "Generated by `build/bin/subfdc recovery-report` (the CTest `docs.recovery_is_current` "
        "fails when this copy differs); every number is that command's. The paper's scenario and "
        "detector; the fields and the reconfigured controller are described in docs/api.md, "
        "\"Recovery\" (`sim/reconfigured_autopilot.h`). Figures are taken from the jam's time on, "
        "on the true motion; \"cut\" is the run without a switch's peak over the row's.\n\n"
        "## The stern plane jam at 250 s\n\n";
  SternPlaneTable(md);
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
        "The B.1 and B.2 sweeps with recovery, the figures marking the switch, and recovery "
        "driven by a calibration's residual methods.\n";
  return md.str();
}

}  // namespace

int RunRecoveryReportCommand(const std::vector<std::string>& args, std::ostream& out,
                             std::ostream& err) {
  ReportOptions o;
  try {
    o = Parse(args);
  } catch (const UsageError& e) {
    err << "subfdc recovery-report: " << e.what() << "\n";
    return 2;
  }
  if (o.help) {
    out << Usage();
    return 0;
  }
  try {
    const std::string report = Report();
    const auto dir = std::filesystem::path(o.out).parent_path();
    if (!dir.empty()) std::filesystem::create_directories(dir);
    std::ofstream file(o.out);
    file << report;
    if (!file) {
      err << "subfdc recovery-report: cannot write " << o.out << "\n";
      return 1;
    }
    if (!o.quiet) out << "wrote " << o.out << "\n";
  } catch (const std::exception& e) {
    err << "subfdc recovery-report: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace subfdc::cli
