// Time of each figure at 1200x800 (render to pixels, then PNG encoding separately), and of
// creating a renderer (GL context, font, shaders). Synthetic inputs from tests/render/demo_data.
#include <benchmark/benchmark.h>

#include "render/png_codec.h"
#include "render/renderer.h"
#include "tests/render/demo_data.h"

namespace subfdc::render {
namespace {

const RenderOptions kOptions{1200, 800, 1.0};

Renderer& Shared() {
  static Renderer renderer;
  return renderer;
}

void BM_CreateRenderer(benchmark::State& state) {
  for (auto _ : state) {
    Renderer r;
    benchmark::DoNotOptimize(&r);
  }
}
BENCHMARK(BM_CreateRenderer)->Unit(benchmark::kMillisecond);

void BM_CreateContext(benchmark::State& state) {
  for (auto _ : state) {
    auto c = MakeOsMesaContext();
    benchmark::DoNotOptimize(c.get());
  }
}
BENCHMARK(BM_CreateContext)->Unit(benchmark::kMillisecond);

template <typename Data, typename Render>
void Figure(benchmark::State& state, const Data& data, Render render, bool png) {
  Renderer& r = Shared();
  (r.*render)(data, kOptions);  // warm: shaders compiled, buffers sized
  for (auto _ : state) {
    Image img = (r.*render)(data, kOptions);
    if (png) {
      auto bytes = EncodePng(img);
      benchmark::DoNotOptimize(bytes.data());
    }
    benchmark::DoNotOptimize(img.rgba.data());
  }
}

void BM_Trajectory(benchmark::State& s) {
  Figure(s, demo::Trajectory(), &Renderer::RenderTrajectory, false);
}
void BM_Statistics(benchmark::State& s) {
  Figure(s, demo::Statistics(), &Renderer::RenderStatistics, false);
}
void BM_Sweep(benchmark::State& s) {
  Figure(s, demo::Sweep(), &Renderer::RenderSweep, false);
}
void BM_Study(benchmark::State& s) {
  Figure(s, demo::Study(), &Renderer::RenderStudy, false);
}
void BM_TimeSeries(benchmark::State& s) {
  Figure(s, demo::TimeSeries(), &Renderer::RenderTimeSeries, false);
}
void BM_TimeSeriesPng(benchmark::State& s) {
  Figure(s, demo::TimeSeries(), &Renderer::RenderTimeSeries, true);
}
void BM_SweepPng(benchmark::State& s) {
  Figure(s, demo::Sweep(), &Renderer::RenderSweep, true);
}
BENCHMARK(BM_Trajectory)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Statistics)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Sweep)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Study)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TimeSeries)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TimeSeriesPng)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SweepPng)->Unit(benchmark::kMillisecond);

void BM_EncodePng(benchmark::State& state) {
  const Image img = Shared().RenderTimeSeries(demo::TimeSeries(), kOptions);
  for (auto _ : state) {
    auto bytes = EncodePng(img);
    benchmark::DoNotOptimize(bytes.data());
  }
}
BENCHMARK(BM_EncodePng)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace subfdc::render

BENCHMARK_MAIN();
