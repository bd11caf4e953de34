#include "server/renderer_pool.h"

#include <algorithm>
#include <cmath>

#include "server/log.h"

namespace subfdc::server {
namespace {

constexpr double kFirstBackoffS = 5.0;
constexpr double kMaxBackoffS = 300.0;

// RenderError's text starts with "render: ", which RenderingUnavailable adds again.
std::string WithoutPrefix(const std::string& what) {
  const std::string prefix = "render: ";
  return what.rfind(prefix, 0) == 0 ? what.substr(prefix.size()) : what;
}

int SecondsUntil(RendererPool::Clock::time_point t) {
  const double s = std::chrono::duration<double>(t - RendererPool::Clock::now()).count();
  return std::max(1, static_cast<int>(std::ceil(s)));
}

}  // namespace

RendererPool::RendererPool(std::size_t max_renderers, bool enabled)
    : max_renderers_(max_renderers), enabled_(enabled) {}

RendererPool::~RendererPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  if (warm_up_.joinable()) warm_up_.join();
}

void RendererPool::StartWarmUp() {
  if (!enabled_ || warm_up_.joinable()) return;
  std::size_t reserved = 0;
  {
    // Every slot is taken at once, so requests during the warm-up wait for a warm renderer
    // instead of each making a cold one.
    std::lock_guard<std::mutex> lock(mutex_);
    reserved = max_renderers_ - created_;
    created_ += reserved;
    warming_ = true;
  }
  warm_up_ = std::thread([this, reserved] {
    const auto start = Clock::now();
    std::size_t left = reserved;
    while (left > 0) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (stopping_) break;
      }
      try {
        auto renderer = std::make_unique<render::Renderer>();
        renderer->WarmUp();
        --left;
        Return(std::move(renderer));
      } catch (const std::exception& e) {
        LogEvent("renderer_warm_up_failed", {{"error", WithoutPrefix(e.what())}});
        break;
      }
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      created_ -= left;
      warming_ = false;
      returned_.notify_all();
    }
    if (left == 0) {
      LogEvent("renderers_warm",
               {{"renderers", reserved},
                {"wall_s", std::chrono::duration<double>(Clock::now() - start).count()}});
    }
  });
}

std::unique_ptr<render::Renderer> RendererPool::Acquire() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    if (!idle_.empty()) {
      auto renderer = std::move(idle_.back());
      idle_.pop_back();
      return renderer;
    }
    const bool backing_off = Clock::now() < next_attempt_;
    if (created_ < max_renderers_ && !backing_off) {
      ++created_;
      break;
    }
    // Without a renderer to wait for, waiting out the back-off would only hold the caller.
    if (created_ == 0) {
      throw RenderingUnavailable(last_failure_ + " (next attempt in " +
                                     std::to_string(SecondsUntil(next_attempt_)) + " s)",
                                 SecondsUntil(next_attempt_));
    }
    if (backing_off && created_ < max_renderers_) {
      returned_.wait_until(lock, next_attempt_);
    } else {
      returned_.wait(lock);
    }
  }
  lock.unlock();
  return Create();
}

std::unique_ptr<render::Renderer> RendererPool::Create() {
  std::string failure;
  try {
    auto renderer = std::make_unique<render::Renderer>();
    std::lock_guard<std::mutex> lock(mutex_);
    if (consecutive_failures_ > 0) {
      LogEvent("renderer_recovered", {{"after_failures", consecutive_failures_}});
    }
    consecutive_failures_ = 0;
    next_attempt_ = {};
    return renderer;
  } catch (const std::exception& e) {
    failure = WithoutPrefix(e.what());
  } catch (...) {
    failure = "unknown error creating a renderer";
  }
  std::unique_lock<std::mutex> lock(mutex_);
  --created_;
  ++consecutive_failures_;
  const double backoff_s =
      std::min(kMaxBackoffS, kFirstBackoffS * std::pow(2.0, consecutive_failures_ - 1));
  next_attempt_ = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                     std::chrono::duration<double>(backoff_s));
  last_failure_ = failure;
  const int failures = consecutive_failures_;
  returned_.notify_all();
  lock.unlock();
  // One line per failed attempt; the back-off bounds how often that can be.
  LogEvent("renderer_unavailable",
           {{"error", failure}, {"consecutive_failures", failures}, {"retry_in_s", backoff_s}});
  throw RenderingUnavailable(failure, static_cast<int>(std::ceil(backoff_s)));
}

void RendererPool::Return(std::unique_ptr<render::Renderer> renderer) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (renderer) {
    idle_.push_back(std::move(renderer));
  } else {
    --created_;
  }
  returned_.notify_one();
}

void RendererPool::With(const std::function<void(render::Renderer&)>& draw) {
  if (!enabled_) throw render::ContextError("rendering is switched off (--render off)");
  std::unique_ptr<render::Renderer> renderer = Acquire();
  try {
    draw(*renderer);
  } catch (const render::ContextError&) {
    renderer.reset();  // its context can no longer be bound: the next caller makes a fresh one
    Return(nullptr);
    throw;
  } catch (...) {
    Return(std::move(renderer));  // bad input or a failed figure leaves the renderer usable
    throw;
  }
  Return(std::move(renderer));
}

const char* RendererPool::State() {
  if (!enabled_) return "off";
  std::lock_guard<std::mutex> lock(mutex_);
  if (consecutive_failures_ > 0) return "unavailable";
  return warming_ ? "warming" : "ready";
}

}  // namespace subfdc::server
