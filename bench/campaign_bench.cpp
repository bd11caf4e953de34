// Cost of the paper's experiment piece by piece (docs/performance.md): the vehicle's
// right-hand side, one 0.125 s sample of the vehicle under each integrator, one full 1000 s run
// with both vehicles and detection, fault-time sweeps by the naive and the branching path, and a
// run judged by a calibration's residual methods.
//   build/bin/campaign_bench --benchmark_filter=. --benchmark_repetitions=5
// The whole B.1 + B.2 figure with speed-up ratios is bench/sweeps_bench.cpp (subfdc-bench-sweeps).

#include <benchmark/benchmark.h>

#include "experiment/branching_sweep.h"
#include "experiment/campaign.h"
#include "experiment/robust_evaluation.h"
#include "sim/twin_simulation.h"
#include "sim/vehicle_definition.h"

namespace subfdc {
namespace {

sim::OdeIntegrator::Method MethodArg(std::int64_t i) {
  switch (i) {
    case 0:
      return sim::OdeIntegrator::Method::kAdams;
    case 1:
      return sim::OdeIntegrator::Method::kRungeKutta23;
    case 2:
      return sim::OdeIntegrator::Method::kRungeKutta45;
    default:
      return sim::OdeIntegrator::Method::kFixedStepRk3;
  }
}

// A state in mid-maneuver: the basis vehicle of the paper scenario at 200 s.
struct MidManeuver {
  MidManeuver() : twin(sim::PaperScenario()) {
    for (int k = 0; k < 1600; ++k) sample = twin.Step();
  }
  sim::TwinSimulation twin;
  sim::Sample sample;
};

const MidManeuver& Mid() {
  static const MidManeuver* mid = new MidManeuver();
  return *mid;
}

sim::ConstantSpeedState MidManeuverState() {
  const MidManeuver& mid = Mid();
  sim::ConstantSpeedState x = sim::ConstantSpeedVehicle::Level(0.0, 0.0);
  x.segment<5>(sim::kSway) = mid.sample.basis.nu.tail<5>();
  x.segment<6>(sim::kNorth) = mid.sample.basis.eta;
  for (int s = 0; s < sim::kSurfaceCount; ++s) {
    x(sim::kRudderState + s) = mid.sample.basis.applied_rad[s];
  }
  return x;
}

void BM_VehicleRhs(benchmark::State& state) {
  const MidManeuver& mid = Mid();
  sim::ConstantSpeedState x = MidManeuverState();
  const sim::ActuatorInput input{};
  for (auto _ : state) {
    benchmark::DoNotOptimize(x);
    benchmark::DoNotOptimize(mid.twin.vehicle().Derivative(x, input));
  }
}
BENCHMARK(BM_VehicleRhs);

// The baseline for BM_VehicleRhs: the accelerations as the rhs computed them before the constant
// block's inverse and Sherman-Morrison, by a partial-pivoting LU of the 5 x 5 reduced mass matrix
// at every call; the force terms are the same.
void BM_VehicleRhsReducedLu(benchmark::State& state) {
  const MidManeuver& mid = Mid();
  const sim::ConstantSpeedVehicle& vehicle = mid.twin.vehicle();
  sim::ConstantSpeedState x = MidManeuverState();
  for (auto _ : state) {
    benchmark::DoNotOptimize(x);
    const sim::Vector6 nu = vehicle.BodyVelocity(x);
    const sim::Vector6 eta = x.segment<6>(sim::kNorth);
    const double bow = x(sim::kBowPlaneState);
    const sim::Vector6 tau = vehicle.model().TotalForce(
        nu, sim::EulerTrigonometry(eta), {x(sim::kRudderState), x(sim::kSternPlaneState), bow, bow},
        sim::PropellerState{}, 0.0);
    const sim::Matrix6& m = vehicle.model().MassMatrix();
    Eigen::Matrix<double, 5, 5> reduced = m.block<5, 5>(1, 1);
    reduced.col(0) -= m.block<5, 1>(1, 0) * (nu(1) / nu(0));
    reduced.col(1) -= m.block<5, 1>(1, 0) * (nu(2) / nu(0));
    sim::ConstantSpeedState x_dot = sim::ConstantSpeedState::Zero();
    x_dot.segment<5>(sim::kSway) = reduced.partialPivLu().solve(tau.tail<5>());
    x_dot.segment<6>(sim::kNorth) = sim::NpsAuvModel::Kinematics(sim::EulerTrigonometry(eta), nu);
    benchmark::DoNotOptimize(x_dot);
  }
}
BENCHMARK(BM_VehicleRhsReducedLu);

// One sample of the vehicle loop (measure, autopilot, restart, integrate 0.125 s), repeatedly from
// the same mid-maneuver state. Arg: 0 CVODE Adams, 1 adaptive RK 3(2) (ARKODE), 2 RK 5(4)
// (ARKODE), 3 fixed-step RK3 (Boost.Odeint). Counters: integrator steps and rhs calls per sample.
void BM_VehicleLoopSample(benchmark::State& state) {
  const MidManeuver& mid = Mid();
  sim::Scenario scenario = mid.twin.scenario();
  scenario.integrator.method = MethodArg(state.range(0));
  if (state.range(0) == 0) scenario.integrator.initial_step_s = 0.0;  // As the former default.
  sim::VehicleLoop source(mid.twin.vehicle(), mid.twin.autopilot(), scenario, {}, {});
  const sim::VehicleLoopState start = source.Snapshot();
  sim::VehicleLoop loop(mid.twin.vehicle(), mid.twin.autopilot(), scenario, {}, {});
  sim::VehicleLoopState at_200;
  {
    // Fly to 200 s with this integrator so the state is mid-maneuver.
    loop.Restore(start, 0.0, {});
    for (int k = 0; k < 1600; ++k) {
      const double t = k * scenario.sample_time_s;
      loop.Step(t, scenario.maneuver.At(t));
    }
    at_200 = loop.Snapshot();
  }
  const double t = 1600 * scenario.sample_time_s;
  const sim::Measurement reference = scenario.maneuver.At(t);
  const auto before = loop.integrator().statistics();
  for (auto _ : state) {
    loop.Restore(at_200, t, {});
    benchmark::DoNotOptimize(loop.Step(t, reference));
  }
  const auto after = loop.integrator().statistics();
  const double samples = static_cast<double>(after.restarts - before.restarts);
  state.counters["steps/sample"] = static_cast<double>(after.steps - before.steps) / samples;
  state.counters["rhs/sample"] =
      static_cast<double>(after.rhs_evaluations - before.rhs_evaluations) / samples;
}
BENCHMARK(BM_VehicleLoopSample)->ArgName("method")->Arg(0)->Arg(1)->Arg(2)->Arg(3);

// One full 1000 s run, both vehicles and detection, no early stop (a single run as the server
// makes it). Arg: integrator as above.
void BM_FullRun(benchmark::State& state) {
  experiment::RunRequest request = experiment::PaperRunRequest();
  request.scenario.faults = {{sim::FaultKind::kSternPlaneJam, 250.0, std::nullopt}};
  request.scenario.integrator.method = MethodArg(state.range(0));
  if (state.range(0) == 0) request.scenario.integrator.initial_step_s = 0.0;
  experiment::RunOptions options;
  options.keep_samples = false;
  for (auto _ : state) benchmark::DoNotOptimize(experiment::RunExperiment(request, options));
  state.counters["sim_s/s"] =
      benchmark::Counter(2000.0, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_FullRun)->ArgName("method")->Arg(0)->Arg(1)->Arg(3)->Unit(benchmark::kMillisecond);

// BM_FullRun/method:3 with its basis run read from a warm cache (experiment/basis_cache.h), as
// the server makes a run of a scenario it has run before: the same samples, bit for bit. Arg:
// the real vehicle's sensors, 0 exact (it repeats the basis until the jam, so it is simulated
// from 250 s on) or 1 the realistic preset's (simulated throughout).
void BM_FullRunCachedBasis(benchmark::State& state) {
  experiment::RunRequest request =
      state.range(0) == 0 ? experiment::PaperRunRequest() : experiment::RealisticRunRequest();
  request.scenario.faults = {{sim::FaultKind::kSternPlaneJam, 250.0, std::nullopt}};
  experiment::BasisCache cache(64u << 20);
  experiment::RunOptions options;
  options.keep_samples = false;
  options.basis_cache = &cache;
  benchmark::DoNotOptimize(experiment::RunExperiment(request, options));  // Warms the cache.
  for (auto _ : state) benchmark::DoNotOptimize(experiment::RunExperiment(request, options));
  if (cache.statistics().misses != 1) state.SkipWithError("the basis was recorded again");
  state.counters["record_MB"] = static_cast<double>(cache.statistics().bytes) / 1e6;
}
BENCHMARK(BM_FullRunCachedBasis)->ArgName("sensors")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The first run of a scenario through a cache: it records the whole basis run (4.1 MB of fresh
// memory), then runs as BM_FullRunCachedBasis/sensors:0.
void BM_FullRunColdCache(benchmark::State& state) {
  experiment::RunRequest request = experiment::PaperRunRequest();
  request.scenario.faults = {{sim::FaultKind::kSternPlaneJam, 250.0, std::nullopt}};
  experiment::RunOptions options;
  options.keep_samples = false;
  for (auto _ : state) {
    experiment::BasisCache cache(64u << 20);
    options.basis_cache = &cache;
    benchmark::DoNotOptimize(experiment::RunExperiment(request, options));
  }
}
BENCHMARK(BM_FullRunColdCache)->Unit(benchmark::kMillisecond);

// BM_FullRunCachedBasis/sensors:1's baseline: the realistic preset's run with both vehicles
// simulated.
void BM_FullRunRealistic(benchmark::State& state) {
  experiment::RunRequest request = experiment::RealisticRunRequest();
  request.scenario.faults = {{sim::FaultKind::kSternPlaneJam, 250.0, std::nullopt}};
  experiment::RunOptions options;
  options.keep_samples = false;
  for (auto _ : state) benchmark::DoNotOptimize(experiment::RunExperiment(request, options));
}
BENCHMARK(BM_FullRunRealistic)->Unit(benchmark::kMillisecond);

// What a server request costs before its first block and for a small run, HTTP aside: a run of
// Arg samples of the paper scenario (17 = exactly the first block of n_obsv = 17; 481 = 60 s),
// both vehicles and detection, including the scenario check and the autopilot design.
void BM_ShortRun(benchmark::State& state) {
  experiment::RunRequest request = experiment::PaperRunRequest();
  request.scenario.maneuver.duration_s =
      static_cast<double>(state.range(0) - 1) * request.scenario.sample_time_s;
  experiment::RunOptions options;
  options.keep_samples = true;
  for (auto _ : state) benchmark::DoNotOptimize(experiment::RunExperiment(request, options));
}
BENCHMARK(BM_ShortRun)->ArgName("samples")->Arg(17)->Arg(481)->Unit(benchmark::kMillisecond);

// A calibration of the realistic preset, small (20 + 10 runs) since only its shape matters here.
const experiment::Calibration& SmallRealisticCalibration() {
  static const experiment::Calibration* calibration = [] {
    experiment::CalibrationSettings settings;
    settings.model_runs = 20;
    settings.threshold_runs = 10;
    return new experiment::Calibration(experiment::Calibrate(sim::RealisticScenario(), settings));
  }();
  return *calibration;
}

// What judging a run by the residual methods costs (docs/performance.md, "A campaign's runs judged
// by one calibration"): building the judge (the calibrated scenario's basis run, the curve
// thresholds, the run-effect posteriors), which a campaign does once ...
void BM_CalibrationJudgeBuild(benchmark::State& state) {
  const experiment::Calibration& calibration = SmallRealisticCalibration();
  const experiment::DetectorSettings paper = experiment::PaperDetectorSettings();
  std::size_t bytes = 0;
  for (auto _ : state) {
    const experiment::CalibrationJudge judge(calibration, paper);
    benchmark::DoNotOptimize(&judge);
    bytes = judge.MemoryBytes();
  }
  // What a server's calibration job keeps for its kept judge (server/judge_slot.h).
  state.counters["judge_bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_CalibrationJudgeBuild)->Unit(benchmark::kMillisecond);

// ... and one 1000 s run judged with it (a rudder jam at 300 s), which each run does.
void BM_CalibrationJudgeRun(benchmark::State& state) {
  const experiment::Calibration& calibration = SmallRealisticCalibration();
  const experiment::CalibrationJudge judge(calibration, experiment::PaperDetectorSettings());
  const std::vector<sim::Fault> faults = {{sim::FaultKind::kRudderJam, 300.0, std::nullopt}};
  for (auto _ : state) benchmark::DoNotOptimize(judge.JudgeRun(5000001, faults));
}
BENCHMARK(BM_CalibrationJudgeRun)->Unit(benchmark::kMillisecond);

// A fault-time sweep of stern-plane jams, 50 s to 600 s; Arg 0 = step 0.25 s (B.1, 2,201 runs),
// otherwise the step in seconds. Second arg: 0 naive, 1 branching. Two threads.
void BM_Sweep(benchmark::State& state) {
  experiment::FaultTimeSweep sweep;
  sweep.step_s = state.range(0) == 0 ? 0.25 : static_cast<double>(state.range(0));
  const auto plan = experiment::PlanSweep(experiment::PaperRunRequest(), sweep);
  experiment::CampaignOptions options;
  options.threads = 2;
  for (auto _ : state) {
    benchmark::DoNotOptimize(state.range(1) == 0 ? experiment::RunCampaignNaive(plan, options)
                                                 : experiment::RunBranchingSweep(plan, options));
  }
  state.counters["runs/s"] = benchmark::Counter(static_cast<double>(plan.size()),
                                                benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_Sweep)
    ->ArgNames({"step_s", "branch"})
    ->Args({25, 0})
    ->Args({25, 1})
    ->Args({0, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace subfdc

BENCHMARK_MAIN();
