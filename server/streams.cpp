// Block streams: the blocks a run has so far, then the live ones as the worker adds them, then
// one end item. The provider waits on the job's condition variable with a timeout, so a stream
// notices a closed client, a final state and the server stopping within half a second (an open
// stream holds an HTTP thread: docs/design-notes.md#cpp-httplib).

#include <chrono>
#include <thread>

#include "server/app.h"
#include "server/http_util.h"
#include "server/request_params.h"

namespace subfdc::server {

namespace {

constexpr auto kWait = std::chrono::milliseconds(500);
// A run adds its blocks tens of microseconds apart; after its first send, a stream lets them
// gather this long before each next one: a 1000 s run's reply and 471-block stream took 15-17
// sends instead of 240-435 (bench/server_latency.py --duration-s 1000 --sends). The wait is off
// the job's lock, so the worker's notifications find no waiter to wake.
constexpr auto kGather = std::chrono::milliseconds(1);
constexpr auto kKeepAlive = std::chrono::seconds(15);

struct StreamState {
  std::shared_ptr<RunJob> job;
  std::size_t next = 0;  ///< Index of the next block to send.
  bool sent = false;     ///< A block was written: later sends gather blocks first.
  bool sse = false;
  std::chrono::steady_clock::time_point last_write = std::chrono::steady_clock::now();
};

std::string BlockItem(const StreamState& s, const std::string& line, std::size_t index) {
  if (!s.sse) return line + "\n";
  return "id: " + std::to_string(index) + "\nevent: block\ndata: " + line + "\n\n";
}

std::string EndItem(const StreamState& s, const nlohmann::json& end) {
  if (!s.sse) return end.dump() + "\n";
  return "event: end\ndata: " + end.dump() + "\n\n";
}

}  // namespace

void ServeBlockStream(const httplib::Request& req, httplib::Response& res,
                      std::shared_ptr<RunJob> job, App& app) {
  auto state = std::make_shared<StreamState>();
  state->job = std::move(job);
  state->sse = req.get_header_value("Accept").find("text/event-stream") != std::string::npos;
  if (state->sse && req.has_header("Last-Event-ID")) {
    // Not one of our ids: start from the beginning.
    state->next = NextBlockAfterEventId(req.get_header_value("Last-Event-ID")).value_or(0);
  }
  if (app.open_streams.fetch_add(1) >= app.options.max_streams) {
    app.open_streams.fetch_sub(1);
    SendProblem(
        res, 429,
        "too many open streams (max_streams = " + std::to_string(app.options.max_streams) + ")", {},
        kRetryAfterS, req.path);
    return;
  }
  app.metrics.SetOpenStreams(static_cast<double>(app.open_streams.load()));
  res.set_header("Cache-Control", "no-cache");
  res.set_header("X-Accel-Buffering", "no");
  res.set_chunked_content_provider(
      state->sse ? "text/event-stream" : "application/x-ndjson",
      [state, &app](std::size_t, httplib::DataSink& sink) {
        if (!sink.is_writable()) return false;
        RunJob& job = *state->job;
        std::string out;
        bool end = false;
        bool blocks = false;  // whether `out` holds blocks
        {
          std::unique_lock<std::mutex> lock(job.mutex);
          if (state->next >= job.block_lines.size() && !IsFinal(job.state) && !app.stopping) {
            job.changed.wait_for(lock, kWait);
          }
          if (state->sent && state->next < job.block_lines.size() && !IsFinal(job.state) &&
              !app.stopping) {
            lock.unlock();
            std::this_thread::sleep_for(kGather);
            lock.lock();
          }
          for (; state->next < job.block_lines.size(); ++state->next) {
            out += BlockItem(*state, job.block_lines[state->next], state->next);
            blocks = true;
          }
          if (IsFinal(job.state)) {
            out += EndItem(*state, job.StreamEndJson());
            end = true;
          }
        }
        const auto now = std::chrono::steady_clock::now();
        if (out.empty() && state->sse && now - state->last_write > kKeepAlive) {
          out = ": keep-alive\n\n";  // an SSE comment; also finds clients that went away
        }
        if (!out.empty()) {
          if (!sink.write(out.data(), out.size())) return false;
          state->last_write = now;
          state->sent = state->sent || blocks;
        }
        if (end || (app.stopping && !app.pool.running() && !app.pool.queued())) sink.done();
        return true;
      },
      [&app](bool) {
        app.open_streams.fetch_sub(1);
        app.metrics.SetOpenStreams(static_cast<double>(app.open_streams.load()));
      });
}

}  // namespace subfdc::server
