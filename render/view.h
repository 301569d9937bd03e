// How a scene is shown: image size, frame rate, camera, background, blending. Plain data, no GL,
// so the scene loader can fill it without a context.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>

namespace flurry::render {

struct Camera {
  enum class Kind { Perspective, Orthographic };
  Kind kind = Kind::Perspective;
  Eigen::Vector3f position{0, 1, 5};
  Eigen::Vector3f lookAt{0, 0, 0};
  Eigen::Vector3f up{0, 1, 0};
  float fovDegrees = 45;  // vertical field of view (perspective)
  // World rectangle shown (orthographic): left, right, bottom, top, in world units along the
  // camera's right and up axes from the world origin (world x and y for a camera looking down
  // -z). The horizontal extent is widened or the vertical one heightened to keep the image's
  // aspect ratio, centred.
  Eigen::Vector4f rect{-1, 1, -1, 1};
  float nearPlane = 0.01f, farPlane = 1000.0f;
  float orbitDegreesPerSecond = 0;  // animated orbit of position about lookAt, around up
};

enum class Blend { Alpha, Additive };

struct View {
  int width = 1280, height = 720;
  double fps = 30;
  bool msaa = true;  // 4x multisampling
  Blend blend = Blend::Alpha;
  float lineWidth = 1.5f;                                             // px
  Eigen::Vector3f backgroundTop{0, 0, 0}, backgroundBottom{0, 0, 0};  // equal: flat colour
  Camera camera;
  // > 0: settled particles that keep their look (or fade linearly) through an epoch of this many
  // seconds of simulated time are drawn once an epoch into a cached layer (render/settled_layer.h).
  double settledLayer = 0;
  bool cameraGiven = false;  // false: fitted (the loader: initial particles; render: the clip)
};

// The frames of a clip of `duration` seconds at `fps`: at least one.
inline std::int64_t clipFrameCount(double duration, double fps) {
  return std::max<std::int64_t>(1, std::llround(duration * fps));
}

}  // namespace flurry::render
