#include "cli/robust_report.h"

#include <algorithm>
#include <array>
#include <boost/math/distributions/normal.hpp>
#include <cstdio>
#include <sstream>

#include "cli/report_format.h"
#include "sim/environment.h"

namespace subfdc::cli {

namespace {

std::string General(double value) {
  return Significant(value, 3);
}

std::string Delays(const experiment::DelaySummary& d) {
  if (d.count == 0) return "- | - | -";
  return Fixed(d.median_s, 2) + " | " + Fixed(d.p95_s, 2) + " | " + Fixed(d.max_s, 2);
}

const char* WhiteningLabel(const experiment::ResidualMethod& m) {
  if (m.remove_run_effects) return "run effects removed, innovation";
  return m.whitening == detect::WhiteningForm::kInnovation ? "innovation" : "static";
}

}  // namespace

std::string MethodOutcomeTable(const std::vector<experiment::MethodSummary>& summaries) {
  std::ostringstream out;
  out << "| method | false alarms | 95 % bound per run | jam | detectable | correct | "
         "misclassified | missed | premature | unseen (found) | median delay (s) | 95th "
         "percentile (s) | max (s) |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& m : summaries) {
    if (m.kinds.empty()) {
      out << "| " << m.name << " | " << m.false_alarms << " / " << m.no_fault_runs << " | "
          << General(m.false_alarm_upper_bound) << " | - | | | | | | | | | |\n";
    }
    for (std::size_t k = 0; k < m.kinds.size(); ++k) {
      const auto& ks = m.kinds[k];
      out << "| " << (k == 0 ? m.name : "") << " | "
          << (k == 0 ? std::to_string(m.false_alarms) + " / " + std::to_string(m.no_fault_runs)
                     : "")
          << " | " << (k == 0 ? General(m.false_alarm_upper_bound) : "") << " | "
          << sim::FaultKindName(ks.kind) << " | " << ks.detectable << " | "
          << Percent(ks.correct, ks.detectable) << " | " << ks.misclassified << " | " << ks.missed
          << " | " << ks.premature << " | " << ks.runs - ks.detectable << " ("
          << ks.undetectable_detected << ") | " << Delays(ks.correct_delay) << " |\n";
    }
  }
  return out.str();
}

std::string RobustTables(const RobustReportInput& input) {
  const auto& cal = *input.calibration;
  const auto& ev = *input.evaluation;
  const auto& cs = cal.settings;
  std::ostringstream out;
  out << "Calibration: " << cs.model_runs << " no-fault runs (seeds " << cs.first_seed << " to "
      << cs.first_seed + cs.model_runs - 1 << ") for the whitening model, " << cs.threshold_runs
      << " (seeds " << cs.first_seed + cs.model_runs << " to "
      << cs.first_seed + cs.model_runs + cs.threshold_runs - 1
      << ") for the thresholds; target false-alarm probability " << General(cs.false_alarm_per_run)
      << " per run. Noise-equivalent angles (twice the healthy command's standard deviation about "
         "the basis vehicle's): rudder "
      << General(cal.noise_equivalent_angle_rad[0] / sim::kDegToRad) << " deg, stern plane "
      << General(cal.noise_equivalent_angle_rad[1] / sim::kDegToRad) << " deg, bow plane "
      << General(cal.noise_equivalent_angle_rad[2] / sim::kDegToRad) << " deg.\n\n";
  out << "| method | whitening | chart | threshold | Gumbel location | Gumbel scale | largest "
         "calibration maximum |\n|---|---|---|---|---|---|---|\n";
  for (const auto& m : cal.methods) {
    double largest = 0.0;
    for (double x : m.maxima) largest = std::max(largest, x);
    out << "| " << m.method.name << " | " << WhiteningLabel(m.method) << " | "
        << detect::ChartKindName(m.method.chart.kind) << " | " << General(m.threshold) << " | "
        << General(m.fit.location) << " | " << General(m.fit.scale) << " | " << General(largest)
        << " |\n";
  }
  const auto& es = ev.settings;
  out << "\nEvaluation: " << es.seeds << " fresh seeds (" << es.first_seed << " to "
      << es.first_seed + es.seeds - 1 << "), each with one no-fault run; the first "
      << es.FaultSeeds() << " of them also with one run per jam at a time drawn uniformly in "
      << Fixed(es.first_fault_s, 0) << "-" << Fixed(es.last_fault_s, 0)
      << " s. Outcomes and delays among the detectable jams; \"unseen\" counts the jams no sensor "
         "could see (the healthy command stays within the noise-equivalent angle of the jam for "
      << Fixed(es.undetectable_window_s, 0)
      << " s) and how many of them the method still found.\n\n";
  out << MethodOutcomeTable(ev.summaries);
  out << "\nOperating curves: the same runs with each method's threshold moved to other "
         "false-alarm "
         "probabilities per run (residual methods: from their tail fit; the paper: its alpha), "
         "counting the first alarm after the fault, whatever class it names.\n\n";
  out << "| method | nominal | false alarms | 95 % bound | detected | median delay (s) | 95th "
         "percentile (s) | max (s) |\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& m : ev.summaries) {
    for (std::size_t p = 0; p < m.curve.size(); ++p) {
      const auto& point = m.curve[p];
      out << "| " << (p == 0 ? m.name : "") << " | " << General(point.nominal) << " | "
          << point.false_alarms << " / " << point.no_fault_runs << " | "
          << General(point.false_alarm_upper_bound) << " | " << point.detected << " / "
          << point.detectable << " | " << Delays(point.delay) << " |\n";
    }
  }
  const auto& blocks = ev.paper_blocks;
  out << "\nThe paper's threshold (Eq. 7, alpha = " << General(blocks.alpha)
      << " per block and group for independent rows) in the no-fault runs: " << blocks.blocks
      << " blocks, exceeded by";
  for (std::size_t g = 0; g < blocks.groups.size(); ++g) {
    out << (g == 0 ? " " : ", ") << blocks.groups[g] << " in " << blocks.exceeded[g] << " ("
        << Percent(static_cast<int>(blocks.exceeded[g]), static_cast<int>(blocks.blocks)) << ")";
  }
  out << ".\n";
  return out.str();
}

namespace {

std::string MethodDescription(const experiment::ResidualMethod& m) {
  std::ostringstream out;
  out << "`" << m.name << "`: the " << experiment::ResidualSourceName(m.source) << " residual, "
      << WhiteningLabel(m) << " whitening, ";
  switch (m.chart.kind) {
    case detect::ChartKind::kMewma:
      out << "MEWMA with lambda = " << General(m.chart.lambda);
      break;
    case detect::ChartKind::kMcusum:
      out << "MCUSUM with k = " << General(m.chart.reference);
      break;
    case detect::ChartKind::kWindowT2:
      out << "sliding-window T² over " << m.chart.window << " samples";
      break;
  }
  return out.str();
}

/// "met" or "missed" and the measured values, for one goal of one method.
struct GoalCheck {
  bool met = true;
  std::string measured;
};

GoalCheck CheckFalseAlarms(const experiment::MethodSummary& m, const RobustGoals& g) {
  GoalCheck c;
  c.met = m.false_alarms == 0 && m.false_alarm_upper_bound <= g.max_false_alarm_bound;
  c.measured = std::to_string(m.false_alarms) + " in " + std::to_string(m.no_fault_runs) +
               " (bound " + General(m.false_alarm_upper_bound) + ")";
  return c;
}

GoalCheck CheckCorrect(const experiment::MethodSummary& m, const RobustGoals& g) {
  GoalCheck c;
  c.met = m.detectable > 0 && m.correct >= g.min_correct * m.detectable;
  c.measured = std::to_string(m.correct) + " / " + std::to_string(m.detectable) + " (" +
               Percent(m.correct, m.detectable) + ")";
  return c;
}

GoalCheck CheckDelays(const experiment::MethodSummary& m, const RobustGoals& g) {
  GoalCheck c;
  auto check = [&](const std::string& label, const experiment::DelaySummary& d) {
    const bool ok = d.count > 0 && d.median_s <= g.max_median_s &&
                    (g.max_p95_s <= 0.0 || d.p95_s <= g.max_p95_s);
    c.met = c.met && ok;
    if (!c.measured.empty()) c.measured += "; ";
    c.measured += label + "median " + Fixed(d.median_s, 2) + " s";
    if (g.max_p95_s > 0.0) c.measured += ", 95th percentile " + Fixed(d.p95_s, 2) + " s";
  };
  if (g.delay_kinds.empty()) {
    check("", m.correct_delay);
  } else {
    for (const auto& k : m.kinds) {
      if (std::find(g.delay_kinds.begin(), g.delay_kinds.end(), k.kind) == g.delay_kinds.end()) {
        continue;
      }
      check(std::string(sim::FaultKindName(k.kind)) + ": ", k.correct_delay);
    }
  }
  return c;
}

/// Where jams were missed, for the method with the most correct runs: how far the healthy
/// autopilot would have moved the jammed surface away from the jam angle in the window after the
/// fault, against the noise-equivalent angle; and the jam's signature-to-noise ratio in each
/// residual (EvaluationRun::signature_snr) against what a test that knew the signature would
/// need, for the runs the method did not name correctly and for those it did.
std::string MissedJams(const RobustCaseResult& c) {
  const auto& summaries = c.evaluation.summaries;
  std::size_t best = 0;
  for (std::size_t j = 1; j + 1 < summaries.size(); ++j) {
    if (summaries[j].correct > summaries[best].correct) best = j;
  }
  const auto& es = c.evaluation.settings;
  const double alpha = c.calibration.settings.false_alarm_per_run;
  const std::size_t samples = c.calibration.scenario.SampleCount();
  // A matched filter for one known signature, scanned over every start sample at a false-alarm
  // probability alpha per run (Bonferroni over the starts), alarms when its standardized output
  // exceeds this; a signature of exactly this delta is then found half the time.
  const double needed = boost::math::quantile(
      boost::math::complement(boost::math::normal(), alpha / static_cast<double>(samples)));
  std::ostringstream out;
  out << "Signal against noise for `" << summaries[best].name
      << "` (the method with the most correct runs), per jam kind, for the detectable runs it "
         "missed or misclassified and for those it named correctly: the median over runs of the "
         "largest departure of the healthy command from the jam angle in the "
      << General(es.undetectable_window_s)
      << " s after the fault, beside the noise-equivalent angle; and the median of the jam's "
         "signature-to-noise ratio delta over the same window in each residual (the "
         "innovation-whitened difference between the faulted run and the no-fault run of the "
         "same seed, which share noise and model error: delta^2 is the noncentrality a test "
         "that knew the signature exactly would see). Such a test, scanning each of the "
      << samples << " sample times for the jam's start at a false-alarm probability of "
      << General(alpha) << " per run, needs delta >= " << Fixed(needed, 2)
      << " to find a jam half the time; the share of runs below that is a bound no detector on "
         "that residual can beat by much.\n\n"
         "| jam | noise-equivalent angle (deg) | outcome | runs | median departure (deg) | median "
         "delta, closed-loop twin | delta < "
      << Fixed(needed, 2) << " | median delta, command-following twin | delta < "
      << Fixed(needed, 2) << " |\n|---|---|---|---|---|---|---|---|---|\n";
  for (sim::FaultKind kind : es.kinds) {
    std::array<std::vector<const experiment::EvaluationRun*>, 2> groups;  // not correct, correct
    for (const auto& run : c.evaluation.runs) {
      if (run.kind != kind || run.undetectable || best >= run.verdicts.size()) continue;
      groups[run.verdicts[best].record.outcome == detect::RunOutcome::kCorrect].push_back(&run);
    }
    const int s = sim::Index(sim::JammedSurface(kind));
    for (int g = 0; g < 2; ++g) {
      const auto& runs = groups[static_cast<std::size_t>(g)];
      const auto median = [&](auto value) {
        std::vector<double> v;
        for (const auto* run : runs) v.push_back(value(*run));
        return v.empty() ? std::string("-") : General(experiment::SummarizeDelays(v).median_s);
      };
      const auto below = [&](std::size_t source) {
        int count = 0;
        for (const auto* run : runs) count += run->signature_snr[source] < needed;
        return runs.empty() ? std::string("-") : Percent(count, static_cast<int>(runs.size()));
      };
      out << "| " << (g == 0 ? std::string(sim::FaultKindName(kind)) : "") << " | "
          << (g == 0 ? General(c.calibration.noise_equivalent_angle_rad[s] / sim::kDegToRad) : "")
          << " | " << (g == 0 ? "not correct" : "correct") << " | " << runs.size() << " | "
          << median([](const auto& r) { return r.healthy_departure_rad / sim::kDegToRad; }) << " | "
          << median([](const auto& r) { return r.signature_snr[0]; }) << " | " << below(0) << " | "
          << median([](const auto& r) { return r.signature_snr[1]; }) << " | " << below(1)
          << " |\n";
    }
  }
  return out.str();
}

}  // namespace

std::string RobustReport(const std::vector<RobustCaseResult>& cases) {
  std::ostringstream out;
  out << "# Detection under noise and model error\n\n"
         "Generated by `build/bin/subfdc robust-report` from the code in this repository (CI "
         "regenerates it and fails when it differs): every number below is that command's. The "
         "methods are in `detect/` (statistics) and `experiment/` (residuals, calibration, "
         "classification, evaluation); `subfdc evaluate --help` runs the same on any scenario.\n\n";
  if (cases.empty()) return out.str();
  const auto& first = cases.front();
  const auto& paper = first.evaluation.summaries.back();
  const auto& blocks = first.evaluation.paper_blocks;
  long exceeded = 0;
  for (long e : blocks.exceeded) exceeded += e;
  const long group_blocks = blocks.blocks * static_cast<long>(blocks.exceeded.size());
  out << "## Why the paper's detector needs help\n\n"
         "Under "
      << first.description
      << ", the paper's detector (n_var = 2, n_obsv = 17, alpha = " << General(blocks.alpha)
      << ") raised an alarm in " << paper.false_alarms << " of " << paper.no_fault_runs
      << " no-fault runs. Eq. (7) promises a block-and-group "
      << "false-alarm probability of alpha for rows drawn independently from the basis block's "
      << "distribution; over the no-fault runs the blocks exceeded their threshold " << exceeded
      << " times in " << group_blocks << " block-groups ("
      << Percent(static_cast<int>(exceeded), static_cast<int>(group_blocks))
      << "). The basis block is a noise-free stretch of the healthy trajectory: its spread is "
         "the maneuver's own motion over 2 s, so a real block whose sensors carry any noise lies "
         "many of those standard deviations away whatever the fault. What is wrong is the "
         "reference distribution, not the statistic: the methods below keep the idea (a "
         "Mahalanobis distance from a healthy reference) but take the reference from many "
         "no-fault runs of the noisy vehicle.\n\n";
  out << "## The methods\n\n"
         "**Residuals.** The *closed-loop twin* residual is e_k = y_real,k - y_basis,k on the "
         "eight measured variables, the basis vehicle flying its own autopilot on exact "
         "measurements (the paper's pairing). Its no-fault spread is the sensor noise plus the "
         "real vehicle's closed-loop response to the noise fed to its autopilot, plus any model "
         "error. The *command-following twin* is the nominal model driven by the real vehicle's "
         "own saturated commands, with its depth, attitude and rates reset to the measurements "
         "at every sample (an observer that keeps only sway and heave of its own); its residual "
         "is the one-step prediction error. It assumes the commands are known (they are the "
         "controller's own) and that the surfaces follow them; a jammed surface breaks exactly "
         "that assumption. Neither residual needs the basis vehicle to share the real vehicle's "
         "model; model error enters their no-fault spread.\n\n"
         "**Whitening.** From the calibration's model runs, per segment of "
      << first.calibration.settings.segment_samples
      << " samples: the residual's mean and covariance (static form) or a first-order vector "
         "autoregression with its error covariance (innovation form, the one-step prediction "
         "error of the residual). It assumes every run of the scenario has the same "
         "time-varying no-fault residual distribution, so a calibration belongs to one scenario: "
         "another maneuver, noise level or vehicle needs its own. The static form leaves the "
         "slow closed-loop wander in z_k; the innovation form removes most of it.\n\n"
         "**Run effects.** A model mismatch or a sensor bias drawn once per run makes the "
         "no-fault residual of that run follow one shape for its whole length, different from "
         "run to run. Pooled over runs, the whitening can only widen its covariance by that "
         "spread, and a chart with a long memory reads the persistent shape as a shift, so its "
         "threshold grows with its memory. The methods marked \"run effects removed\" first "
         "subtract the run's own estimate of that shape: the "
      << first.calibration.settings.run_effect_modes
      << " leading principal directions of the model runs' segment means (a PCA across runs), "
         "with coefficients estimated causally from the segments the run has completed (a "
         "Gaussian posterior with the directions' variances as prior), then whiten the "
         "corrected residual with an innovation model estimated from corrected model runs. It "
         "assumes the per-run effects lie near a low-dimensional span that the calibration's "
         "runs have explored; a jam whose signature lies along that span is partly absorbed "
         "into the estimate as the run goes on (the prior keeps that slow). The charts of these "
         "methods were picked on a tuning evaluation of the realistic preset with seeds "
         "2000001 to 2000300 (disjoint from the calibration and evaluation seeds here), among "
         "MEWMA lambda 0.1, 0.03, 0.01, 0.003, MCUSUM with k = 0.5 and windows of 16 and 80 "
         "samples: the slow closed-loop chart found the most jams, the fast command-following one "
         "the stern plane and rudder jams soonest.\n\n"
         "**Charts and thresholds.** Decisions at every sample, no blocks:\n\n";
  for (const auto& m : first.calibration.methods)
    out << "- " << MethodDescription(m.method) << "\n";
  out << "\nEach threshold is the Gumbel quantile, fitted by maximum likelihood to the largest "
         "statistic of each of the calibration's threshold runs, for a false-alarm probability "
         "of "
      << General(first.calibration.settings.false_alarm_per_run)
      << " per run; the threshold runs are other seeds than the whitening's, and the "
         "evaluation's seeds are others again. The fit assumes the maximum's tail is "
         "Gumbel-like; the fresh-seed false-alarm counts and the operating curves test it where "
         "the runs can see it.\n\n"
         "**Classification.** After an alarm, every hypothesis \"surface s jammed at sample k0\" "
         "for k0 in the last "
      << General(first.calibration.settings.signature.search_s)
      << " s is replayed through the command-following twin with s frozen, its angle fitted "
         "(linearized), and scored by the Gaussian log-likelihood of its whitened innovations "
         "(a generalized likelihood ratio). The class is named once one surface leads every "
         "other by "
      << General(first.calibration.settings.signature.decision_margin) << " (ln 1e4), or after "
      << General(first.calibration.settings.signature.max_wait_s)
      << " s with the best then; the detection time reported is when the class is named. It "
         "assumes one jam, at a constant angle, and healthy other surfaces; a jam older than the "
         "search window is still classified (the observer forgets the past) but its time is "
         "then estimated at the window's start.\n\n"
         "**Jams no sensor could see** are counted apart (\"unseen\"), decided from the healthy "
         "run of the same seed: over the "
      << General(first.evaluation.settings.undetectable_window_s)
      << " s after the fault, the healthy autopilot's command of the jammed surface stays within "
         "the noise-equivalent angle of the jam angle (twice the standard deviation of the healthy "
         "command about the basis vehicle's, over the calibration's model runs).\n\n";
  for (const auto& c : cases) {
    out << "## " << c.title << "\n\n"
        << "Scenario: " << c.description << ".\n\n";
    out << RobustTables({&c.calibration, &c.evaluation}) << "\n";
    if (!c.figure.empty()) {
      out << "![operating curves, " << c.title << "](" << c.figure << ")\n\n";
      const auto& paper_curve = c.evaluation.summaries.back().curve;
      const bool paper_drawn =
          std::any_of(paper_curve.begin(), paper_curve.end(),
                      [](const auto& p) { return p.delay.count > 0 && p.false_alarms > 0; });
      if (!paper_drawn) {
        out << "The paper's detector has no point in the figure: at no alpha tried did it raise "
               "its first alarm after a jam's fault in any run.\n\n";
      }
    }
    out << "Goals, per residual method:\n\n| method | false alarms (0, bound <= "
        << General(c.goals.max_false_alarm_bound)
        << ") | correct (>= " << Fixed(100.0 * c.goals.min_correct, 1)
        << " %) | delays (median <= " << General(c.goals.max_median_s) << " s"
        << (c.goals.max_p95_s > 0.0 ? ", 95th percentile <= " + General(c.goals.max_p95_s) + " s"
                                    : std::string())
        << ") |\n|---|---|---|---|\n";
    const auto& summaries = c.evaluation.summaries;
    for (std::size_t j = 0; j + 1 < summaries.size(); ++j) {
      const auto fa = CheckFalseAlarms(summaries[j], c.goals);
      const auto correct = CheckCorrect(summaries[j], c.goals);
      const auto delays = CheckDelays(summaries[j], c.goals);
      out << "| " << summaries[j].name << " | " << (fa.met ? "met: " : "missed: ") << fa.measured
          << " | " << (correct.met ? "met: " : "missed: ") << correct.measured << " | "
          << (delays.met ? "met: " : "missed: ") << delays.measured << " |\n";
    }
    out << "\n" << MissedJams(c) << "\n";
  }
  return out.str();
}

}  // namespace subfdc::cli
