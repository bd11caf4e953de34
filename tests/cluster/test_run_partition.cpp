// The split of a campaign's runs over the processes of a job.

#include <gtest/gtest.h>

#include "cluster/run_partition.h"

namespace subfdc::cluster {
namespace {

TEST(RunPartition, BlocksCoverEveryRunOnceInRankOrderWithSizesWithinOne) {
  for (std::size_t runs = 0; runs <= 23; ++runs) {
    for (int processes = 1; processes <= 7; ++processes) {
      std::vector<std::size_t> all;
      std::size_t smallest = runs, largest = 0;
      for (int rank = 0; rank < processes; ++rank) {
        const auto share = RunsOfRank(runs, processes, rank);
        all.insert(all.end(), share.begin(), share.end());
        smallest = std::min(smallest, share.size());
        largest = std::max(largest, share.size());
      }
      ASSERT_EQ(all.size(), runs) << runs << " runs, " << processes << " processes";
      for (std::size_t i = 0; i < runs; ++i) ASSERT_EQ(all[i], i);
      EXPECT_LE(largest - smallest, 1u) << runs << " runs, " << processes << " processes";
    }
  }
}

TEST(RunPartition, TheBlocksOfTenRunsOverThreeProcesses) {
  EXPECT_EQ(RunsOfRank(10, 3, 0), (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_EQ(RunsOfRank(10, 3, 1), (std::vector<std::size_t>{3, 4, 5}));
  EXPECT_EQ(RunsOfRank(10, 3, 2), (std::vector<std::size_t>{6, 7, 8, 9}));
  EXPECT_TRUE(RunsOfRank(2, 3, 0).empty());
}

TEST(RunPartition, ARankOutsideTheJobIsRejected) {
  EXPECT_THROW(RunsOfRank(10, 3, 3), std::invalid_argument);
  EXPECT_THROW(RunsOfRank(10, 3, -1), std::invalid_argument);
  EXPECT_THROW(RunsOfRank(10, 0, 0), std::invalid_argument);
}

}  // namespace
}  // namespace subfdc::cluster
