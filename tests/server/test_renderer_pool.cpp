#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <thread>

#include "server/renderer_pool.h"

namespace subfdc::server {
namespace {

TEST(RendererPool, WarmUpTellsWarmingThenReadyAndLendsItsRenderers) {
  RendererPool pool(2, true);
  EXPECT_STREQ(pool.State(), "ready");
  pool.StartWarmUp();
  EXPECT_STREQ(pool.State(), "warming");  // set before StartWarmUp returns
  // A request during the warm-up waits for a warm renderer and draws with it.
  render::StudyFigureData study;
  study.series = {{"s", {10, 20, 30}, {2, 3, 5}}};
  std::size_t bytes = 0;
  pool.With([&](render::Renderer& r) { bytes = r.RenderStudyPng(study, {}).size(); });
  EXPECT_GT(bytes, 1000u);
  // Bounded wait for the second renderer (seconds on a loaded machine).
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (std::string(pool.State()) == "warming" && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_STREQ(pool.State(), "ready");
  // Both warm renderers can be lent at once.
  std::thread other([&] {
    pool.With([&](render::Renderer& r) { EXPECT_GT(r.RenderStudyPng(study, {}).size(), 1000u); });
  });
  pool.With([&](render::Renderer& r) { EXPECT_GT(r.RenderStudyPng(study, {}).size(), 1000u); });
  other.join();
}

TEST(RendererPool, NoWarmUpWhenRenderingIsOff) {
  RendererPool pool(2, false);
  pool.StartWarmUp();
  EXPECT_STREQ(pool.State(), "off");
  EXPECT_THROW(pool.With([](render::Renderer&) {}), render::ContextError);
}

TEST(RendererPool, DestroyedDuringItsWarmUp) {
  // The destructor waits for the renderer being warmed and stops there: no crash, no hang.
  RendererPool pool(2, true);
  pool.StartWarmUp();
}

}  // namespace
}  // namespace subfdc::server
