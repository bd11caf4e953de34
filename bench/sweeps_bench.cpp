// subfdc-bench-sweeps: the paper's B.1 and B.2 fault-time sweeps (stern-plane and rudder jams at
// 50..600 s every 0.25 s, 2 x 2,201 runs, detector n_var = 2, n_obsv = 17, alpha = 0.05) by the
// branching fast path, medians of several repetitions; then, in the same process, the naive path
// (both vehicles re-simulated from t = 0 for every run) on a subset of the fault times, the fast
// path on the same subset, a check that their records agree, and the speed-up ratio.
//
//   build/bin/subfdc-bench-sweeps [--repetitions 5] [--threads 2] [--subset-step-s 25]
//                                 [--step-s 0.25] [--no-naive]
// --step-s coarsens the main sweeps and --no-naive skips the comparison (for a profiler run, e.g.
// valgrind --tool=callgrind build/bin/subfdc-bench-sweeps --repetitions 1 --threads 1
//   --step-s 2.5 --no-naive).
//
// "Simulated s per wall s" counts what the sweep stands for -- every run's 1000 s record -- not
// what the fast path integrates. Figures are in docs/performance.md.

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "experiment/branching_sweep.h"
#include "experiment/campaign.h"

namespace {

using subfdc::experiment::CampaignOptions;
using subfdc::experiment::CampaignResult;
using subfdc::experiment::FaultTimeSweep;
using subfdc::experiment::PlannedRun;

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// CPU seconds of the whole process (all threads), user + system: less sensitive than wall time
// to other jobs on a shared machine.
double ProcessCpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const auto seconds = [](const timeval& t) { return t.tv_sec + 1e-6 * t.tv_usec; };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

double last_cpu_s = 0.0;  // CPU seconds of the last WallSeconds call.

template <typename F>
double WallSeconds(F&& f) {
  const double cpu = ProcessCpuSeconds();
  const auto start = std::chrono::steady_clock::now();
  f();
  last_cpu_s = ProcessCpuSeconds() - cpu;
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::vector<PlannedRun> Plan(subfdc::sim::FaultKind kind, double step_s) {
  FaultTimeSweep sweep;
  sweep.kind = kind;
  sweep.step_s = step_s;
  return subfdc::experiment::PlanSweep(subfdc::experiment::PaperRunRequest(), sweep);
}

int CountMismatches(const CampaignResult& a, const CampaignResult& b) {
  if (a.runs.size() != b.runs.size())
    return static_cast<int>(std::max(a.runs.size(), b.runs.size()));
  int bad = 0;
  for (std::size_t i = 0; i < a.runs.size(); ++i) {
    const auto& x = a.runs[i].record;
    const auto& y = b.runs[i].record;
    if (x.detection_time_s != y.detection_time_s || x.detected_class != y.detected_class ||
        x.outcome != y.outcome || x.run_end_s != y.run_end_s ||
        a.runs[i].error != b.runs[i].error) {
      ++bad;
    }
  }
  return bad;
}

}  // namespace

int main(int argc, char** argv) {
  int repetitions = 5, threads = 2;
  double subset_step_s = 25.0, step_s = 0.25;
  bool naive_too = true;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool has_value = i + 1 < argc;
    if (arg == "--repetitions" && has_value) {
      repetitions = std::atoi(argv[++i]);
    } else if (arg == "--threads" && has_value) {
      threads = std::atoi(argv[++i]);
    } else if (arg == "--subset-step-s" && has_value) {
      subset_step_s = std::atof(argv[++i]);
    } else if (arg == "--step-s" && has_value) {
      step_s = std::atof(argv[++i]);
    } else if (arg == "--no-naive") {
      naive_too = false;
    } else {
      std::fprintf(stderr,
                   "usage: %s [--repetitions N >= 1] [--threads N >= 1] [--subset-step-s S > 0]\n"
                   "       [--step-s S > 0] [--no-naive]\n",
                   argv[0]);
      return 2;
    }
  }
  if (repetitions < 1 || threads < 1 || !(subset_step_s > 0.0) || !(step_s > 0.0)) {
    std::fprintf(stderr, "repetitions and threads must be >= 1, subset-step-s and step-s > 0\n");
    return 2;
  }
  CampaignOptions options;
  options.threads = threads;
  const auto b1 = Plan(subfdc::sim::FaultKind::kSternPlaneJam, step_s);
  const auto b2 = Plan(subfdc::sim::FaultKind::kRudderJam, step_s);
  const double runs = static_cast<double>(b1.size() + b2.size());
  const double duration_s = b1.front().request.scenario.maneuver.duration_s;

  std::vector<double> t1, t2, total, cpu;
  CampaignResult r1, r2;
  for (int rep = 0; rep < repetitions; ++rep) {
    const double a = WallSeconds([&] { r1 = subfdc::experiment::RunBranchingSweep(b1, options); });
    double cpu_s = last_cpu_s;
    const double b = WallSeconds([&] { r2 = subfdc::experiment::RunBranchingSweep(b2, options); });
    cpu_s += last_cpu_s;
    t1.push_back(a);
    t2.push_back(b);
    total.push_back(a + b);
    cpu.push_back(cpu_s);
  }
  // The part every sweep pays once (autopilot design, no-fault trajectory, basis blocks): a
  // two-run sweep of late faults, which are detected within a few blocks.
  std::vector<double> fixed;
  {
    FaultTimeSweep two;
    two.first_fault_s = 599.75;
    two.last_fault_s = 600.0;
    const auto plan = subfdc::experiment::PlanSweep(subfdc::experiment::PaperRunRequest(), two);
    for (int rep = 0; rep < repetitions; ++rep) {
      fixed.push_back(WallSeconds([&] { subfdc::experiment::RunBranchingSweep(plan, options); }));
    }
  }
  const double wall = Median(total);
  std::printf("B.1 + B.2 by the branching path: %d threads, %d repetitions, %zu + %zu runs\n",
              threads, repetitions, b1.size(), b2.size());
  std::printf("  B.1 median %.3f s (correct %d, misclassified %d, missed %d, premature %d)\n",
              Median(t1), r1.summary.correct, r1.summary.misclassified, r1.summary.missed,
              r1.summary.premature);
  std::printf("  B.2 median %.3f s (correct %d, misclassified %d, missed %d, premature %d)\n",
              Median(t2), r2.summary.correct, r2.summary.misclassified, r2.summary.missed,
              r2.summary.premature);
  std::printf(
      "  B.1 + B.2 median wall %.3f s (min %.3f, max %.3f): %.0f runs/s, %.3g simulated s "
      "per wall s\n",
      wall, *std::min_element(total.begin(), total.end()),
      *std::max_element(total.begin(), total.end()), runs / wall, runs * duration_s / wall);
  std::printf(
      "  CPU (user + system, all threads) median %.3f s = %.3f ms per run; the fixed part of "
      "one sweep (a 2-run sweep) median %.3f s wall\n",
      Median(cpu), 1e3 * Median(cpu) / runs, Median(fixed));

  if (!naive_too) return 0;
  // The naive path on a subset of both sweeps, and the fast path on the same subset.
  auto s1 = Plan(subfdc::sim::FaultKind::kSternPlaneJam, subset_step_s);
  const auto s2 = Plan(subfdc::sim::FaultKind::kRudderJam, subset_step_s);
  const double subset_runs = static_cast<double>(s1.size() + s2.size());
  CampaignResult n1, n2, f1, f2;
  const double naive = WallSeconds([&] {
    n1 = subfdc::experiment::RunCampaignNaive(s1, options);
    n2 = subfdc::experiment::RunCampaignNaive(s2, options);
  });
  const double naive_cpu = last_cpu_s;
  std::vector<double> fast_times;
  for (int rep = 0; rep < repetitions; ++rep) {
    fast_times.push_back(WallSeconds([&] {
      f1 = subfdc::experiment::RunBranchingSweep(s1, options);
      f2 = subfdc::experiment::RunBranchingSweep(s2, options);
    }));
  }
  const double fast = Median(fast_times);
  const int mismatches = CountMismatches(n1, f1) + CountMismatches(n2, f2);
  std::printf("Subset (every %.4g s, %.0f runs), naive path once vs branching path (median):\n",
              subset_step_s, subset_runs);
  std::printf(
      "  naive %.3f s (%.1f runs/s, %.2f ms/run, CPU %.2f ms/run)  branching %.3f s (%.1f "
      "runs/s)\n",
      naive, subset_runs / naive, 1e3 * naive / subset_runs, 1e3 * naive_cpu / subset_runs, fast,
      subset_runs / fast);
  std::printf("  records that differ: %d of %.0f\n", mismatches, subset_runs);
  std::printf("  speed-up, same subset: %.1fx\n", naive / fast);
  std::printf("  speed-up, per run (naive subset ms/run vs full B.1 + B.2 ms/run): %.1fx\n",
              (naive / subset_runs) / (wall / runs));
  std::printf("  naive B.1 + B.2 extrapolated: %.1f s\n", naive / subset_runs * runs);

  // The naive path with the former default integrator: CVODE Adams, first step estimated by CVODE.
  auto former = [](std::vector<PlannedRun> plan) {
    for (auto& p : plan) {
      p.request.scenario.integrator.method = subfdc::sim::OdeIntegrator::Method::kAdams;
      p.request.scenario.integrator.initial_step_s = 0.0;
    }
    return plan;
  };
  const auto c1 = former(s1), c2 = former(s2);
  const double before = WallSeconds([&] {
    subfdc::experiment::RunCampaignNaive(c1, options);
    subfdc::experiment::RunCampaignNaive(c2, options);
  });
  std::printf(
      "Former default (naive path, CVODE Adams) on the subset: %.3f s (%.2f ms/run, CPU %.2f "
      "ms/run)\n",
      before, 1e3 * before / subset_runs, 1e3 * last_cpu_s / subset_runs);
  std::printf(
      "  speed-up of B.1 + B.2 over the former code, per run: %.0fx (extrapolated %.1f s)\n",
      (before / subset_runs) / (wall / runs), before / subset_runs * runs);
  return mismatches == 0 ? 0 : 1;
}
