#pragma once
// Offscreen renderers shared by the HTTP threads that serve plots. A render::Renderer owns one
// GL context and must not be used by two threads at once; the pool lends each to one caller at a
// time and creates at most `max_renderers` (~31 ms each, render/README.md).
//
// When creating a renderer fails (no GL context, a context without what render/ needs, no font),
// the failure is logged once and the pool waits before it tries again: 5 s after the first
// failure, doubling with each further one up to 5 min, back to 5 s after a success. Meanwhile
// plot requests fail at once with RenderingUnavailable (the reason and the seconds until the next
// attempt), so a client polling a plot neither spams the log nor pays for a context each time.
//
// StartWarmUp creates every renderer in a thread of its own at start-up and draws each figure
// once with it (render::Renderer::WarmUp), off the request path: a renderer's first figure costs
// ~250-370 ms (driver load, llvmpipe compiling its shaders), later ones tens of ms. A plot
// request that comes meanwhile waits for the first warm renderer. A failed warm-up is logged as
// renderer_warm_up_failed and leaves the pool as if nothing had been tried: the first plot
// request makes its own attempt, with the back-off above.

#include <chrono>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "render/render_error.h"
#include "render/renderer.h"

namespace subfdc::server {

/// No renderer can be had now: creating one failed, and the next attempt is due in
/// retry_after_s (>= 1) seconds.
class RenderingUnavailable : public render::ContextError {
 public:
  RenderingUnavailable(const std::string& reason, int retry_after_s)
      : render::ContextError(reason), retry_after_s_(retry_after_s) {}
  int retry_after_s() const { return retry_after_s_; }

 private:
  int retry_after_s_;
};

class RendererPool {
 public:
  using Clock = std::chrono::steady_clock;

  /// `enabled` false: every With throws render::ContextError (rendering switched off).
  RendererPool(std::size_t max_renderers, bool enabled);
  ~RendererPool();

  /// Runs `draw` with a renderer of its own. Throws RenderingUnavailable when no renderer can be
  /// created (now, or within the back-off after a failed attempt), render::ContextError when
  /// rendering is off, and whatever `draw` throws. A renderer whose context fails during `draw`
  /// (ContextError) is discarded; after any other error it goes back to the pool.
  void With(const std::function<void(render::Renderer&)>& draw);

  /// "off" (rendering switched off), "unavailable" (the last creation failed), "warming" (the
  /// start-up warm-up has not finished: a plot request now waits for it), or "ready".
  const char* State();

  /// Starts the warm-up thread (nothing when rendering is off or it has started already). The
  /// destructor waits for it after the renderer being warmed (at most one figure set).
  void StartWarmUp();

 private:
  std::unique_ptr<render::Renderer> Acquire();
  std::unique_ptr<render::Renderer> Create();
  /// Puts `renderer` back in the pool, or (null) forgets the one that was lent.
  void Return(std::unique_ptr<render::Renderer> renderer);

  std::mutex mutex_;
  std::condition_variable returned_;
  std::vector<std::unique_ptr<render::Renderer>> idle_;
  std::size_t created_ = 0;
  std::size_t max_renderers_;
  bool enabled_;
  // Back-off after failed creations: no attempt before next_attempt_.
  int consecutive_failures_ = 0;
  Clock::time_point next_attempt_{};
  std::string last_failure_;
  std::thread warm_up_;
  bool stopping_ = false;  // the destructor asks the warm-up to stop
  bool warming_ = false;   // the warm-up thread runs
};

}  // namespace subfdc::server
