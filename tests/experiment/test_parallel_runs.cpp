// RunInParallel, the campaigns' thread pool: a run's exception of any type is that run's error,
// and what fails outside the runs (the progress callback) fails the campaign without ending the
// process.

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "experiment/parallel_runs.h"

namespace subfdc::experiment {
namespace {

std::vector<PlannedRun> PlanOf(std::size_t runs) {
  std::vector<PlannedRun> plan(runs);
  for (std::size_t i = 0; i < runs; ++i) plan[i].run.index = i;
  return plan;
}

TEST(RunInParallel, ARunsExceptionOfAnyTypeIsItsError) {
  CampaignOptions options;
  options.threads = 2;
  const CampaignResult result = RunInParallel(PlanOf(4), options, [] {
    return CampaignWorker([](const PlannedRun& planned, CampaignRun&) -> bool {
      if (planned.run.index == 1) throw std::domain_error("bad run");
      if (planned.run.index == 2) throw 42;
      return true;
    });
  });
  ASSERT_EQ(result.runs.size(), 4u);
  EXPECT_EQ(result.runs[0].error, "");
  EXPECT_EQ(result.runs[1].error, "bad run");
  EXPECT_EQ(result.runs[2].error, "an exception not derived from std::exception");
  EXPECT_FALSE(result.cancelled);
}

TEST(RunInParallel, AThrowingProgressCallbackFailsTheCampaign) {
  CampaignOptions options;
  options.threads = 2;
  options.on_progress = [](std::size_t done, std::size_t) {
    if (done == 3) throw std::logic_error("progress");
  };
  EXPECT_THROW(
      RunInParallel(
          PlanOf(20), options,
          [] { return CampaignWorker([](const PlannedRun&, CampaignRun&) { return true; }); }),
      std::logic_error);
}

}  // namespace
}  // namespace subfdc::experiment
