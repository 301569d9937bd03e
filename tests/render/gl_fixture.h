// One GL context for the whole pixel-test executable. Without one every test fails (never
// skips) and says why: CI always has OSMesa, so a missing context is a real failure.
#pragma once

#include <gtest/gtest.h>

#include <memory>

#include "render/context.h"
#include "render/renderer.h"

namespace flurry::render::test {

inline GlContext* sharedContext(std::string* why = nullptr) {
  static ContextResult result = createContext(Backend::Auto);
  if (why) *why = result ? std::string() : result.error().message;
  return result ? result->get() : nullptr;
}

#define FLURRY_REQUIRE_GL()                                                      \
  do {                                                                           \
    std::string why;                                                             \
    if (!::flurry::render::test::sharedContext(&why))                            \
      FAIL() << "no GL context, so this pixel test cannot run: " << why          \
             << " (install libosmesa6 or libegl-mesa0; ./flurry installs both)"; \
  } while (0)

// The list drawn by a fresh renderer, with the settled layer given (key < 0: none).
inline media::Image renderList(const sim::DrawList& list, const SettledLayer& layer,
                               const View& view, double t = 0) {
  auto renderer = Renderer::create(*sharedContext(), view.width, view.height, view.msaa);
  EXPECT_TRUE(renderer) << renderer.error().text();
  media::Image image;
  if (renderer) (*renderer)->render(list, layer, view, t, image);
  return image;
}

inline media::Image renderList(const sim::DrawList& list, const View& view, double t = 0) {
  auto renderer = Renderer::create(*sharedContext(), view.width, view.height, view.msaa);
  EXPECT_TRUE(renderer) << renderer.error().text();
  media::Image image;
  if (renderer) (*renderer)->render(list, view, t, image);
  return image;
}

}  // namespace flurry::render::test
