#include "cli/reproduction_report.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "cli/report_format.h"
#include "sim/environment.h"

namespace subfdc::cli {

namespace {

constexpr int kDepth = sim::Index(sim::MeasuredVariable::kDepth);
constexpr int kPitch = sim::Index(sim::MeasuredVariable::kPitch);

/// Two significant digits, e.g. "7.6e-08".
std::string Sci(double x) {
  return Significant(x, 2);
}

std::string General(double x) {
  return Significant(x, 4);
}

double Ft(double m) {
  return m / sim::kFeetToMeters;
}
double Deg(double rad) {
  return rad / sim::kDegToRad;
}

std::optional<double> Delay(const experiment::CampaignRun& run) {
  if (!run.record.detection_time_s || !run.fault_time_s) return std::nullopt;
  return *run.record.detection_time_s - *run.fault_time_s;
}

/// Fault times grouped into ranges of consecutive sweep points: "536-538, 564-600".
std::string Ranges(const std::vector<double>& times, double step_s) {
  if (times.empty()) return "-";
  std::string out;
  std::size_t i = 0;
  while (i < times.size()) {
    std::size_t j = i;
    while (j + 1 < times.size() && times[j + 1] - times[j] <= step_s * 1.5) ++j;
    if (!out.empty()) out += ", ";
    out += General(times[i]);
    if (j > i) out += "-" + General(times[j]);
    i = j + 1;
  }
  return out;
}

std::vector<double> FaultTimesWith(const experiment::CampaignResult& c, detect::RunOutcome o) {
  std::vector<double> t;
  for (const auto& run : c.runs) {
    if (run.error.empty() && run.record.outcome == o && run.fault_time_s) {
      t.push_back(*run.fault_time_s);
    }
  }
  return t;
}

std::string SummaryOf(const experiment::RunRequest& base) {
  const auto& d = base.detector;
  const int n_var = std::get<detect::FixedComponents>(d.components).n_var;
  std::ostringstream md;
  md << "Vehicle: the NPS AUV II scaled to " << General(base.scenario.vehicle_length_m)
     << " m (README, \"Vehicle length\"), the paper's 12-knot maneuver 200 -> 600 ft with a "
        "120 deg starboard turn, "
     << General(base.scenario.maneuver.duration_s) << " s at "
     << General(base.scenario.sample_time_s) << " s, LQR autopilot, detector n_var = " << n_var
     << ", n_obsv = " << d.n_obsv << ", alpha = " << General(d.alpha)
     << ", groups {depth, pitch} and {roll, yaw}, unless a section says otherwise. Each campaign "
        "run stops at its first detection.";
  return md.str();
}

// Rows of a sweep's comparison table: the paper's value (text) and ours.
struct PaperSweep {
  const char* correct;
  const char* misclassified;
  const char* mean;
  const char* max;
  const char* misclassified_mean;
  const char* misclassified_max;
};

void SweepTable(std::ostream& md, const detect::CampaignSummary& s, const PaperSweep& p) {
  md << "| | paper | subfdc |\n|---|---|---|\n";
  md << "| runs | 2,201 | " << s.total << " |\n";
  md << "| correct | " << p.correct << " | " << s.correct << " (" << Percent(s.correct, s.total)
     << ") |\n";
  md << "| misclassified | " << p.misclassified << " | " << s.misclassified << " |\n";
  md << "| missed | 0 | " << s.missed << " |\n";
  md << "| premature | - | " << s.premature << " |\n";
  md << "| mean delay, correct (s) | " << p.mean << " | " << Fixed(s.correct_delay.mean_s)
     << " |\n";
  md << "| median delay, correct (s) | - | " << Fixed(s.correct_delay.median_s) << " |\n";
  md << "| max delay, correct (s) | " << p.max << " | " << Fixed(s.correct_delay.max_s) << " |\n";
  md << "| mean delay, misclassified (s) | " << p.misclassified_mean << " | "
     << (s.misclassified ? Fixed(s.misclassified_delay.mean_s) : "-") << " |\n";
  md << "| max delay, misclassified (s) | " << p.misclassified_max << " | "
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

/// Fault times at which the delay exceeds twice the mean delay of the correct runs, as ranges:
/// where Fig. 3 has its spikes.
std::string Spikes(const experiment::CampaignResult& c, double step_s) {
  std::vector<double> t;
  const double limit = 2.0 * c.summary.correct_delay.mean_s;
  for (const auto& run : c.runs) {
    const auto d = Delay(run);
    if (d && *d > limit) t.push_back(*run.fault_time_s);
  }
  // Spikes a few seconds apart are one spike.
  return Ranges(t, std::max(step_s, 4.0) / 1.5);
}

/// Times at which the basis surface turns round: its angle is the largest or the smallest within
/// 20 s either side (the first such sample of a plateau), between the first and the last 20 s.
std::string TurnRounds(const DetectionProbe& p, sim::Surface surface) {
  const auto s = static_cast<std::size_t>(sim::Index(surface));
  const auto& samples = p.run.samples;
  const double dt = p.request.scenario.sample_time_s;
  const auto half = static_cast<std::size_t>(std::lround(20.0 / dt));
  std::vector<double> times;
  for (std::size_t k = half; k + half < samples.size(); ++k) {
    const double a = samples[k].basis.applied_rad[s];
    bool largest = true, smallest = true;
    for (std::size_t j = k - half; j <= k + half; ++j) {
      const double b = samples[j].basis.applied_rad[s];
      if (j < k ? b >= a : b > a) largest = false;
      if (j < k ? b <= a : b < a) smallest = false;
    }
    // A surface that is still (the steady tail) does not turn round.
    const double spread = std::abs(samples[k + half].basis.applied_rad[s] - a) +
                          std::abs(samples[k - half].basis.applied_rad[s] - a);
    if ((largest || smallest) && spread > 1e-3 * sim::kDegToRad) times.push_back(samples[k].t_s);
  }
  std::string out;
  for (double t : times) out += (out.empty() ? "" : ", ") + General(t);
  return out.empty() ? "-" : out;
}

/// The group results of the block that decided a probe's run.
const detect::BlockResult* DecidingBlock(const DetectionProbe& p) {
  if (!p.run.detection) return nullptr;
  for (const auto& b : p.run.blocks) {
    if (b.t_end_s == p.run.detection->t_s) return &b;
  }
  return nullptr;
}

std::string GroupState(const detect::GroupBlockResult& g) {
  if (!g.t2_sum) return std::string("undefined (") + detect::ToString(g.status) + ")";
  return "T²_sum " + General(*g.t2_sum) + " against " + General(g.threshold.value_or(0.0));
}

/// At the deciding blocks of a sweep: how often each group exceeded its threshold, both did,
/// and the margin by which the deciding group led (the classification margin, T²_sum minus
/// threshold of the deciding group minus the other's).
struct DecidingBlocks {
  int decided = 0;
  std::array<int, 2> exceeded{};
  int both = 0;
  int other_larger = 0;  ///< Both exceeded and the other group's margin was larger.
  double first_both_s = 0.0, last_both_s = 0.0;
  std::vector<double> lead;  ///< Classification margins of the runs decided by `group`.
};

DecidingBlocks Deciding(const experiment::CampaignResult& c, int group) {
  DecidingBlocks d;
  const int other = 1 - group;
  for (const auto& run : c.runs) {
    const auto& m = run.deciding_margins;
    if (m.size() != 2) continue;
    ++d.decided;
    for (int g = 0; g < 2; ++g) d.exceeded[g] += m[g] && *m[g] > 0.0;
    if (m[0] && m[1] && *m[0] > 0.0 && *m[1] > 0.0) {
      if (d.both++ == 0) d.first_both_s = *run.fault_time_s;
      d.last_both_s = *run.fault_time_s;
      d.other_larger += *m[other] > *m[group];
    }
    if (m[group] && m[other] && *m[group] >= *m[other]) d.lead.push_back(*m[group] - *m[other]);
  }
  return d;
}

/// Counts of classification margins in decades, as Markdown table rows.
std::string LeadHistogram(const std::vector<double>& lead) {
  const std::array<double, 5> edges = {1.0, 10.0, 100.0, 1000.0, 10000.0};
  std::array<int, 6> count{};
  for (double x : lead) {
    std::size_t k = 0;
    while (k < edges.size() && x >= edges[k]) ++k;
    ++count[k];
  }
  std::string row = "| " + std::to_string(count[0]);
  for (std::size_t k = 1; k < count.size(); ++k) row += " | " + std::to_string(count[k]);
  return row + " |";
}

void DecidingParagraph(std::ostream& md, const experiment::CampaignResult& c, int group,
                       const char* sweep) {
  const DecidingBlocks d = Deciding(c, group);
  const char* names[2] = {"stern plane (vertical)", "rudder (horizontal)"};
  md << "At the deciding block of the " << d.decided << " detected runs of " << sweep << ", the "
     << names[0] << " statistic exceeded its threshold in " << d.exceeded[0] << ", the " << names[1]
     << " one in " << d.exceeded[1] << ", both in " << d.both;
  if (d.both) {
    md << " (fault times " << General(d.first_both_s) << " to " << General(d.last_both_s)
       << " s), the " << names[1 - group] << " statistic having the larger margin in "
       << d.other_larger << " of those";
  }
  md << ". The margin by which the " << names[group]
     << " statistic led (its T²_sum minus threshold, minus the other's), over the runs it "
        "decided:\n\n| < 1 | 1-10 | 10-100 | 100-1000 | 1000-10000 | >= 10000 |\n"
        "|---|---|---|---|---|---|\n"
     << LeadHistogram(d.lead) << "\n\n";
  if (!d.lead.empty()) {
    md << "Smallest lead: " << General(*std::min_element(d.lead.begin(), d.lead.end())) << ".\n\n";
  }
}

void SweepSections(std::ostream& md, const ReproductionResults& r) {
  const std::string step = General(r.sweep_step_s);
  md << "## B.1 Stern plane jams (Fig. 3)\n\n";
  SweepTable(md, r.b1.summary,
             {"2,187 (99.3 %)", "14 (as rudder jams)", "4.45", "14", "8.30", "12.4"});
  ListUnusual(md, r.b1);
  md << "![B.1 sweep](" << r.figures_prefix << "reproduction_b1_sweep.png)\n\n";
  md << "## B.2 Rudder jams\n\n";
  SweepTable(md, r.b2.summary, {"2,201 (100 %)", "0", "4.23", "15.9", "-", "-"});
  ListUnusual(md, r.b2);
  md << "![B.2 sweep](" << r.figures_prefix << "reproduction_b2_sweep.png)\n\n";

  const auto& s1 = r.b1.summary;
  const auto& s2 = r.b2.summary;
  md << "**B.1.** Our mean delay of the correct runs is " << Fixed(s1.correct_delay.mean_s)
     << " s against the paper's 4.45 s, and Fig. 3 has the paper's shape: a band of a few "
        "seconds with spikes. Ours (delays over twice the mean) are at fault times "
     << Spikes(r.b1, r.sweep_step_s)
     << " s; the paper's near 310-320 s and 460-470 s. Our basis stern plane turns round (its "
        "largest or smallest angle within 20 s either side) at "
     << TurnRounds(r.stern250, sim::Surface::kSternPlane)
     << " s (README's time-series figure): a plane jammed while it turns round is near the "
        "angle it would have held anyway, and moves the vehicle slowly at first. Our longest delay "
        "is "
     << Fixed(s1.correct_delay.max_s) << " s against 14 s. We misclassify " << s1.misclassified
     << " of the " << s1.total
     << " jams where the paper misclassifies 14 as rudder jams. The paper accounts for them: the "
        "stern plane statistic exceeded its threshold in 2,198 runs, the rudder statistic in "
        "803 (fault times 88-508 s), the rudder one being the larger in 11 of those, and 3 runs "
        "where only the rudder statistic exceeded.\n\n";
  DecidingParagraph(md, r.b1, 0, "B.1");
  md << "So a stern plane jam does disturb roll and yaw in our vehicle too, but where both "
        "statistics exceed, the vertical one leads by a wide margin: how strongly a jam of one "
        "plane reaches the other plane's variables is a property of the vehicle's cross-coupling "
        "and of its autopilot, neither of which we share with the paper's.\n\n";
  md << "**B.2.** " << s2.correct << " of " << s2.total << " rudder jams are correct (the paper: "
     << "all 2,201). Mean delay " << Fixed(s2.correct_delay.mean_s) << " s against 4.23 s, max "
     << Fixed(s2.correct_delay.max_s) << " s against 15.9 s; the spikes are at fault times "
     << Spikes(r.b2, r.sweep_step_s) << " s (the paper's 322-350 s); our basis rudder turns round "
     << "at " << TurnRounds(r.stern250, sim::Surface::kRudder) << " s.\n\n";
  DecidingParagraph(md, r.b2, 1, "B.2");
  const double dt = r.base.scenario.sample_time_s;
  const int n_obsv = r.base.detector.n_obsv;
  md << "**Delays come in steps.** A detection is dated at the end of the block that decides "
        "(n_obsv = "
     << n_obsv << " samples, " << General(n_obsv * dt)
     << " s), with blocks aligned at t = 0, so the block phase of the fault time alone adds 0 to "
     << General(n_obsv * dt)
     << " s: the vertical spread of each band in Fig. 3 is that phase. The paper's delays are "
        "quantized the same way.\n\n";
}

void PrecisionSection(std::ostream& md, const ReproductionResults& r) {
  const DetectionProbe& late = r.stern600;
  const DetectionProbe& early = r.stern250;
  md << "## What the noise-free detections rest on\n\n";
  if (!late.run.detection || !early.run.detection) {
    md << "The 600 s or the 250 s stern plane jam was not detected; nothing to examine.\n\n";
    return;
  }
  const double late_delay = late.run.detection->t_s - 600.0;
  const double depth_diff = std::abs(late.depth_difference_m);
  md << "Both the paper and we detect every jam up to 600 s, although the maneuver's references "
        "stop changing at "
     << General(std::max(r.base.scenario.maneuver.depth_m.end_s,
                         r.base.scenario.maneuver.heading_rad.end_s))
     << " s and the surfaces settle soon after. A stern plane jam at 600 s is detected "
     << Fixed(late_delay, 3) << " s later, when the real vehicle's depth differs from the basis "
     << "vehicle's by " << Sci(Ft(late.depth_difference_m)) << " ft ("
     << Sci(late.depth_difference_m) << " m) and its pitch by "
     << Sci(Deg(late.pitch_difference_rad)) << " deg. That is a response of the vehicle, not "
     << "round-off: the same run integrated by an error-controlled method (ARKODE's adaptive "
        "Bogacki-Shampine 3(2) at tolerances 10⁴ times tighter than its defaults, relative 1e-11) "
        "differs in depth by at most "
     << Sci(late.integrator_depth_error_m) << " m up to the detection, "
     << Fixed(depth_diff / std::max(late.integrator_depth_error_m, 1e-300), 0)
     << " times less, and double precision resolves the depth to about "
     << Sci(std::abs(late.run.samples.back().basis.measured(kDepth)) * 2.2204460492503131e-16)
     << " m. What is numerical is the basis block: over the deciding block the basis vehicle's "
        "depth has a standard deviation of "
     << Sci(late.block_depth_sd_m) << " m and its pitch " << Sci(Deg(late.block_pitch_sd_rad))
     << " deg, and their correlation is " << (late.block_correlation < 0 ? "-" : "") << "(1 - "
     << Sci(1.0 - std::abs(late.block_correlation))
     << "), so the autoscaled block's covariance has eigenvalues 1 +- the correlation: its "
        "second direction has a variance of "
     << Sci(1.0 - std::abs(late.block_correlation))
     << ". The T² of a real block that leaves that line (Eq. 4 divides by the variance) is "
        "huge although its differences are "
     << Fixed(depth_diff / late.block_depth_sd_m) << " and "
     << Fixed(std::abs(late.pitch_difference_rad) / late.block_pitch_sd_rad)
     << " times the block's own spread in depth and pitch, and no depth gauge or attitude sensor "
        "could resolve them.\n\n";
  const double early_delay = early.run.detection->t_s - 250.0;
  md << "The same holds, less extremely, for the jams the headline numbers are made of: the "
        "stern plane jam at 250 s is detected "
     << Fixed(early_delay, 3) << " s after it, when depth differs by "
     << Sci(Ft(early.depth_difference_m)) << " ft and pitch by "
     << Sci(Deg(early.pitch_difference_rad))
     << " deg (the basis block's spreads there: " << Sci(Ft(early.block_depth_sd_m)) << " ft and "
     << Sci(Deg(early.block_pitch_sd_rad)) << " deg, correlation "
     << (early.block_correlation < 0 ? "-" : "") << "(1 - "
     << Sci(1.0 - std::abs(early.block_correlation))
     << ")). The paper's few-second delays, and ours, are an infinite-precision result; the "
        "section \"Measurement resolution\" below measures what a resolution of real sensors "
        "does to them.\n\n";
}

void StudySection(std::ostream& md, const ReproductionResults& r) {
  md << "## Fig. 4 parameter study (jam at 250 s)\n\n"
        "Detection delay (s) for each n_obsv - n_var; the paper shows these as a plot: delays "
        "shorter with n_var = 2 than with n_var = 1, and for n_var = 1 the 95 % and 99 % results "
        "differing by one block for the first four block lengths, equal beyond.\n\n";
  const double dt = r.base.scenario.sample_time_s;
  // (n_var, n_obsv - n_var) -> blocks by which alpha = 0.01 is later than 0.05.
  std::map<std::pair<int, int>, std::vector<int>> differences;
  for (const auto* campaign : {&r.study, &r.rudder_study}) {
    md << (campaign == &r.study ? "Stern plane jam:\n\n"
                                : "Rudder jam (the paper reports \"very similar results\"):\n\n");
    md << "| n_var | alpha | 10 | 15 | 20 | 25 | 30 | 40 | 60 "
          "|\n|---|---|---|---|---|---|---|---|---|\n";
    const auto& runs = campaign->runs;
    for (std::size_t i = 0; i < runs.size(); i += 7 * 2) {
      for (int a = 0; a < 2; ++a) {
        const auto& first = runs[i + a];
        md << "| " << first.n_var << " | " << first.alpha << " |";
        for (std::size_t k = 0; k < 7 && i + a + 2 * k < runs.size(); ++k) {
          const auto& run = runs[i + a + 2 * k];
          const auto d = Delay(run);
          md << ' ' << (d ? Fixed(*d) : "missed")
             << (run.record.outcome == detect::RunOutcome::kMisclassified ? " (m)" : "") << " |";
        }
        md << '\n';
      }
      if (campaign != &r.study) continue;
      for (std::size_t k = 0; k < 7 && i + 1 + 2 * k < runs.size(); ++k) {
        const auto& loose = runs[i + 2 * k];
        const auto& strict = runs[i + 1 + 2 * k];
        const auto dl = Delay(loose);
        const auto ds = Delay(strict);
        if (!dl || !ds) continue;
        const int blocks = static_cast<int>(std::lround((*ds - *dl) / (loose.n_obsv * dt)));
        differences[std::make_pair(loose.n_var, loose.n_obsv - loose.n_var)].push_back(blocks);
      }
    }
    md << "\n(m): misclassified.\n\n";
  }
  md << "![Fig. 4 study](" << r.figures_prefix << "reproduction_study.png)\n\n";
  // Where the two alphas differ, and by how many blocks.
  std::map<int, std::vector<std::string>> differing;
  for (const auto& [key, blocks] : differences) {
    for (int b : blocks) {
      if (b != 0) {
        differing[key.first].push_back(std::to_string(key.second) + " (" + std::to_string(b) +
                                       (b == 1 ? " block)" : " blocks)"));
      }
    }
  }
  const auto list = [&](int n_var) {
    const auto it = differing.find(n_var);
    if (it == differing.end()) return std::string("none");
    std::string s;
    for (const auto& e : it->second) s += (s.empty() ? "" : ", ") + e;
    return s;
  };
  md << "**Fig. 4.** As in the paper, delays grow with the block length and are much shorter "
        "with n_var = 2 than with n_var = 1. Stern plane jam, block lengths n_obsv - n_var at "
        "which alpha = 0.01 detects later than alpha = 0.05, and by how many blocks of that "
        "length: n_var = 1: "
     << list(1) << "; n_var = 2: " << list(2)
     << ". The paper found one block for n_var = 1 at the four shortest lengths and n_var = 2 "
        "independent of alpha. At one fault time these differences also measure where the "
        "fault falls in its block.\n\n";
}

/// What a noisy jam run's statistics do around its fault: until when some group exceeded before
/// it, and the first block after it where the jam's own group exceeded.
std::string NoisyJamAccount(const DetectionProbe& p, std::size_t group, const char* what) {
  const double fault_s = p.request.scenario.faults.front().time_s;
  std::optional<double> last_before, first_after;
  std::string named;
  for (const auto& b : p.run.blocks) {
    bool any = false;
    for (const auto& g : b.groups) any = any || g.exceeded;
    if (b.t_end_s < fault_s) {
      if (any) last_before = b.t_end_s;
    } else if (!first_after && group < b.groups.size() && b.groups[group].exceeded) {
      first_after = b.t_end_s;
      named = b.decision.kind == detect::DecisionKind::kFault ? b.decision.fault_class : "nothing";
    }
  }
  std::ostringstream out;
  out << "In the " << what << ", a statistic exceeds its threshold in blocks up to "
      << (last_before ? General(*last_before) + " s" : std::string("none")) << " and in none "
      << "after that until the fault at " << General(fault_s) << " s; the jam's own statistic "
      << "exceeds again at ";
  if (first_after) {
    out << General(*first_after) << " s (" << Fixed(*first_after - fault_s)
        << " s after the fault), where the decision would name " << named;
  } else {
    out << "no block";
  }
  out << ".";
  return out.str();
}

std::string NoiseRow(const NoiseStudyCase& c, const char* kind) {
  std::vector<detect::RunRecord> records;
  for (const auto& run : c.result.runs) {
    if (run.error.empty() && run.record.expected_class == kind) records.push_back(run.record);
  }
  const auto s = detect::Summarize(records);
  std::ostringstream row;
  row << s.correct << " | " << s.misclassified << " | " << s.missed << " | " << s.premature << " | "
      << s.false_alarm << " | " << s.true_negative << " | "
      << (s.correct ? Fixed(s.correct_delay.mean_s) : "-") << " | "
      << (s.correct ? Fixed(s.correct_delay.max_s) : "-");
  return row.str();
}

/// The premature detections and false alarms of noise studies: how many, named as what, when.
struct EarlyAlarms {
  int count = 0;
  std::map<std::string, int> classes;
  double first_s = 0.0, last_s = 0.0;

  std::string ByClass() const {
    std::string out;
    for (const auto& [name, n] : classes) {
      out += (out.empty() ? "" : ", ") + std::to_string(n) + " as " + name;
    }
    return out;
  }
};

EarlyAlarms CountEarlyAlarms(const std::vector<NoiseStudyCase>& cases) {
  EarlyAlarms a;
  for (const auto& c : cases) {
    for (const auto& run : c.result.runs) {
      const auto o = run.record.outcome;
      if (o != detect::RunOutcome::kPremature && o != detect::RunOutcome::kFalseAlarm) continue;
      const double t = *run.record.detection_time_s;
      a.first_s = a.count == 0 ? t : std::min(a.first_s, t);
      a.last_s = a.count == 0 ? t : std::max(a.last_s, t);
      ++a.count;
      ++a.classes[run.record.detected_class];
    }
  }
  return a;
}

void NoiseSection(std::ostream& md, const ReproductionResults& r) {
  md << "## Section 3.C measurement noise\n\n"
        "Uniform noise of +-0.224 ft on depth, fed to the controller; "
     << r.noise_seeds
     << " seeds per case, faults at 250 s, n_obsv = 17, alpha = 0.05. The paper reports, for "
        "n_var = 2, premature detection in every simulation, every stern plane jam classified "
        "as a rudder jam, and a false alarm (as a rudder jam) in every run without a fault; with "
        "fewer variables detection and correct classification \"are still possible\" with longer "
        "delays (its Figs. 6 and 7).\n\n"
        "| n_var | case | correct | misclassified | missed | premature | false alarm | true "
        "negative | mean delay, correct (s) | max delay, correct (s) |\n"
        "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& c : r.noise) {
    for (const char* kind : {"stern_plane_jam", "rudder_jam", ""}) {
      md << "| " << c.n_var << " | " << (*kind ? kind : "no fault") << " | " << NoiseRow(c, kind)
         << " |\n";
    }
  }
  md << '\n';
  const EarlyAlarms early = CountEarlyAlarms(r.noise);
  if (early.count == 0) return;
  const int alarms = early.count;
  const double first_t = early.first_s, last_t = early.last_s;
  const std::string by_class = early.ByClass();
  const double dt = r.base.scenario.sample_time_s;
  const int n_obsv = r.base.detector.n_obsv;
  const double start = std::min(r.base.scenario.maneuver.depth_m.start_s,
                                r.base.scenario.maneuver.heading_rad.start_s);
  md << "**What ours does.** " << alarms << " runs alarmed before their fault or without one ("
     << by_class << "), ";
  if (first_t == last_t) {
    md << "every one at " << General(first_t) << " s, the block from "
       << General(first_t - (n_obsv - 1) * dt) << " s to " << General(first_t)
       << " s; the references start to move at " << General(start) << " s.";
  } else {
    md << "between " << General(first_t) << " s and " << General(last_t) << " s.";
  }
  md << " Until the maneuver starts the basis vehicle is exactly steady, so its blocks have zero "
        "variance and the paper's algorithm cannot decide them; the first block with basis motion "
        "in it has a tiny spread, far smaller than the noise on the real depth, and the vertical "
        "group {depth, pitch}, which carries the noise, exceeds its threshold at once.";
  if (const auto* b = DecidingBlock(r.noise_false_alarm); b && b->groups.size() >= 2) {
    md << " In the first no-fault run (n_var = 2) the deciding block has, vertical: "
       << GroupState(b->groups[0]) << "; horizontal: " << GroupState(b->groups[1]) << ".";
    if (b->groups[1].exceeded) {
      md << " Both groups exceed: the noisy depth, fed to the autopilot, moves the planes, and "
            "through them the roll and yaw of the real vehicle too, against a horizontal basis "
            "block just as steady. The class goes to the larger margin, and the vertical group "
            "carries the noise itself.";
    }
  }
  md << " The paper's false alarms named rudder jams: in its vehicle the horizontal statistic "
        "must have had the larger margin, which depends on couplings and reference shapes it "
        "does not give. So under noise our detector fails as the paper's did, every run alarming "
        "before its fault, but naming the stern plane, and with n_var = 1 as well.\n\n";
  md << "![Fig. 6](" << r.figures_prefix
     << "reproduction_fig6_noisy_stern_jam.png)\n\n"
        "![Fig. 7]("
     << r.figures_prefix
     << "reproduction_fig7_noisy_rudder_jam.png)\n\n"
        "The paper's Figs. 6 and 7 show the stern plane statistic of a noisy stern plane jam and "
        "the rudder statistic of a noisy rudder jam up to their detections. Ours, above, are "
        "the same runs (seed "
     << r.noisy_stern250.request.scenario.noise_seed
     << ", n_var = 1) over the whole run, both statistics drawn. "
     << NoisyJamAccount(r.noisy_stern250, 0, "stern plane jam") << ' '
     << NoisyJamAccount(r.noisy_rudder250, 1, "rudder jam")
     << " In these two runs, then, it is the first blocks of the maneuver, where the noise-free "
        "basis barely moves, that raise the early alarm; past them the runs behave as the "
        "paper's figures show, detecting and naming the jam with longer delays than without "
        "noise.\n\n";
}

void FiguresSection(std::ostream& md, const ReproductionResults& r) {
  md << "## Figs. 5-7: T²_sum against time\n\n"
        "The paper's Fig. 5 shows T²_sum of a noise-free stern plane jam against its 95 % and 99 % "
        "thresholds (Eq. 6 grows as alpha falls, so a block can exceed the first and not the "
        "second, which is how the two alphas of Fig. 4 come to differ). Ours, the stern plane "
        "jam at 250 s:\n\n"
     << "![Fig. 5](" << r.figures_prefix << "reproduction_fig5_thresholds.png)\n\n"
     << "Both statistics of the same run (README's figure) and of the rudder jam at 250 s";
  if (r.rudder250.run.detection) {
    md << " (detected at " << General(r.rudder250.run.detection->t_s) << " s as "
       << r.rudder250.run.detection->fault_class << ")";
  }
  md << ":\n\n![statistics](" << r.figures_prefix << "statistics.png)\n\n"
     << "Figs. 6 and 7 (the noisy jams) are in the noise section below.\n\n";
}

std::string ResolutionLabel(const ResolutionSetting& s) {
  return General(s.depth_ft) + " / " + General(s.angle_deg);
}

void ResolutionSection(std::ostream& md, const ReproductionResults& r) {
  md << "## Measurement resolution (an extension, off by default)\n\n"
        "`detect/README.md`, \"Measurement-resolution regularization\": with a resolution r_j per "
        "measured column, each basis block's covariance becomes Sigma + diag(r_j²), the rest of "
        "the "
        "paper's pipeline unchanged; r = 0 is the paper's algorithm bit for bit. Below, r is "
        "given as depth (ft) / pitch, roll and yaw (deg). Paper settings otherwise.\n\n";
  // The motivating case: the 600 s jam with and without a resolution.
  const DetectionProbe& plain = r.stern600;
  const DetectionProbe& resolved = r.stern600_resolved;
  md << "**The steady tail.** The stern plane jam at 600 s, vertical T²_sum per block around its "
        "detection without a resolution and with 0.01 ft / 0.01 deg:\n\n"
        "| block end (s) | r = 0 | r = 0.01 / 0.01 | threshold |\n|---|---|---|---|\n";
  for (std::size_t b = 0; b < plain.run.blocks.size() && b < resolved.run.blocks.size(); ++b) {
    const auto& x = plain.run.blocks[b];
    if (x.t_end_s < 598.0 || x.t_end_s > 613.0) continue;
    const auto& y = resolved.run.blocks[b];
    const auto value = [](const detect::BlockResult& block) {
      const auto& g = block.groups[0];
      std::string s = g.t2_sum ? Fixed(*g.t2_sum) : std::string(detect::ToString(g.status));
      if (block.decision.kind == detect::DecisionKind::kFault) s = "**" + s + " (fault)**";
      return s;
    };
    md << "| " << General(x.t_end_s) << " | " << value(x) << " | " << value(y) << " | "
       << (x.groups[0].threshold ? Fixed(*x.groups[0].threshold) : "-") << " |\n";
  }
  md << "\nWith the resolution the run is "
     << (resolved.run.detection ? "detected at " + General(resolved.run.detection->t_s) + " s"
                                : std::string("missed (no detection by the end of the run)"))
     << ".\n\n";

  md << "**How far the vehicle has moved when the detector fires** (stern plane jam at 250 s, "
        "real minus basis at the detection):\n\n"
        "| resolution | detection (s) | depth difference (ft) | pitch difference (deg) |\n"
        "|---|---|---|---|\n";
  for (const auto& s : r.resolution_sweeps) {
    const auto& p = s.stern250;
    md << "| " << ResolutionLabel(s.resolution) << " | "
       << (p.run.detection ? General(p.run.detection->t_s) : "missed") << " | "
       << Sci(Ft(p.depth_difference_m)) << " | " << Sci(Deg(p.pitch_difference_rad)) << " |\n";
  }
  md << "\nWith a resolution in the covariance the detector fires once the deviation is a few "
        "times r, which a real sensor could see.\n\n";

  md << "**The sweeps** at fault times 50-600 s every " << General(r.resolution_step_s)
     << " s (noise-free; delays over the correct runs; missed = no detection by the end of the "
        "run):\n\n"
        "| sweep | resolution | runs | correct | misclassified | missed | premature | mean delay "
        "(s) | median (s) | max (s) | missed fault times (s) |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const bool stern : {true, false}) {
    for (const auto& s : r.resolution_sweeps) {
      const auto& c = stern ? s.b1 : s.b2;
      const auto& m = c.summary;
      md << "| " << (stern ? "B.1" : "B.2") << " | " << ResolutionLabel(s.resolution) << " | "
         << m.total << " | " << m.correct << " | " << m.misclassified << " | " << m.missed << " | "
         << m.premature << " | " << Fixed(m.correct_delay.mean_s) << " | "
         << Fixed(m.correct_delay.median_s) << " | " << Fixed(m.correct_delay.max_s) << " | "
         << Ranges(FaultTimesWith(c, detect::RunOutcome::kMissed), r.resolution_step_s) << " |\n";
    }
  }
  md << "\nThe misses are the steady tail: a surface jammed at the angle it was holding anyway "
        "moves the vehicle only slowly. Before the tail, delays grow with r: the paper's delays "
        "are a noise-free, infinite-resolution effect.\n\n";

  const double noise_sd = 0.224 / std::sqrt(3.0);
  md << "**The noise study with a resolution** (uniform +-0.224 ft on depth, standard deviation "
     << General(noise_sd) << " ft; " << r.resolution_noise_seeds
     << " seeds, each with a stern plane jam and a rudder jam at 250 s and a run without a "
        "fault):\n\n"
        "| n_var | resolution | case | correct | misclassified | missed | premature | false alarm "
        "| true negative | mean delay, correct (s) | max delay, correct (s) |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& c : r.resolution_noise) {
    for (const char* kind : {"stern_plane_jam", "rudder_jam", ""}) {
      md << "| " << c.n_var << " | " << ResolutionLabel(c.resolution) << " | "
         << (*kind ? kind : "no fault") << " | " << NoiseRow(c, kind) << " |\n";
    }
  }
  md << "\nA resolution on depth alone does not help: the noisy depth drives the real vehicle's "
        "autopilot, so the real pitch leaves the noise-free basis pitch, whose block spread is "
        "tiny, and that direction stays unregularized. Depth near the noise's standard deviation "
        "together with the angles regularized is what the table above shows working, at delays "
        "of tens of seconds (mean and max in the table). The thresholds are still the paper's "
        "F thresholds, which assume the covariance is the block's own; with r > 0 the statistic "
        "is smaller, so the test is conservative and alpha is no longer its false-alarm rate.\n\n";
}

void ParallelSection(std::ostream& md, const ReproductionResults& r) {
  md << "## Parallel analysis (Section 2.C) on the sweeps\n\n"
        "The paper retains n_var = 2 although its parallel analysis mostly kept one component "
        "(\"only one singular value of A exceeded the noise values for most every combination of "
        "measured variables and blocks of time. In a few cases, there were two\"). The same "
        "sweeps with n_var chosen per block and group by parallel analysis (20 noise matrices):"
        "\n\n| sweep | n_var | correct | misclassified | missed | premature | mean delay (s) | "
        "max delay (s) |\n|---|---|---|---|---|---|---|---|\n";
  const auto row = [&](const char* sweep, const char* n_var, const detect::CampaignSummary& s) {
    md << "| " << sweep << " | " << n_var << " | " << s.correct << " / " << s.total << " | "
       << s.misclassified << " | " << s.missed << " | " << s.premature << " | "
       << Fixed(s.correct_delay.mean_s) << " | " << Fixed(s.correct_delay.max_s) << " |\n";
  };
  row("B.1", "2", r.b1.summary);
  row("B.1", "parallel analysis", r.parallel_b1.summary);
  row("B.2", "2", r.b2.summary);
  row("B.2", "parallel analysis", r.parallel_b2.summary);
  // Components kept per block in the no-fault run.
  const auto& blocks = r.parallel_no_fault.run.blocks;
  const auto& groups = r.parallel_no_fault.request.detector.groups;
  md << "\nComponents parallel analysis kept in the blocks of the no-fault run (0: it could not "
        "run, the group's statistic being undefined there, `detect/README.md`):\n\n| group | "
        "blocks | 0 | 1 | 2 | blocks with 0, ending at (s) |\n|---|---|---|---|---|---|\n";
  const double block_s = r.base.detector.n_obsv * r.base.scenario.sample_time_s;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    std::array<int, 3> count{};
    std::vector<double> none;
    for (const auto& b : blocks) {
      if (g >= b.groups.size()) continue;
      ++count[static_cast<std::size_t>(std::clamp(b.groups[g].n_var, 0, 2))];
      if (b.groups[g].n_var == 0) none.push_back(b.t_end_s);
    }
    md << "| " << groups[g].name << " | " << blocks.size() << " | " << count[0] << " | " << count[1]
       << " | " << count[2] << " | " << Ranges(none, block_s) << " |\n";
  }
  md << "\nWith parallel analysis B.1 has a mean delay of "
     << Fixed(r.parallel_b1.summary.correct_delay.mean_s) << " s and "
     << r.parallel_b1.summary.misclassified << " misclassified runs, B.2 a mean of "
     << Fixed(r.parallel_b2.summary.correct_delay.mean_s)
     << " s: as in the paper, two retained components detect much sooner than what parallel "
        "analysis would keep, which is the paper's reason for n_var = 2.\n\n";
}

void AveragedStudySection(std::ostream& md, const ReproductionResults& r) {
  if (r.averaged_study.empty()) return;
  md << "## Fig. 4 averaged over fault times\n\n"
        "At one fault time a delay also measures where the fault falls in its block (0 to one "
        "block length). The same grid over stern plane jams at 50-600 s every "
     << General(r.averaged_step_s)
     << " s; each cell: mean / max delay of the correct runs (s), and the runs that were not "
        "correct, if any.\n\n| n_var | alpha | 10 | 15 | 20 | 25 | 30 | 40 | 60 |\n"
        "|---|---|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < r.averaged_study.size();) {
    const auto& first = r.averaged_study[i];
    md << "| " << first.n_var << " | " << General(first.alpha) << " |";
    for (; i < r.averaged_study.size() && r.averaged_study[i].n_var == first.n_var &&
           r.averaged_study[i].alpha == first.alpha;
         ++i) {
      const auto& s = r.averaged_study[i].sweep.summary;
      md << ' ' << Fixed(s.correct_delay.mean_s) << " / " << Fixed(s.correct_delay.max_s);
      if (s.correct != s.total) md << " (" << s.total - s.correct << " not)";
      md << " |";
    }
    md << '\n';
  }
  // The mean extra delay of alpha = 0.01 over 0.05, in blocks, per n_var.
  const double dt = r.base.scenario.sample_time_s;
  md << "\nMean extra delay of alpha = 0.01 over alpha = 0.05, in blocks of each length:";
  for (const int n_var : {1, 2}) {
    md << (n_var == 1 ? " n_var = 1: " : "; n_var = 2: ");
    std::string cells;
    for (const auto& a : r.averaged_study) {
      if (a.n_var != n_var || a.alpha != 0.05) continue;
      for (const auto& b : r.averaged_study) {
        if (b.n_var != n_var || b.alpha != 0.01 || b.n_obsv_minus_n_var != a.n_obsv_minus_n_var)
          continue;
        const double block_s = (n_var + a.n_obsv_minus_n_var) * dt;
        cells +=
            (cells.empty() ? "" : ", ") +
            Fixed((b.sweep.summary.correct_delay.mean_s - a.sweep.summary.correct_delay.mean_s) /
                  block_s) +
            " (" + std::to_string(a.n_obsv_minus_n_var) + ")";
      }
    }
    md << cells;
  }
  md << ".\n\n";
}

void NoiseGridSection(std::ostream& md, const ReproductionResults& r) {
  if (r.noise_grid.empty()) return;
  md << "## The noise study over block length and alpha\n\n"
        "The paper expects longer blocks to help under noise (\"longer detection times may be "
        "necessary if the data block length is increased to provide some filtering action\"). "
        "The paper's noise, "
     << r.noise_seeds
     << " seeds per case:\n\n| n_var | n_obsv | alpha | case | correct | misclassified | missed | "
        "premature | false alarm | true negative | mean delay, correct (s) | max delay, correct "
        "(s) |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  int correct = 0;
  for (const auto& c : r.noise_grid) {
    for (const char* kind : {"stern_plane_jam", "rudder_jam", ""}) {
      md << "| " << c.n_var << " | " << c.n_obsv << " | " << General(c.alpha) << " | "
         << (*kind ? kind : "no fault") << " | " << NoiseRow(c, kind) << " |\n";
    }
    correct += c.result.summary.correct;
  }
  md << "\n"
     << (correct == 0 ? "No block length or alpha tried gives a single correct detection."
                      : std::to_string(correct) + " runs of the grid are correct.");
  const EarlyAlarms early = CountEarlyAlarms(r.noise_grid);
  if (early.count > 0) {
    md << " " << early.count << " runs alarmed before their fault or without one ("
       << early.ByClass() << "), between " << General(early.first_s) << " and "
       << General(early.last_s) << " s";
    if (early.last_s < r.noise_grid.front().result.runs.front().fault_time_s.value_or(0.0)) {
      md << ": a longer block does not help here, because the alarms come from the first blocks "
            "of the maneuver, where the noise-free basis barely moves, not from the noise "
            "averaging out too little";
    }
    md << ".";
  }
  md << "\n\n";
}

void NoisyBasisSection(std::ostream& md, const ReproductionResults& r) {
  if (r.noisy_basis.empty()) return;
  md << "## The false-alarm rate per block that alpha gives\n\n"
        "Eqs. (6)-(7) set the threshold for rows drawn independently from the basis block's "
        "distribution. Here the basis is noisy too: pairs of no-fault runs with the paper's "
        "depth noise (seeds 2k - 1 and 2k, k = 1.."
     << r.noisy_basis_pairs
     << "), the first run's real vehicle as basis, the second's as new data, every block "
        "compared; with no fault, every exceedance is a false alarm.\n\n| n_var | alpha | group "
        "| blocks decided | exceeded | rate per block |\n|---|---|---|---|---|---|\n";
  for (const auto& b : r.noisy_basis) {
    for (std::size_t g = 0; g < b.groups.size(); ++g) {
      md << "| " << b.n_var << " | " << General(b.alpha) << " | " << b.groups[g] << " | "
         << b.decided[g] << " | " << b.exceeded[g] << " | "
         << (b.decided[g] ? General(static_cast<double>(b.exceeded[g]) / b.decided[g]) : "-")
         << " |\n";
    }
  }
  md << "\nThe rows of a block are neither independent nor drawn from one distribution, as Eqs. "
        "(6)-(7) assume: they follow the maneuver, and each run's autopilot responds to its own "
        "noise. The rates above, not alpha, are what the threshold gives on such data.\n\n";
}

void SensitivitySection(std::ostream& md, const ReproductionResults& r) {
  if (r.sensitivity.empty()) return;
  md << "## How much the agreement depends on our choices\n\n"
        "B.1 and B.2 (every "
     << General(r.sweep_step_s)
     << " s, as above) with one of the choices the paper leaves open changed at a time; the "
        "paper: B.1 2,187 correct, mean 4.45 s, max 14 s; B.2 2,201 correct, mean 4.23 s, max "
        "15.9 s.\n\n"
        "| choice | B.1 correct | B.1 misclassified | B.1 mean (s) | B.1 max (s) | B.2 correct | "
        "B.2 misclassified | B.2 mean (s) | B.2 max (s) |\n"
        "|---|---|---|---|---|---|---|---|---|\n";
  const auto row = [&](const std::string& what, const detect::CampaignSummary& a,
                       const detect::CampaignSummary& b) {
    md << "| " << what << " | " << a.correct << " / " << a.total << " | " << a.misclassified
       << " | " << Fixed(a.correct_delay.mean_s) << " | " << Fixed(a.correct_delay.max_s) << " | "
       << b.correct << " / " << b.total << " | " << b.misclassified << " | "
       << Fixed(b.correct_delay.mean_s) << " | " << Fixed(b.correct_delay.max_s) << " |\n";
  };
  row("ours (the defaults)", r.b1.summary, r.b2.summary);
  for (const auto& c : r.sensitivity) row(c.choice, c.b1.summary, c.b2.summary);
  std::string same, changed;
  for (const auto& c : r.sensitivity) {
    const auto equal = [](const detect::CampaignSummary& a, const detect::CampaignSummary& b) {
      return a.correct == b.correct && a.correct_delay.mean_s == b.correct_delay.mean_s &&
             a.correct_delay.max_s == b.correct_delay.max_s;
    };
    const bool unchanged = equal(c.b1.summary, r.b1.summary) && equal(c.b2.summary, r.b2.summary);
    std::string& list = unchanged ? same : changed;
    list += (list.empty() ? "" : "; ") + c.choice;
  }
  md << "\nUnchanged in every count and delay of the table: " << (same.empty() ? "none" : same)
     << ". Changed: " << (changed.empty() ? "none" : changed) << ".";
  for (const auto& c : r.sensitivity) {
    for (const auto* sweep : {&c.b1, &c.b2}) {
      const auto times = FaultTimesWith(*sweep, detect::RunOutcome::kMisclassified);
      if (times.empty()) continue;
      std::map<std::string, int> classes;
      for (const auto& run : sweep->runs) {
        if (run.record.outcome == detect::RunOutcome::kMisclassified)
          ++classes[run.record.detected_class];
      }
      md << " With " << c.choice << ", " << times.size() << (sweep == &c.b1 ? " B.1" : " B.2")
         << " jams are misclassified (";
      bool first = true;
      for (const auto& [name, n] : classes) {
        md << (first ? "" : ", ") << n << " as " << name;
        first = false;
      }
      md << "), at fault times " << Ranges(times, r.sweep_step_s) << " s.";
    }
  }
  md << "\n\n";
}

}  // namespace

std::string ReproductionReport(const ReproductionResults& r) {
  std::ostringstream md;
  md << "# Reproduction of the paper's experiments\n\n"
        "Generated by `build/bin/subfdc reproduce` (see `subfdc reproduce --help`) with its "
        "figures; every number below, in the tables and in the prose, is that command's. CI "
        "regenerates it and fails when it or a figure differs from the committed copy. "
     << SummaryOf(r.base)
     << "\n\nThe vehicle is not the paper's: the paper flew its sponsor's submarine model "
        "(SIMULINK and a recursive neural network); we fly the NPS AUV II of Healey & Lienard "
        "(1993), geometrically scaled so that the 12-knot maneuver takes the paper's ~550 s. The "
        "paper does not give its reference shapes, controller weights or buoyancy cubic either; "
        "ours are in README.md and the last section measures how much they matter. Agreement "
        "can therefore only be in kind, not digit for digit.\n\n";
  SweepSections(md, r);
  PrecisionSection(md, r);
  StudySection(md, r);
  FiguresSection(md, r);
  NoiseSection(md, r);
  NoiseGridSection(md, r);
  NoisyBasisSection(md, r);
  ParallelSection(md, r);
  AveragedStudySection(md, r);
  ResolutionSection(md, r);
  SensitivitySection(md, r);
  return md.str();
}

}  // namespace subfdc::cli
