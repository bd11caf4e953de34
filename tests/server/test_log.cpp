// The structured log: lines logged from many threads at once arrive whole, each once, in the
// order each thread logged them.

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "server/log.h"

namespace subfdc::server {
namespace {

TEST(LogEvent, LinesFromManyThreadsArriveWholeOnceAndInOrder) {
  constexpr int kThreads = 8, kLines = 2000;
  // stderr into a pipe read slowly, so writes block and lines pile up behind the one writing.
  int pipe_fds[2];
  ASSERT_EQ(pipe(pipe_fds), 0);
  const int saved = dup(STDERR_FILENO);
  ASSERT_GE(dup2(pipe_fds[1], STDERR_FILENO), 0);
  close(pipe_fds[1]);
  std::string text;
  std::thread reader([&] {
    char chunk[16384];
    for (ssize_t n; (n = read(pipe_fds[0], chunk, sizeof chunk)) > 0;) {
      text.append(chunk, static_cast<std::size_t>(n));
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  });
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([t] {
      // A long field, so that a line cut or interleaved with another one would show.
      const std::string padding(300, static_cast<char>('a' + t));
      for (int i = 0; i < kLines; ++i)
        LogEvent("test", {{"thread", t}, {"i", i}, {"pad", padding}});
    });
  }
  for (auto& thread : threads) thread.join();
  dup2(saved, STDERR_FILENO);  // closes the pipe's last write end: the reader sees its end
  close(saved);
  reader.join();
  close(pipe_fds[0]);

  std::istringstream in(text);
  std::map<int, int> next;  // per thread, the index expected next
  std::string line;
  int lines = 0;
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line);  // throws on a broken line
    const int t = j.at("thread");
    ASSERT_EQ(j.at("i").get<int>(), next[t]) << "thread " << t;
    ASSERT_EQ(j.at("pad").get<std::string>(), std::string(300, static_cast<char>('a' + t)));
    ++next[t];
    ++lines;
  }
  EXPECT_EQ(lines, kThreads * kLines);
  for (int t = 0; t < kThreads; ++t) EXPECT_EQ(next[t], kLines);
}

}  // namespace
}  // namespace subfdc::server
