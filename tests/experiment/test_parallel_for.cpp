// ParallelFor, the thread pool of every Monte Carlo loop: every item runs once whatever the thread
// count, progress is counted once per item, and a failure is reported the same way whatever the
// threads' timing.

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "experiment/parallel_for.h"

namespace subfdc::experiment {
namespace {

TEST(ParallelFor, RunsEveryItemOnceAndCountsEachDone) {
  for (int threads : {0, 1, 2, 7}) {
    std::vector<int> runs(100, 0);
    std::vector<std::size_t> counts;
    ParallelFor(
        runs.size(), threads, nullptr, [&](std::size_t done) { counts.push_back(done); },
        [&](std::size_t i) { ++runs[i]; });
    EXPECT_EQ(runs, std::vector<int>(100, 1)) << threads << " threads";
    ASSERT_EQ(counts.size(), 100u) << threads << " threads";
    for (std::size_t k = 0; k < counts.size(); ++k) EXPECT_EQ(counts[k], k + 1);
  }
}

TEST(ParallelFor, NoItemsRunsNothing) {
  bool ran = false;
  ParallelFor(0, 2, nullptr, nullptr, [&](std::size_t) { ran = true; });
  EXPECT_FALSE(ran);
}

// Items 30 and 60 fail; on any thread count the error is item 30's, since an item below a failed
// one was taken before it and runs to its end. With more than one thread, item 30 throws only
// after item 60 has: the first failure in time is 60's.
TEST(ParallelFor, ReportsTheLowestFailedItemNamingIt) {
  for (int threads : {1, 2, 4}) {
    for (int trial = 0; trial < 5; ++trial) {
      std::atomic<bool> sixty_failed{false};
      try {
        ParallelFor(100, threads, nullptr, nullptr, [&](std::size_t i) {
          if (i == 30 && threads > 1) {
            const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
            while (!sixty_failed && std::chrono::steady_clock::now() < deadline) {
              std::this_thread::yield();
            }
          }
          if (i == 60) sixty_failed = true;
          if (i == 30 || i == 60) throw std::domain_error("bad run " + std::to_string(i));
        });
        ADD_FAILURE() << "no exception";
      } catch (const std::runtime_error& e) {
        EXPECT_STREQ(e.what(), "item 30: bad run 30") << threads << " threads";
      }
    }
  }
}

TEST(ParallelFor, RethrowsAsThrownWhenAsked) {
  EXPECT_THROW(ParallelFor(
                   2, 2, nullptr, nullptr,
                   [](std::size_t i) {
                     if (i == 1) throw std::domain_error("source 1");
                   },
                   ItemFailure::kRethrowAsThrown),
               std::domain_error);
}

TEST(ParallelFor, AnExceptionNotFromStdExceptionIsReportedNotFatal) {
  try {
    ParallelFor(4, 2, nullptr, nullptr, [](std::size_t i) {
      if (i == 2) throw 42;
    });
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "item 2: an exception not derived from std::exception");
  }
}

TEST(ParallelFor, AProgressCallbackThatThrowsFailsItsItem) {
  try {
    ParallelFor(
        5, 2, nullptr,
        [](std::size_t done) {
          if (done == 3) throw std::logic_error("progress");
        },
        [](std::size_t) {});
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("item ", 0), 0u) << what;
    EXPECT_EQ(what.substr(what.size() - 10), ": progress") << what;
  }
}

TEST(ParallelFor, CancelStopsTakingItems) {
  std::atomic<bool> cancel{false};
  std::atomic<int> ran{0};
  EXPECT_THROW(ParallelFor(1000, 2, &cancel, nullptr,
                           [&](std::size_t i) {
                             ++ran;
                             if (i == 10) cancel = true;
                           }),
               Cancelled);
  EXPECT_LT(ran.load(), 1000);
  EXPECT_GE(ran.load(), 11);
}

}  // namespace
}  // namespace subfdc::experiment
