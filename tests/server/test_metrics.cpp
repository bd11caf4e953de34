// The basis cache's figures in /metrics: counters that follow the cache however often and from
// however many threads it is scraped.

#include <gtest/gtest.h>

#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "server/metrics.h"

namespace subfdc::server {
namespace {

double Value(const std::string& text, const std::string& series) {
  const std::regex line("(^|\n)" + std::regex_replace(series, std::regex(R"([{}"])"), R"(\$&)") +
                        " ([0-9.e+]+)");
  std::smatch m;
  if (!std::regex_search(text, m, line)) return -1.0;
  return std::stod(m[2]);
}

sim::Scenario ShortPaper(double depth_change_m) {
  sim::Scenario s = sim::PaperScenario();
  s.maneuver.duration_s = 20.0;
  s.maneuver.depth_m.change += depth_change_m;
  return s;
}

TEST(Metrics, CountBasisCacheLookupsOnceEachUnderConcurrentScrapes) {
  experiment::BasisCache cache(64u << 20);
  Metrics metrics;
  std::vector<std::thread> threads;
  threads.emplace_back([&] {
    for (int i = 0; i < 40; ++i) cache.Find(ShortPaper(i % 4));
  });
  for (int t = 0; t < 3; ++t) {
    threads.emplace_back([&] {
      for (int i = 0; i < 200; ++i) metrics.ObserveBasisCache(cache);
    });
  }
  for (auto& t : threads) t.join();
  metrics.ObserveBasisCache(cache);
  const std::string text = metrics.Serialize();
  EXPECT_EQ(Value(text, R"(subfdc_basis_cache_lookups_total{result="hit"})"), 36.0) << text;
  EXPECT_EQ(Value(text, R"(subfdc_basis_cache_lookups_total{result="miss"})"), 4.0);
  EXPECT_EQ(Value(text, "subfdc_basis_cache_records"), 4.0);
  EXPECT_EQ(Value(text, "subfdc_basis_cache_bytes"), static_cast<double>(cache.statistics().bytes));
}

}  // namespace
}  // namespace subfdc::server
