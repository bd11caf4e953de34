#include "server/renderer_pool.h"

#include "render/render_error.h"

namespace subfdc::server {

RendererPool::RendererPool(std::size_t max_renderers, bool enabled)
    : max_renderers_(max_renderers), enabled_(enabled) {}

RendererPool::~RendererPool() = default;

void RendererPool::With(const std::function<void(render::Renderer&)>& draw) {
  if (!enabled_) throw render::ContextError("rendering is switched off (--render off)");
  std::unique_ptr<render::Renderer> renderer;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    returned_.wait(lock, [this] { return !idle_.empty() || created_ < max_renderers_; });
    if (!idle_.empty()) {
      renderer = std::move(idle_.back());
      idle_.pop_back();
    } else {
      ++created_;
    }
  }
  if (!renderer) {
    try {
      renderer = std::make_unique<render::Renderer>();
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      --created_;
      returned_.notify_one();
      throw;
    }
  }
  struct GiveBack {
    RendererPool* pool;
    std::unique_ptr<render::Renderer>* renderer;
    ~GiveBack() {
      std::lock_guard<std::mutex> lock(pool->mutex_);
      pool->idle_.push_back(std::move(*renderer));
      pool->returned_.notify_one();
    }
  } give_back{this, &renderer};
  draw(*renderer);
}

}  // namespace subfdc::server
