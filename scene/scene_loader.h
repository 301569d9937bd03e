// Scene files (TOML) to sim::Model. Every key is checked: an unknown key, a wrong type or a
// value out of range is an error with the file, line and column of the offending key.
// Keys and units: docs/scene-format.md.
#pragma once

#include <optional>
#include <string>

#include "render/view.h"
#include "sim/model.h"

namespace flurry::scene {

struct LoadResult {
  std::optional<sim::Model> model;
  render::View view;  // the [render] table, or defaults fitted to the particles
  std::string error;  // "file:line:col: what is wrong and what would be right"
  explicit operator bool() const { return model.has_value(); }
};

struct LoadOptions {
  std::optional<std::uint64_t> seed;  // replaces the scene's seed before anything random is drawn
};

LoadResult loadSceneFile(const std::string& path, const LoadOptions& options = {});
// `name` is used in messages in place of a file name.
LoadResult loadSceneString(const std::string& text, const std::string& name,
                           const LoadOptions& options = {});

}  // namespace flurry::scene
