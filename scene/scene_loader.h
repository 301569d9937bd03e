// Scene files (TOML) to sim::Model. Every key is checked: an unknown key, a wrong type or a
// value out of range is an error with the file, line and column of the offending key.
// Keys and units: docs/scene-format.md.
#pragma once

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "base/error.h"
#include "render/view.h"
#include "sim/clip_bounds.h"
#include "sim/model.h"

namespace flurry::scene {

// A scene file read: the model, the [render] settings, and where its keys were given, so that an
// error found after loading (a GL size limit, no method fitting a tolerance) names the line.
struct Scene {
  sim::Model model;
  render::View view;  // the [render] table, or defaults fitted to the particles
  std::map<std::string, SourceLocation, std::less<>> keys;  // "dt", "render.width", ...
  std::string file;
  // The place of a top-level or [render] key ("method", "render.width"), or the file alone when
  // the scene left it to its default.
  SourceLocation at(std::string_view key) const {
    auto found = keys.find(key);
    return found != keys.end() ? found->second : SourceLocation{file};
  }
};

// The scene, or an error "file:line:col: what is wrong and what would be right" (BadInput).
using LoadResult = Result<Scene>;

struct LoadOptions {
  std::optional<std::uint64_t> seed;  // replaces the scene's seed before anything random is drawn
};

LoadResult loadSceneFile(const std::string& path, const LoadOptions& options = {});

// The camera the loader gives a scene without [render.camera], for the box [lo, hi] that must
// stay in view: orthographic in 2D (a 20% margin each side), a perspective view from +z in 3D.
render::Camera fitCamera(const sim::Vec3& lo, const sim::Vec3& hi, int dimension, float aspect);

// The fit to the starting positions and the emitters' boxes: the defaults of a partial
// [render.camera], and the camera of a clip that draws nothing.
render::Camera startCamera(const sim::Model& model, float aspect);

// The camera of a clip whose drawn points all lie in `all` (fitCamera), or, when it drew nothing,
// of its start (startCamera): the render's preparation pass, a bake's box and frameWholeClip.
render::Camera clipCamera(const sim::Model& model, const sim::Box& all, float aspect);

// For a view without [render.camera]: simulates the clip once (prewarm to prewarm + duration,
// at the view's fps) and fits view.camera to every point drawn in it (sim/clip_bounds.h), for
// the view's size. Returns the per-frame boxes (empty for a view with a camera), for a check
// of the fit. `stop` (polled each frame) ends the pre-pass early: no fit, no boxes. (The render
// itself frames the clip in its preparation pass, pipeline/clip_preparation.h.)
std::vector<sim::Box> frameWholeClip(const sim::Model& model, double duration, render::View& view,
                                     const std::function<bool()>& stop = {});
// `name` is used in messages in place of a file name.
LoadResult loadSceneString(const std::string& text, const std::string& name,
                           const LoadOptions& options = {});

}  // namespace flurry::scene
