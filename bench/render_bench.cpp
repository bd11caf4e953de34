// Time of each figure at 1200x800 including PNG encoding, as served: thinned to the pixel grid
// and encoded with the default PngCompression ("Png"), beside the former path, every sample
// drawn and zlib level 6 with libpng's adaptive filter ("PngBaseline"); the ratio of their
// medians is printed at the end. Also the render and the encoding alone, and renderer and context
// creation. The figures' CPU column is the whole process's (llvmpipe rasterizes on threads of its
// own), so it also shows the work on a machine that others load. Synthetic inputs from
// tests/render/demo_data (time series and trajectory: 5,601 samples of 0.125 s; sweep: 2,201 runs,
// as the paper's B.1).
//
//   build/bin/render_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <map>
#include <string>

#include "render/png_codec.h"
#include "render/renderer.h"
#include "tests/render/demo_data.h"

namespace subfdc::render {
namespace {

const RenderOptions kThinned{1200, 800, 1.0, true};
const RenderOptions kEverySample{1200, 800, 1.0, false};
const PngCompression kFormerPng{6, true};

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

enum class Path { kPixelsOnly, kPng, kPngBaseline };

template <typename Data, typename Render>
void Figure(benchmark::State& state, const Data& data, Render render, Path path) {
  Renderer& r = Shared();
  const RenderOptions& options = path == Path::kPngBaseline ? kEverySample : kThinned;
  (r.*render)(data, options);  // warm: shaders compiled, buffers sized
  for (auto _ : state) {
    Image img = (r.*render)(data, options);
    if (path != Path::kPixelsOnly) {
      auto bytes = EncodePng(img, path == Path::kPng ? PngCompression{} : kFormerPng);
      state.counters["png_bytes"] = static_cast<double>(bytes.size());
      benchmark::DoNotOptimize(bytes.data());
    }
    benchmark::DoNotOptimize(img.rgba.data());
  }
}

#define SUBFDC_FIGURE_BENCHMARKS(Name, Data, Call)          \
  void BM_##Name(benchmark::State& s) {                     \
    Figure(s, Data, Call, Path::kPixelsOnly);               \
  }                                                         \
  void BM_##Name##Png(benchmark::State& s) {                \
    Figure(s, Data, Call, Path::kPng);                      \
  }                                                         \
  void BM_##Name##PngBaseline(benchmark::State& s) {        \
    Figure(s, Data, Call, Path::kPngBaseline);              \
  }                                                         \
  BENCHMARK(BM_##Name)->Unit(benchmark::kMillisecond);      \
  BENCHMARK(BM_##Name##Png)->Unit(benchmark::kMillisecond); \
  BENCHMARK(BM_##Name##PngBaseline)->Unit(benchmark::kMillisecond);

SUBFDC_FIGURE_BENCHMARKS(Trajectory, demo::Trajectory(), &Renderer::RenderTrajectory)
SUBFDC_FIGURE_BENCHMARKS(Statistics, demo::Statistics(), &Renderer::RenderStatistics)
SUBFDC_FIGURE_BENCHMARKS(Sweep, demo::Sweep(), &Renderer::RenderSweep)
SUBFDC_FIGURE_BENCHMARKS(Study, demo::Study(), &Renderer::RenderStudy)
SUBFDC_FIGURE_BENCHMARKS(TimeSeries, demo::TimeSeries(), &Renderer::RenderTimeSeries)

// One PNG setting on the committed figures of docs/figures (real runs: the stern plane jam's
// trajectory, statistics and time series, the B.1 sweep and the Fig. 4 study), encoded one after
// the other per iteration: time for the five and their total bytes. Arguments: zlib level, then
// 1 for libpng's adaptive filter or 0 for no filter.
void BM_PngSetting(benchmark::State& state) {
  static const std::vector<Image> figures = [] {
    std::vector<Image> images;
    for (const char* name : {"trajectory", "statistics", "timeseries", "reproduction_b1_sweep",
                             "reproduction_study"}) {
      const std::string path = std::string(SUBFDC_SOURCE_DIR) + "/docs/figures/" + name + ".png";
      std::ifstream in(path, std::ios::binary);
      images.push_back(DecodePng({std::istreambuf_iterator<char>(in), {}}));
    }
    return images;
  }();
  const PngCompression compression{static_cast<int>(state.range(0)), state.range(1) == 1};
  for (auto _ : state) {
    std::size_t bytes = 0;
    for (const Image& image : figures) bytes += EncodePng(image, compression).size();
    state.counters["png_bytes"] = static_cast<double>(bytes);
  }
}
BENCHMARK(BM_PngSetting)
    ->ArgsProduct({{1, 2, 3, 4, 5, 6, 9}, {0, 1}})
    ->ArgNames({"level", "adaptive"})
    ->Unit(benchmark::kMillisecond);

// Prints the console report, then "X: baseline / new = ratio" from the medians (or the single
// run without repetitions) of every BM_<Figure>Png and BM_<Figure>PngBaseline pair.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& run : runs) {
      const bool median = run.run_type == Run::RT_Aggregate && run.aggregate_name == "median";
      if (run.run_type == Run::RT_Iteration || median) {
        wall_ms_[run.run_name.function_name] = run.GetAdjustedRealTime();
      }
    }
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    for (const auto& [name, baseline] : wall_ms_) {
      const std::string suffix = "PngBaseline";
      if (name.size() <= suffix.size() ||
          name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) {
        continue;
      }
      const std::string fast = name.substr(0, name.size() - std::string("Baseline").size());
      if (auto it = wall_ms_.find(fast); it != wall_ms_.end() && it->second > 0) {
        std::printf("%s: baseline %.1f ms / new %.1f ms = %.2fx (wall)\n", fast.c_str(), baseline,
                    it->second, baseline / it->second);
      }
    }
  }

 private:
  std::map<std::string, double> wall_ms_;
};

}  // namespace
}  // namespace subfdc::render

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  subfdc::render::RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
