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
// of its start (startCamera): the render's preparation pass (pipeline/framing.h) and a bake's box.
render::Camera clipCamera(const sim::Model& model, const sim::Box& all, float aspect);

// `name` is used in messages in place of a file name.
LoadResult loadSceneString(const std::string& text, const std::string& name,
                           const LoadOptions& options = {});

}  // namespace flurry::scene
