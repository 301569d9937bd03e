// The scene and view `flurry render SCENE [--width W --height H]` draws with, its camera made as
// the render makes it (pipeline::planRender and prepareRender: a scene without [render.camera]
// fitted to its whole clip), for tests that draw or measure a scene's frames as the render does.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "pipeline/render_plan.h"

namespace flurry::test {

inline pipeline::RenderPlan renderedPlan(const std::string& scene, int width = 0, int height = 0,
                                         pipeline::RenderOptions o = {}) {
  o.scene = scene;
  o.width = width, o.height = height, o.quiet = true;
  auto planned = pipeline::planRender(o);
  EXPECT_TRUE(planned) << planned.error().text();
  if (!planned) return {};
  const Status prepared = pipeline::prepareRender(o, *planned, {});
  EXPECT_TRUE(prepared) << prepared.error().text();
  return std::move(*planned);
}

}  // namespace flurry::test
