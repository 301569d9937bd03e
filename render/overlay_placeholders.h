// The placeholders of an [[overlay]]'s text: one table with each name, what it shows (the docs'
// and help's words; docs/scene-format.md lists exactly these, tested) and how its value is read
// from the frame. The scene loader checks templates against its names; the render fills them
// from it, so a placeholder cannot be accepted and then drawn as 0.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "render/text_template.h"

namespace flurry::render {

// What a frame's overlays may show, gathered by the render (cli/overlays.cpp).
struct OverlayValues {
  double time = 0;  // simulated s
  std::int64_t frame = 0;
  std::string_view method;
  double dt = 0;  // s
  std::size_t particles = 0;
  double energy = 0, kinetic = 0;  // J; only filled when a placeholder needsEnergies
  std::string_view scene, title;
};

struct OverlayPlaceholder {
  std::string_view name;
  std::string_view description;
  bool needsEnergies;  // a pass over the state and the springs a frame
  TextValue (*value)(const OverlayValues&);
};

inline TextValue overlayNumber(double v) {
  return TextValue{v, "", false};
}
inline TextValue overlayWord(std::string_view s) {
  return TextValue{0, std::string(s), true};
}

inline constexpr std::array kOverlayPlaceholders = {
    OverlayPlaceholder{"t", "simulated time of the frame, s", false,
                       [](const OverlayValues& v) { return overlayNumber(v.time); }},
    OverlayPlaceholder{"frame", "frame number in the clip", false,
                       [](const OverlayValues& v) { return overlayNumber(double(v.frame)); }},
    OverlayPlaceholder{"method", "the integrator, after `--method`", false,
                       [](const OverlayValues& v) { return overlayWord(v.method); }},
    OverlayPlaceholder{"dt", "the integrator's step, s, after `--dt`", false,
                       [](const OverlayValues& v) { return overlayNumber(v.dt); }},
    OverlayPlaceholder{"particles", "particles alive", false,
                       [](const OverlayValues& v) { return overlayNumber(double(v.particles)); }},
    OverlayPlaceholder{"energy",
                       "total energy (kinetic + gravitational + elastic), J; the energies are "
                       "computed only when an overlay shows one",
                       true, [](const OverlayValues& v) { return overlayNumber(v.energy); }},
    OverlayPlaceholder{"kinetic", "kinetic energy, J", true,
                       [](const OverlayValues& v) { return overlayNumber(v.kinetic); }},
    OverlayPlaceholder{"potential", "`energy` − `kinetic`, J", true,
                       [](const OverlayValues& v) { return overlayNumber(v.energy - v.kinetic); }},
    OverlayPlaceholder{"scene", "the scene file's name without `.toml`", false,
                       [](const OverlayValues& v) { return overlayWord(v.scene); }},
    OverlayPlaceholder{"title", "the `--title` text", false,
                       [](const OverlayValues& v) { return overlayWord(v.title); }},
};

// The names alone, in the table's order: what parseTextTemplate accepts.
inline constexpr std::array<std::string_view, kOverlayPlaceholders.size()>
    kOverlayPlaceholderNames = [] {
      std::array<std::string_view, kOverlayPlaceholders.size()> out{};
      for (std::size_t i = 0; i < out.size(); ++i) out[i] = kOverlayPlaceholders[i].name;
      return out;
    }();

// The table's row for a name parseTextTemplate accepted; null for any other.
inline const OverlayPlaceholder* findOverlayPlaceholder(std::string_view name) {
  for (const OverlayPlaceholder& p : kOverlayPlaceholders)
    if (p.name == name) return &p;
  return nullptr;
}

}  // namespace flurry::render
