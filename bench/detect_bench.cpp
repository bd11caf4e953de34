// Cost of the T² detector: one block evaluation (two groups of two columns, n_obsv = 17) and
// DetectAll over 8000 samples (1000 s at 0.125 s), with fixed n_var and with parallel analysis;
// the run-effect fit of a calibration's model runs.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "detect/block_detector.h"
#include "detect/block_evaluator.h"
#include "detect/run_effects.h"

namespace {

using subfdc::detect::DetectorConfig;

Eigen::MatrixXd Maneuver(int n, double bend) {
  Eigen::MatrixXd m(n, 4);
  for (int i = 0; i < n; ++i) {
    const double t = 0.125 * i, late = std::max(0.0, t - 500.0);
    m.row(i) << 60.0 + 20.0 * std::sin(0.011 * t) + 0.5 * std::cos(0.13 * t) + bend * late * late,
        -0.05 * std::cos(0.011 * t) + 0.01 * std::sin(0.29 * t),
        0.02 * std::sin(0.021 * t) + 0.003 * std::cos(0.41 * t),
        1.2 * std::sin(0.007 * t) + 0.05 * std::sin(0.17 * t);
  }
  return m;
}

DetectorConfig Config(bool parallel_analysis) {
  DetectorConfig c;
  c.groups = {{"vertical", "stern_plane_jam", {0, 1}}, {"horizontal", "rudder_jam", {2, 3}}};
  if (parallel_analysis) c.components = subfdc::detect::ParallelAnalysis{20, 1};
  return c;
}

void BM_EvaluateBlock(benchmark::State& state) {
  const subfdc::detect::BlockEvaluator evaluator(Config(state.range(0) != 0), 4);
  const Eigen::MatrixXd basis = Maneuver(17, 0.0), real = Maneuver(17, 0.0).array() + 1e-3;
  for (auto _ : state) benchmark::DoNotOptimize(evaluator.Evaluate(basis, real));
}
BENCHMARK(BM_EvaluateBlock)->ArgName("parallel_analysis")->Arg(0)->Arg(1);

void BM_DetectAll8000(benchmark::State& state) {
  const int n = 8000;
  const Eigen::MatrixXd basis = Maneuver(n, 0.0), real = Maneuver(n, 0.01);
  const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(n, 0.0, 0.125 * (n - 1));
  const DetectorConfig config = Config(state.range(0) != 0);
  for (auto _ : state) benchmark::DoNotOptimize(subfdc::detect::DetectAll(basis, real, t, config));
  state.SetItemsProcessed(state.iterations() * n);
}
BENCHMARK(BM_DetectAll8000)
    ->ArgName("parallel_analysis")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMicrosecond);

/// Segment means the size of the realistic preset's (1001 segments of 8 samples, 8 channels),
/// one per run: 24 persistent shapes with decaying spreads, drawn per run, under noise.
std::vector<Eigen::MatrixXd> EffectRuns(int runs) {
  const Eigen::Index segments = 1001, channels = 8, shapes = 24;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd basis(segments * channels, shapes);
  for (Eigen::Index d = 0; d < basis.size(); ++d) basis.data()[d] = normal(rng);
  std::vector<Eigen::MatrixXd> out;
  for (int r = 0; r < runs; ++r) {
    Eigen::VectorXd weights(shapes);
    for (Eigen::Index i = 0; i < shapes; ++i) weights(i) = normal(rng) / (1.0 + i);
    Eigen::VectorXd run = basis * weights;
    for (Eigen::Index d = 0; d < run.size(); ++d) run(d) += 0.1 * normal(rng);
    out.emplace_back(Eigen::Map<const Eigen::MatrixXd>(run.data(), channels, segments).transpose());
  }
  return out;
}

void BM_FitRunEffects(benchmark::State& state) {
  const auto runs = EffectRuns(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(subfdc::detect::FitRunEffects(runs, 8, 16));
}
BENCHMARK(BM_FitRunEffects)->ArgName("runs")->Arg(300)->Arg(1500)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
