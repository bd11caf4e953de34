#pragma once
// Offscreen renderers shared by the HTTP threads that serve plots. A render::Renderer owns one
// GL context and must not be used by two threads at once; the pool lends each to one caller at a
// time and creates at most `max_renderers` (~31 ms each, render/README.md).

#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <vector>

#include "render/renderer.h"

namespace subfdc::server {

class RendererPool {
 public:
  /// `enabled` false: every With throws render::ContextError (rendering switched off).
  RendererPool(std::size_t max_renderers, bool enabled);
  ~RendererPool();

  /// Runs `draw` with a renderer of its own. Throws render::ContextError when no GL context can
  /// be made (the caller answers 503) and whatever `draw` throws.
  void With(const std::function<void(render::Renderer&)>& draw);

 private:
  std::mutex mutex_;
  std::condition_variable returned_;
  std::vector<std::unique_ptr<render::Renderer>> idle_;
  std::size_t created_ = 0;
  std::size_t max_renderers_;
  bool enabled_;
};

}  // namespace subfdc::server
