// The cache of recorded basis runs: what it keeps, what it drops, and that a run through it is
// the run without it.

#include <gtest/gtest.h>

#include <thread>

#include "experiment/basis_cache.h"
#include "experiment/run_experiment.h"

namespace subfdc::experiment {
namespace {

bool SameBits(const sim::VehicleSample& a, const sim::VehicleSample& b) {
  return a.measured == b.measured && a.true_measured == b.true_measured && a.nu == b.nu &&
         a.eta == b.eta && a.commanded_rad == b.commanded_rad && a.applied_rad == b.applied_rad;
}

sim::Scenario ShortPaper(double final_depth_change_m = 0.0) {
  sim::Scenario s = sim::PaperScenario();
  s.maneuver.duration_s = 100.0;
  s.maneuver.depth_m.change += final_depth_change_m;
  return s;
}

TEST(BasisCache, KeepsOneRecordPerBasisAndCountsHitsAndMisses) {
  BasisCache cache(64u << 20);
  sim::Scenario a = ShortPaper();
  const auto first = cache.Find(a);
  ASSERT_NE(first, nullptr);
  a.faults = {{sim::FaultKind::kRudderJam, 50.0, std::nullopt}};
  a.noise = {{sim::MeasuredVariable::kDepth, sim::NoiseDistribution::kUniform, 0.07}};
  a.noise_seed = 12;
  EXPECT_EQ(cache.Find(a), first);  // Only the real vehicle differs.
  const auto other = cache.Find(ShortPaper(1.0));
  ASSERT_NE(other, nullptr);
  EXPECT_NE(other, first);
  const BasisCache::Statistics s = cache.statistics();
  EXPECT_EQ(s.hits, 1u);
  EXPECT_EQ(s.misses, 2u);
  EXPECT_EQ(s.records, 2u);
  EXPECT_EQ(s.bytes, first->bytes() + other->bytes());
  EXPECT_EQ(s.evictions, 0u);
}

TEST(BasisCache, DropsTheLeastRecentlyUsedToStayWithinItsBudget) {
  const std::size_t one = sim::BasisRecordBytes(ShortPaper());
  BasisCache cache(4 * one);  // Room for four records; larger ones than one are still kept.
  for (int i = 0; i < 4; ++i) ASSERT_NE(cache.Find(ShortPaper(i)), nullptr);
  ASSERT_NE(cache.Find(ShortPaper(0)), nullptr);  // Now the most recent.
  ASSERT_NE(cache.Find(ShortPaper(4)), nullptr);  // Drops 1, the least recent.
  BasisCache::Statistics s = cache.statistics();
  EXPECT_EQ(s.evictions, 1u);
  EXPECT_EQ(s.records, 4u);
  EXPECT_LE(s.bytes, s.capacity_bytes);
  cache.Find(ShortPaper(0));
  EXPECT_EQ(cache.statistics().hits, 2u);
  cache.Find(ShortPaper(1));
  s = cache.statistics();
  EXPECT_EQ(s.hits, 2u);
  EXPECT_EQ(s.misses, 6u);
}

TEST(BasisCache, RecordsNothingTooLargeForItsBudgetAndRemembersFailures) {
  BasisCache cache(3 * sim::BasisRecordBytes(ShortPaper()));  // A quarter is below one record.
  EXPECT_EQ(cache.Find(ShortPaper()), nullptr);
  EXPECT_EQ(cache.statistics().bypassed, 1u);
  EXPECT_EQ(cache.statistics().records, 0u);
  EXPECT_EQ(BasisCache(0).Find(ShortPaper()), nullptr);

  BasisCache roomy(64u << 20);
  sim::Scenario bad = ShortPaper();
  bad.vehicle_length_m = 0.0;  // The scenario check refuses it.
  EXPECT_EQ(roomy.Find(bad), nullptr);
  EXPECT_EQ(roomy.Find(bad), nullptr);
  BasisCache::Statistics s = roomy.statistics();
  EXPECT_EQ(s.failed, 1u);
  EXPECT_EQ(s.failed_before, 1u);
  EXPECT_EQ(s.misses, 0u);
  EXPECT_EQ(s.bypassed, 0u);
  EXPECT_EQ(s.records, 0u);
  // A valid scenario whose basis leaves the model's domain (the strongest buoyancy error the
  // scenario check allows sinks it until v^2 + w^2 reaches U^2): RecordBasis throws
  // std::domain_error, the lookup fails, and the next one does not record again.
  sim::Scenario sinking = ShortPaper();
  sinking.maneuver.duration_s = 300.0;
  sinking.buoyancy_k1_per_m = 1e-2;
  sinking.buoyancy_k2_per_m2 = 1e-4;
  sinking.buoyancy_k3_per_m3 = 1e-6;
  ASSERT_NO_THROW(sinking.Validate());
  EXPECT_THROW(sim::RecordBasis(sinking), std::domain_error);
  EXPECT_EQ(roomy.Find(sinking), nullptr);
  EXPECT_EQ(roomy.Find(sinking), nullptr);
  s = roomy.statistics();
  EXPECT_EQ(s.failed, 2u);
  EXPECT_EQ(s.failed_before, 2u);
  EXPECT_EQ(s.misses, 0u);
  // A failure is remembered for its scenario only.
  ASSERT_NE(roomy.Find(ShortPaper()), nullptr);
  EXPECT_EQ(roomy.statistics().misses, 1u);
}

TEST(BasisCache, ThreadsShareOneRecord) {
  for (const bool warm : {true, false}) {
    BasisCache cache(64u << 20);
    if (warm) {
      ASSERT_NE(cache.Find(ShortPaper()), nullptr);
    }
    std::vector<std::shared_ptr<const sim::BasisRecord>> found(4);
    std::vector<std::thread> threads;
    for (std::size_t i = 0; i < found.size(); ++i) {
      threads.emplace_back([&, i] { found[i] = cache.Find(ShortPaper()); });
    }
    for (auto& t : threads) t.join();
    // Cold, several threads may record at once; all get the one that was kept.
    ASSERT_NE(found[0], nullptr);
    for (const auto& r : found) EXPECT_EQ(r, found[0]);
    const BasisCache::Statistics s = cache.statistics();
    EXPECT_EQ(s.records, 1u);
    EXPECT_EQ(s.bytes, found[0]->bytes());
    EXPECT_EQ(s.hits + s.misses, warm ? 5u : 4u);
  }
}

// The detector sees the same samples, so it decides the same at the same time.
TEST(BasisCache, ARunThroughTheCacheIsTheRunWithoutIt) {
  BasisCache cache(64u << 20);
  for (const auto& request : {PaperRunRequest(), RealisticRunRequest()}) {
    RunRequest jam = request;
    jam.scenario.maneuver.duration_s = 400.0;
    jam.scenario.faults = {{sim::FaultKind::kSternPlaneJam, 250.0, std::nullopt}};
    RunOptions cached;
    cached.basis_cache = &cache;
    for (int repeat = 0; repeat < 2; ++repeat) {
      const RunResult a = RunExperiment(jam);
      const RunResult b = RunExperiment(jam, cached);
      ASSERT_EQ(a.samples.size(), b.samples.size());
      for (std::size_t k = 0; k < a.samples.size(); ++k) {
        ASSERT_TRUE(a.samples[k].reference == b.samples[k].reference &&
                    SameBits(a.samples[k].real, b.samples[k].real) &&
                    SameBits(a.samples[k].basis, b.samples[k].basis))
            << "sample " << k;
      }
      ASSERT_EQ(a.blocks.size(), b.blocks.size());
      for (std::size_t i = 0; i < a.blocks.size(); ++i) {
        ASSERT_EQ(a.blocks[i].groups.size(), b.blocks[i].groups.size());
        for (std::size_t g = 0; g < a.blocks[i].groups.size(); ++g) {
          EXPECT_EQ(a.blocks[i].groups[g].t2_sum, b.blocks[i].groups[g].t2_sum);
        }
      }
      ASSERT_TRUE(a.detection.has_value());
      EXPECT_EQ(a.detection->t_s, b.detection->t_s);
      EXPECT_EQ(a.detection->fault_class, b.detection->fault_class);
    }
  }
  // The realistic preset differs from the paper's scenario in its real vehicle alone.
  EXPECT_EQ(cache.statistics().misses, 1u);
  EXPECT_EQ(cache.statistics().hits, 3u);
}

}  // namespace
}  // namespace subfdc::experiment
