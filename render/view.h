// How a scene is shown: image size, frame rate, camera, background, blending. Plain data, no GL,
// so the scene loader can fill it without a context.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "base/error.h"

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

// What the particles collide with, drawn under them in place of the plain background
// (shaders/scenery.frag): plain geometry the scene loader copies from its colliders.
struct Scenery {
  static constexpr std::size_t kMaxPlanes = 4, kMaxBalls = 8;  // drawn; more are not
  struct Plane {
    Eigen::Vector3f point{0, 0, 0}, normal{0, 1, 0};  // normal: unit, towards the free side
    bool operator==(const Plane&) const = default;
  };
  struct Ball {
    Eigen::Vector3f center{0, 0, 0};
    float radius = 1;
    bool operator==(const Ball&) const = default;
  };
  std::vector<Plane> planes;
  std::vector<Ball> balls;
  Eigen::Vector3f planeColor{0.30f, 0.31f, 0.34f}, gridColor{0.42f, 0.43f, 0.47f};
  Eigen::Vector3f ballColor{0.55f, 0.52f, 0.48f};
  float gridSpacing = 1;  // m; 0: no grid
  float fade = 40;        // m from the camera: a plane has faded into the background by here
  // > 0 (m): fog on the ground. It fades the planes (in place of `fade`) and the points lying
  // on them (within 1 mm: settled) into the background with distance d from the camera, as
  // 1 - (1 - d / fog)^2, gone at `fog`. Of the curves that reach the background at a finite
  // distance with no kink, this one spreads a level ground's fade over the most rows: a row r
  // below the horizon sees d = h f / r (eye height h, focal length f px), so the fade's step per
  // row is s'(u) u^2 fog / (h f), u = d / fog, at most 8/27 fog / (h f) here and 0.63 fog / (h f)
  // for `fade`'s smoothstep, whose fade is packed into the rows just under the horizon. (An
  // exponential fog never reaches the background: a carpet of settled points ending at any
  // distance would show its edge.) Points in the air keep their alpha: snow's distant falling
  // flakes, fogged too, became a faint crowd at the encoder's threshold, and draft kept 81% of
  // the final clip's visible flakes (tests/pipeline/draft_flakes_test.cpp asks 90%).
  float fog = 0;
  bool empty() const { return planes.empty() && balls.empty(); }
  bool operator==(const Scenery&) const = default;
};

// A line (or lines) of text drawn over the frame (render/text.h): the text is a template whose
// placeholders the render fills each frame (render/text_template.h, the placeholders'
// table render/overlay_placeholders.h).
struct Overlay {
  enum class Anchor {
    TopLeft,
    Top,
    TopRight,
    Left,
    Center,
    Right,
    BottomLeft,
    Bottom,
    BottomRight
  };
  std::string text;
  Anchor anchor = Anchor::TopLeft;
  bool atGiven = false;
  Eigen::Vector2f at{0, 0};  // px from the top-left at 720 rows, scaled with the height
  float size = 24;           // px at 720 rows, scaled with the height
  Eigen::Vector4f color{1, 1, 1, 1};
  bool box = false;  // a backing box behind the text
  Eigen::Vector4f boxColor{0, 0, 0, 0.55f};
};

// A chart of a series of the simulation against time, over the frame (render/plot.h).
struct Plot {
  // A plot's box may be at most this many px (at 720 rows) each way, and `at` this far from the
  // top-left corner, whatever the frame: the scene loader's bound, before the frame is known
  // (render::checkPlotFits checks against the frame).
  static constexpr double kMaxExtent = 16384;
  static constexpr std::array<std::string_view, 5> kSeries = {"energy", "kinetic", "potential",
                                                              "strain", "distance"};
  std::string series = "energy";
  // "distance": the largest distance of a particle from itself in a reference run of the same
  // scene and seed under this method (a sim::Method's name) and step (s; 0: a tenth of the run's).
  std::string referenceMethod;
  double referenceDt = 0;
  std::string title;  // drawn above the chart; empty: the series' name and unit
  Overlay::Anchor anchor = Overlay::Anchor::TopRight;
  bool atGiven = false;
  Eigen::Vector2f at{0, 0};        // px from the top-left at 720 rows
  Eigen::Vector2f size{480, 300};  // px at 720 rows, the whole box
  // Where the scene gave `size` and `at` (its [[plot]] table where it left them out): the frame
  // is known only when the plot is laid out (--width and --height come later), and checked then.
  SourceLocation sizeAt, atAt;
  Eigen::Vector4f color{1.0f, 0.75f, 0.25f, 1};
  Eigen::Vector4f axisColor{0.9f, 0.9f, 0.9f, 1};
  // Nearly opaque: at 0.55 over a light background the panel was mid grey, and no ink but a
  // near-white reached 4.5:1 on it (issue 30); at 0.85 it is at most 0.15 of the background.
  Eigen::Vector4f boxColor{0, 0, 0, 0.85f};
};

// Glow on bright pixels (render/renderer_bloom.cpp): each channel's part above `threshold` is
// box-averaged into a quarter-size image, blurred by a Gaussian of `radius`, and `strength` times
// it is added to the frame. Every stage's weights sum to 1 (the box, the Gaussian, the bilinear
// upsampling), so the light added is strength x the bright part, sum over pixels and channels
// of max(c - threshold, 0), less what the blur carries off the frame's edge.
struct Bloom {
  float strength = 0;      // 0: off
  float radius = 8;        // px at 720 rows (scaled with the height): the Gaussian's sigma
  float threshold = 0.5f;  // of a channel's 0-1 range
  bool on() const { return strength > 0; }
};

struct View {
  int width = 1280, height = 720;
  double fps = 30;
  bool msaa = true;  // 4x multisampling
  Blend blend = Blend::Alpha;
  float lineWidth = 1.5f;                                             // px
  Eigen::Vector3f backgroundTop{0, 0, 0}, backgroundBottom{0, 0, 0};  // equal: flat colour
  // No backdrop (`flurry render --transparent`): cleared to alpha 0, no gradient, no scenery, no
  // settled layer; frames come back with straight alpha (Renderer::render).
  bool transparent = false;
  // With [render.camera], the scene's; without, unset (a default Camera) until the render fits it
  // to the whole clip (pipeline::prepareRender, pipeline/framing.h).
  Camera camera;
  // > 0: settled particles that keep their look (or fade linearly) through an epoch of this many
  // seconds of simulated time are drawn once an epoch into a cached layer (render/settled_layer.h).
  double settledLayer = 0;
  Bloom bloom;               // off by default
  bool cameraGiven = false;  // false: fitted to the clip by the render
  Scenery scenery;
  std::vector<Overlay> overlays;
  std::vector<Plot> plots;
  std::string font;  // a TrueType file; empty: DejaVu Sans from fonts-dejavu-core (render/text.h)
};

// The frames of a clip of `duration` seconds at `fps`: at least one.
inline std::int64_t clipFrameCount(double duration, double fps) {
  return std::max<std::int64_t>(1, std::llround(duration * fps));
}

// The frame shown at `t` seconds into the clip: the nearest, round(t * fps) (`flurry render
// --at`, a regression case's `times`).
inline std::int64_t frameAtTime(double t, double fps) {
  return std::int64_t(std::llround(t * fps));
}

}  // namespace flurry::render
