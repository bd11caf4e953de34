// The server's hosting pieces: options and their environment variables, the bounded worker pool,
// and retention of finished jobs.

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <future>
#include <sstream>
#include <thread>

#include "experiment/residual_detection.h"
#include "server/jobs.h"
#include "server/options.h"
#include "server/worker_pool.h"

namespace subfdc::server {
namespace {

using namespace std::chrono_literals;

// What ParseOptions says of `args`: its error's message, or "(accepted)".
std::string OptionsMessage(const std::vector<std::string>& args) {
  try {
    ParseOptions(args);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(Options, DefaultsAreTheDocumentedOnes) {
  const auto o = ParseOptions({});
  EXPECT_EQ(o.host, "127.0.0.1");
  EXPECT_EQ(o.port, 8080);
  EXPECT_EQ(o.max_streams, 8u);
  EXPECT_EQ(o.http_threads, 16);  // max_streams + 8
  EXPECT_EQ(o.max_body_bytes, 8u << 20);
  EXPECT_EQ(o.max_queued_jobs, 16u);
  EXPECT_EQ(o.max_campaign_runs, 2500u);
  EXPECT_TRUE(o.render);
  EXPECT_TRUE(o.warm_renderers);
  EXPECT_FALSE(ParseOptions({"--warm-renderers", "off"}).warm_renderers);
}

TEST(Options, OptionBeatsEnvironmentAndBadValuesAreNamed) {
  setenv("SUBFDC_MAX_STREAMS", "3", 1);
  EXPECT_EQ(ParseOptions({}).max_streams, 3u);
  EXPECT_EQ(ParseOptions({"--max-streams", "5"}).max_streams, 5u);
  EXPECT_EQ(ParseOptions({"--max-streams=6"}).max_streams, 6u);
  unsetenv("SUBFDC_MAX_STREAMS");
  EXPECT_NE(OptionsMessage({"--port", "70000"}).find("--port"), std::string::npos);
  EXPECT_NE(OptionsMessage({"--port", "80x"}).find("integer"), std::string::npos);
  EXPECT_NE(OptionsMessage({"--shutdown-grace-s", "nan"}).find("finite"), std::string::npos);
  EXPECT_NE(OptionsMessage({"--render", "maybe"}).find("on or off"), std::string::npos);
  EXPECT_NE(OptionsMessage({"--frobnicate", "1"}).find("unknown argument --frobnicate"),
            std::string::npos);
  EXPECT_NE(OptionsMessage({"--port"}).find("--port: missing value"), std::string::npos);
  EXPECT_NE(OptionsMessage({"--max-streams", "8", "--http-threads", "8"}).find("exceed"),
            std::string::npos);
}

// A bad value's message names the option, the value and the rule, on the command line and in
// the environment alike; a switch refuses a value.
TEST(Options, BadValueMessagesNameOptionValueAndRule) {
  EXPECT_EQ(OptionsMessage({"--max-retained-age-s", "0"}),
            "--max-retained-age-s = '0': must lie in [0.1, 1e+09]");
  EXPECT_EQ(OptionsMessage({"--workers=300"}), "--workers = '300': must lie in [1, 256]");
  EXPECT_EQ(OptionsMessage({"--max-streams", "2.5"}), "--max-streams = '2.5': not a valid integer");
  EXPECT_EQ(OptionsMessage({"--read-timeout-s", "soon"}),
            "--read-timeout-s = 'soon': not a valid number");
  EXPECT_EQ(OptionsMessage({"--host", ""}), "--host = '': must not be empty");
  EXPECT_EQ(OptionsMessage({"--protect-reads=yes"}), "--protect-reads takes no value");
  setenv("SUBFDC_PORT", "0", 1);
  EXPECT_EQ(OptionsMessage({}), "SUBFDC_PORT (environment): --port = '0': must lie in [1, 65535]");
  // A bad variable is refused even when the option is given too: the environment is read first.
  EXPECT_EQ(OptionsMessage({"--port", "9000"}), OptionsMessage({}));
  unsetenv("SUBFDC_PORT");
}

// Every default the help prints is ServerOptions{}'s: given back to its option, it leaves the
// options as they are without it.
TEST(Options, HelpPrintsEachDefaultOfServerOptions) {
  const ServerOptions defaults = ParseOptions({});
  std::istringstream help(Usage());
  std::vector<std::string> shown;
  for (std::string line; std::getline(help, line);) {
    const auto at = line.find(" (default ");
    if (line.rfind("  --", 0) != 0 || at == std::string::npos || line.back() != ')') continue;
    const std::string option = line.substr(2, line.find(' ', 2) - 2);
    const std::string value = line.substr(at + 10, line.size() - at - 11);
    EXPECT_EQ(ParseOptions({option, value}), defaults) << line;
    shown.push_back(option);
  }
  // Every option with a value but those whose default is "unset" (token, origins, data folder).
  EXPECT_EQ(shown.size(), 30u);
  EXPECT_NE(std::find(shown.begin(), shown.end(), "--port"), shown.end());
  EXPECT_NE(std::find(shown.begin(), shown.end(), "--max-retained-age-s"), shown.end());
  EXPECT_NE(Usage().find("--port N"), std::string::npos);
  EXPECT_NE(Usage().find("TCP port, in [1, 65535] (default 8080)"), std::string::npos);
}

TEST(Options, CalibrationMemoryDefaultsToTheLibrarysBudget) {
  EXPECT_EQ(ServerOptions{}.calibration_memory_bytes,
            experiment::CalibrationOptions{}.max_kept_residual_bytes);
  EXPECT_EQ(ParseOptions({"--calibration-memory-bytes", "0"}).calibration_memory_bytes, 0u);
  EXPECT_NE(OptionsMessage({"--calibration-memory-bytes", "1099511627777"})
                .find("must lie in [0, 1099511627776]"),
            std::string::npos);
}

TEST(WorkerPool, RefusesBeyondItsQueueAndDropsQueuedTasksOnShutdown) {
  WorkerPool pool(1, 1);
  std::promise<void> release;
  std::shared_future<void> released = release.get_future().share();
  std::atomic<int> ran{0}, dropped{0};
  ASSERT_TRUE(pool.TrySubmit({[&] {
                                released.wait();
                                ++ran;
                              },
                              [&] { ++dropped; }}));
  // Wait until the worker holds the first task; then one may queue, the next is refused.
  for (int i = 0; i < 200 && pool.running() == 0; ++i) std::this_thread::sleep_for(5ms);
  ASSERT_EQ(pool.running(), 1u);
  EXPECT_TRUE(pool.TrySubmit({[&] { ++ran; }, [&] { ++dropped; }}));
  EXPECT_FALSE(pool.TrySubmit({[&] { ++ran; }, [&] { ++dropped; }}));
  EXPECT_EQ(pool.queued(), 1u);
  std::atomic<bool> cancel_called{false};
  std::thread releaser([&] {
    std::this_thread::sleep_for(50ms);
    release.set_value();
  });
  pool.Shutdown(2s, [&] { cancel_called = true; });
  releaser.join();
  EXPECT_EQ(ran, 1);
  EXPECT_EQ(dropped, 1);
  EXPECT_FALSE(cancel_called);  // the running task finished within the grace time
  EXPECT_FALSE(pool.TrySubmit({[] {}, [] {}}));
}

TEST(WorkerPool, ObsoleteQueuedTasksGiveTheirPlaceBackWithoutRunning) {
  WorkerPool pool(1, 1);
  std::promise<void> release;
  std::shared_future<void> released = release.get_future().share();
  std::atomic<int> ran{0};
  std::atomic<bool> cancelled{false};
  ASSERT_TRUE(pool.TrySubmit({[&] { released.wait(); }, {}}));
  for (int i = 0; i < 200 && pool.running() == 0; ++i) std::this_thread::sleep_for(5ms);
  ASSERT_EQ(pool.running(), 1u);
  ASSERT_TRUE(pool.TrySubmit({[&] { ran += 10; }, {}}, [&] { return cancelled.load(); }));
  EXPECT_FALSE(pool.TrySubmit({[&] { ++ran; }, {}}));  // the queue is full
  cancelled = true;  // the waiting job was cancelled: its place is free again
  EXPECT_TRUE(pool.TrySubmit({[&] { ++ran; }, {}}));
  EXPECT_EQ(pool.queued(), 1u);
  release.set_value();
  for (int i = 0; i < 200 && (pool.queued() > 0 || pool.running() > 0); ++i) {
    std::this_thread::sleep_for(5ms);
  }
  pool.Shutdown(2s, [] {});
  EXPECT_EQ(ran, 1);  // the live task ran, the obsolete one never did
}

TEST(WorkerPool, RunsItsTasksAtTheLowerPriorityAskedFor) {
  errno = 0;
  const int here = getpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)));
  ASSERT_EQ(errno, 0);
  for (const int nice : {0, 7}) {
    WorkerPool pool(1, 1, nice);
    std::promise<int> seen;
    ASSERT_TRUE(pool.TrySubmit(
        {[&] { seen.set_value(getpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)))); },
         [] {}}));
    EXPECT_EQ(seen.get_future().get(), std::min(19, here + nice)) << "nice " << nice;
  }
}

TEST(WorkerPool, CancelsRunningTasksAfterTheGraceTime) {
  WorkerPool pool(1, 0);
  std::atomic<bool> cancel{false};
  ASSERT_TRUE(pool.TrySubmit({[&] {
                                while (!cancel) std::this_thread::sleep_for(1ms);
                              },
                              {}}));
  for (int i = 0; i < 200 && pool.running() == 0; ++i) std::this_thread::sleep_for(5ms);
  const auto start = std::chrono::steady_clock::now();
  pool.Shutdown(100ms, [&] { cancel = true; });
  const auto waited = std::chrono::steady_clock::now() - start;
  EXPECT_TRUE(cancel);
  EXPECT_GE(waited, 100ms);
  EXPECT_LT(waited, 2s);
}

TEST(JobStore, KeepsAtMostTheRetainedFinishedJobsOldestFirst) {
  std::vector<std::string> removed;
  JobStore store({2, std::size_t{1} << 30},
                 [&](const Job& job, const std::string&, const std::string& to) {
                   if (to.empty()) removed.push_back(job.id);
                 });
  auto a = store.AddRun(experiment::PaperRunRequest());
  auto b = store.AddRun(experiment::PaperRunRequest());
  auto c = store.AddRun(experiment::PaperRunRequest());
  auto d = store.AddRun(experiment::PaperRunRequest());
  store.Transition(*a, JobState::kRunning);  // active: never evicted
  store.Transition(*b, JobState::kSucceeded);
  store.Transition(*c, JobState::kFailed, "boom");
  EXPECT_TRUE(removed.empty());
  store.Transition(*d, JobState::kCancelled);
  EXPECT_EQ(removed, std::vector<std::string>{b->id});
  EXPECT_NE(store.Find(a->id), nullptr);
  EXPECT_EQ(store.Find(b->id), nullptr);
  EXPECT_FALSE(store.Remove(a->id));  // still running
  EXPECT_TRUE(store.Remove(c->id));
  EXPECT_EQ(store.List("run").front()->id, d->id);  // newest first
  EXPECT_FALSE(store.TransitionFrom(*d, JobState::kQueued, JobState::kRunning));
}

TEST(JobStore, EvictsFinishedJobsBeyondTheRetainedBytes) {
  std::vector<std::string> removed;
  JobStore store({100, 1}, [&](const Job& job, const std::string&, const std::string& to) {
    if (to.empty()) removed.push_back(job.id);
  });
  auto a = store.AddRun(experiment::PaperRunRequest());
  store.Transition(*a, JobState::kSucceeded);
  EXPECT_EQ(removed, std::vector<std::string>{a->id});  // any job is more than 1 byte
}

}  // namespace
}  // namespace subfdc::server
