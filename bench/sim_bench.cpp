// One 1000 s run of the paper's scenario with both vehicles, with and
// without the detector. Run: build/bin/sim_bench --benchmark_repetitions=5
//   --benchmark_report_aggregates_only=true   (medians are the figures to quote)

#include <benchmark/benchmark.h>

#include "experiment/run_experiment.h"
#include "sim/twin_simulation.h"

namespace {

using namespace subfdc;

void BM_PaperRunBothVehicles(benchmark::State& state) {
  sim::Scenario scenario = sim::PaperScenario();
  scenario.faults = {{sim::FaultKind::kSternPlaneJam, 250.0, std::nullopt}};
  for (auto _ : state) {
    sim::TwinSimulation simulation(scenario);
    double depth = 0.0;
    while (!simulation.done()) depth += simulation.Step().real.eta(2);
    benchmark::DoNotOptimize(depth);
  }
  state.counters["simulated_s_per_s"] = benchmark::Counter(
      scenario.maneuver.duration_s, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_PaperRunBothVehicles)->Unit(benchmark::kMillisecond);

void BM_PaperRunWithDetection(benchmark::State& state) {
  experiment::RunRequest request = experiment::PaperRunRequest();
  request.scenario.faults = {{sim::FaultKind::kSternPlaneJam, 250.0, std::nullopt}};
  experiment::RunOptions options;
  options.keep_samples = false;
  for (auto _ : state) {
    const auto result = experiment::RunExperiment(request, options);
    benchmark::DoNotOptimize(result.record.detection_time_s);
  }
}
BENCHMARK(BM_PaperRunWithDetection)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
