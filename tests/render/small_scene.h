// The small view and points the render tests draw (with GL or without).
#pragma once

#include <cstdint>

#include "render/view.h"
#include "sim/draw_list.h"

namespace flurry::render::test {

// 64 x 48 px, no MSAA (exact coverage: a pixel is in or out), the camera 5 m up the z axis.
inline View smallView(Camera::Kind kind) {
  View v;
  v.width = 64;
  v.height = 48;
  v.msaa = false;
  v.camera.kind = kind;
  v.camera.position = {0, 0, 5};
  v.camera.lookAt = {0, 0, 0};
  v.camera.fovDegrees = 60;
  v.camera.rect = {-2, 2, -1.5, 1.5};
  return v;
}

inline sim::PointVertex point(float x, float y, float z, float size, std::uint8_t r = 255,
                              std::uint8_t g = 255, std::uint8_t b = 255, std::uint8_t a = 255) {
  return {x, y, z, size, r, g, b, a};
}

}  // namespace flurry::render::test
