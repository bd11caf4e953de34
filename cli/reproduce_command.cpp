#include "cli/reproduce_command.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "cli/arguments.h"
#include "cli/progress.h"
#include "experiment/campaign_table.h"
#include "experiment/figure_inputs.h"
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
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  bool help = false;
};

std::string Usage() {
  return R"(usage: subfdc reproduce [options]

Runs the paper's experiments and writes a report with the paper's figures beside ours:
B.1 (2,201 stern plane jams, 50-600 s every 0.25 s), B.2 (the same for the rudder), the Fig. 4
parameter study (stern plane jam at 250 s) and the Section 3.C noise study (uniform +-0.224 ft on
depth; stern plane jam, rudder jam and no fault, for n_var = 1 and 2).
  --out FILE.md            the report (default docs/reproduction.md)
  --figures-dir DIR        its figures (default docs/figures)
  --sweep-step-s DT        fault-time step of B.1 and B.2 (default 0.25, the paper's)
  --noise-seeds N          seeds per case in the noise study (default 20)
  --threads N              worker threads (default: the number of cores)
)";
}

ReproduceOptions Parse(const std::vector<std::string>& args) {
  ReproduceOptions o;
  FlagReader r(args);
  while (r.Next()) {
    const std::string& f = r.flag();
    if (f == "--help" || f == "-h") {
      o.help = true;
    } else if (f == "--out") {
      o.out = r.Value();
    } else if (f == "--figures-dir") {
      o.figures_dir = r.Value();
    } else if (f == "--sweep-step-s") {
      o.sweep_step_s = ParseNumber<double>(f, r.Value());
    } else if (f == "--noise-seeds") {
      o.noise_seeds = ParseNumber<int>(f, r.Value());
    } else if (f == "--threads") {
      o.threads = ParseNumber<int>(f, r.Value());
    } else {
      r.Unknown();
    }
  }
  return o;
}

std::string Fixed(double x, int digits = 2) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, x);
  return buf;
}

std::string Percent(int n, int total) {
  return total ? Fixed(100.0 * n / total, 1) + " %" : "-";
}

struct TimedCampaign {
  experiment::CampaignResult result;
  double wall_s = 0.0;
};

TimedCampaign Run(std::vector<experiment::PlannedRun> plan, const ReproduceOptions& o,
                  const std::string& label, std::ostream& err) {
  err << label << ": " << plan.size() << " runs\n";
  ProgressLine progress(err, "runs", isatty(STDERR_FILENO));
  experiment::CampaignOptions options;
  options.threads = o.threads;
  options.on_progress = [&](std::size_t done, std::size_t total) { progress.Update(done, total); };
  const auto start = std::chrono::steady_clock::now();
  TimedCampaign t{experiment::RunCampaign(std::move(plan), options), 0.0};
  t.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return t;
}

// Rows of a sweep's comparison table: the paper's value (text) and ours.
void SweepTable(std::ostream& md, const detect::CampaignSummary& s, const char* paper_correct,
                const char* paper_miscl, const char* paper_mean, const char* paper_max,
                const char* paper_miscl_mean, const char* paper_miscl_max) {
  md << "| | paper | subfdc |\n|---|---|---|\n";
  md << "| runs | 2,201 | " << s.total << " |\n";
  md << "| correct | " << paper_correct << " | " << s.correct << " (" << Percent(s.correct, s.total)
     << ") |\n";
  md << "| misclassified | " << paper_miscl << " | " << s.misclassified << " |\n";
  md << "| missed | 0 | " << s.missed << " |\n";
  md << "| premature | - | " << s.premature << " |\n";
  md << "| mean delay, correct (s) | " << paper_mean << " | " << Fixed(s.correct_delay.mean_s)
     << " |\n";
  md << "| median delay, correct (s) | - | " << Fixed(s.correct_delay.median_s) << " |\n";
  md << "| max delay, correct (s) | " << paper_max << " | " << Fixed(s.correct_delay.max_s)
     << " |\n";
  md << "| mean delay, misclassified (s) | " << paper_miscl_mean << " | "
     << (s.misclassified ? Fixed(s.misclassified_delay.mean_s) : "-") << " |\n";
  md << "| max delay, misclassified (s) | " << paper_miscl_max << " | "
     << (s.misclassified ? Fixed(s.misclassified_delay.max_s) : "-") << " |\n\n";
}

void ListUnusual(std::ostream& md, const experiment::CampaignResult& c) {
  int listed = 0;
  for (const auto& run : c.runs) {
    if (run.record.outcome == detect::RunOutcome::kCorrect && run.error.empty()) continue;
    if (listed++ == 0)
      md << "Runs that were not correct:\n\n| fault time (s) | outcome | class | detected at (s) "
            "|\n|---|---|---|---|\n";
    if (listed > 40) continue;
    md << "| " << Fixed(*run.fault_time_s) << " | "
       << (run.error.empty() ? detect::ToString(run.record.outcome) : "error") << " | "
       << run.record.detected_class << " | "
       << (run.record.detection_time_s ? Fixed(*run.record.detection_time_s, 3) : "-") << " |\n";
  }
  if (listed > 40) md << "| ... | " << listed - 40 << " more | | |\n";
  if (listed) md << '\n';
}

std::filesystem::path ReportDir(const ReproduceOptions& o) {
  const auto dir = std::filesystem::path(o.out).parent_path();
  return dir.empty() ? std::filesystem::path(".") : dir;
}

// Writes the figure and returns its path relative to the report, for the Markdown link.
std::string Figure(const ReproduceOptions& o, const std::string& name,
                   const std::vector<std::uint8_t>& png) {
  std::filesystem::create_directories(o.figures_dir);
  const auto path = std::filesystem::path(o.figures_dir) / name;
  render::WriteFileAtomically(path.string(), png);
  return std::filesystem::relative(path, ReportDir(o)).string();
}

}  // namespace

int RunReproduceCommand(const std::vector<std::string>& args, std::ostream& out,
                        std::ostream& err) {
  ReproduceOptions o;
  try {
    o = Parse(args);
    if (o.help) {
      out << Usage();
      return 0;
    }
  } catch (const UsageError& e) {
    err << "subfdc reproduce: " << e.what() << '\n';
    return 2;
  }
  try {
    const experiment::RunRequest base = experiment::PaperRunRequest();
    experiment::FaultTimeSweep b1;
    b1.step_s = o.sweep_step_s;
    experiment::FaultTimeSweep b2 = b1;
    b2.kind = sim::FaultKind::kRudderJam;
    const TimedCampaign sweep1 =
        Run(experiment::PlanSweep(base, b1), o, "B.1 stern plane jams", err);
    const TimedCampaign sweep2 = Run(experiment::PlanSweep(base, b2), o, "B.2 rudder jams", err);
    const TimedCampaign study =
        Run(experiment::PlanParameterStudy(base, {}), o, "Fig. 4 study", err);
    const TimedCampaign rudder_study = [&] {
      experiment::ParameterStudy s;
      s.kind = sim::FaultKind::kRudderJam;
      return Run(experiment::PlanParameterStudy(base, s), o, "Fig. 4 study, rudder", err);
    }();
    experiment::RunRequest noisy = base;
    noisy.scenario.noise = {{sim::MeasuredVariable::kDepth, sim::NoiseDistribution::kUniform,
                             0.224 * sim::kFeetToMeters}};
    experiment::NoiseStudy ns;
    ns.seeds = o.noise_seeds;
    std::vector<TimedCampaign> noise;
    for (const int n_var : {2, 1}) {
      experiment::RunRequest r = noisy;
      r.detector.components = detect::FixedComponents{n_var};
      noise.push_back(Run(experiment::PlanNoiseStudy(r, ns), o,
                          "noise study n_var = " + std::to_string(n_var), err));
    }

    render::Renderer renderer;
    std::ostringstream md;
    md << "# Reproduction of the paper's experiments\n\n"
          "Generated by `build/bin/subfdc reproduce` (see `subfdc reproduce --help`); do not edit "
          "by "
          "hand. Vehicle: the NPS AUV II scaled to "
       << base.scenario.vehicle_length_m
       << " m (README, \"Vehicle length\"), the paper's 12-knot maneuver 200 -> 600 ft with a "
          "120 deg starboard turn, 1000 s at 0.125 s, LQR autopilot, detector n_var = 2, "
          "n_obsv = 17, alpha = 0.05, groups {depth, pitch} and {roll, yaw}, unless a section says "
          "otherwise. Each campaign run stops at its first detection.\n\n";

    md << "## B.1 Stern plane jams (Fig. 3)\n\n";
    SweepTable(md, sweep1.result.summary, "2,187 (99.3 %)", "14 (as rudder jams)", "4.45", "14",
               "8.30", "12.4");
    ListUnusual(md, sweep1.result);
    md << "![B.1 sweep]("
       << Figure(o, "reproduction_b1_sweep.png",
                 renderer.RenderSweepPng(experiment::SweepFigure(sweep1.result), {}))
       << ")\n\nWall time " << Fixed(sweep1.wall_s, 1) << " s on " << o.threads << " threads.\n\n";

    md << "## B.2 Rudder jams\n\n";
    SweepTable(md, sweep2.result.summary, "2,201 (100 %)", "0", "4.23", "15.9", "-", "-");
    ListUnusual(md, sweep2.result);
    md << "![B.2 sweep]("
       << Figure(o, "reproduction_b2_sweep.png",
                 renderer.RenderSweepPng(experiment::SweepFigure(sweep2.result), {}))
       << ")\n\nWall time " << Fixed(sweep2.wall_s, 1) << " s on " << o.threads << " threads.\n\n";

    md << "## Fig. 4 parameter study (jam at 250 s)\n\n"
          "Detection delay (s) for each n_obsv - n_var; the paper shows these as a plot: delays "
          "shorter with n_var = 2 than with n_var = 1, and for n_var = 1 the 95 % and 99 % results "
          "differing by one block for the first four block lengths, equal beyond.\n\n";
    for (const auto* campaign : {&study, &rudder_study}) {
      md << (campaign == &study ? "Stern plane jam:\n\n"
                                : "Rudder jam (the paper reports \"very similar results\"):\n\n");
      md << "| n_var | alpha | 10 | 15 | 20 | 25 | 30 | 40 | 60 "
            "|\n|---|---|---|---|---|---|---|---|---|\n";
      for (std::size_t i = 0; i < campaign->result.runs.size(); i += 7 * 2) {
        for (int a = 0; a < 2; ++a) {
          const auto& first = campaign->result.runs[i + a];
          md << "| " << first.n_var << " | " << first.alpha << " |";
          for (std::size_t k = 0; k < 7 && i + a + 2 * k < campaign->result.runs.size(); ++k) {
            const auto& run = campaign->result.runs[i + a + 2 * k];
            md << ' '
               << (run.record.detection_time_s
                       ? Fixed(*run.record.detection_time_s - *run.fault_time_s)
                       : "missed")
               << (run.record.outcome == detect::RunOutcome::kMisclassified ? " (m)" : "") << " |";
          }
          md << '\n';
        }
      }
      md << "\n(m): misclassified.\n\n";
    }
    md << "![Fig. 4 study]("
       << Figure(o, "reproduction_study.png",
                 renderer.RenderStudyPng(experiment::StudyFigure(study.result), {}))
       << ")\n\n";

    md << "## Section 3.C measurement noise\n\n"
          "Uniform noise of +-0.224 ft on depth, fed to the controller; "
       << o.noise_seeds
       << " seeds per case, faults at 250 s, n_obsv = 17, alpha = 0.05. The paper reports, for "
          "n_var = 2, premature detection in every simulation, every stern plane jam classified "
          "as a rudder jam, and a false alarm (as a rudder jam) in every run without a fault; with "
          "fewer variables detection and correct classification \"are still possible\" with longer "
          "delays.\n\n"
          "| n_var | case | correct | misclassified | missed | premature | false alarm | mean "
          "delay, correct (s) |\n"
          "|---|---|---|---|---|---|---|---|\n";
    for (std::size_t k = 0; k < noise.size(); ++k) {
      const int n_var = k == 0 ? 2 : 1;
      for (const char* kind : {"stern_plane_jam", "rudder_jam", ""}) {
        std::vector<detect::RunRecord> records;
        for (const auto& run : noise[k].result.runs) {
          if (run.error.empty() && run.record.expected_class == kind) records.push_back(run.record);
        }
        const auto s = detect::Summarize(records);
        md << "| " << n_var << " | " << (*kind ? kind : "no fault") << " | " << s.correct << " | "
           << s.misclassified << " | " << s.missed << " | " << s.premature << " | " << s.false_alarm
           << " | " << (s.correct ? Fixed(s.correct_delay.mean_s) : "-") << " |\n";
      }
    }
    md << '\n';
    // The account of the differences is prose kept beside the report, written from these numbers.
    if (std::ifstream notes{ReportDir(o) / "reproduction-notes.md"}) md << notes.rdbuf();

    std::ofstream file(o.out);
    if (!file) throw UsageError("cannot write " + o.out);
    file << md.str();
    out << "wrote " << o.out << '\n';
  } catch (const UsageError& e) {
    err << "subfdc reproduce: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    err << "subfdc reproduce: failed: " << e.what() << '\n';
    return 1;
  }
  return 0;
}

}  // namespace subfdc::cli
