// The [render] table: image size, frame rate, camera, background, and the look of particles and
// springs. Keys and defaults: docs/scene-format.md.
#include "scene/scene_view.h"

#include <algorithm>
#include <cmath>

#include "render/overlay_placeholders.h"
#include "render/text_template.h"
#include "scene/scene_loader.h"
#include "sim/method.h"
#include "sim/simulation.h"

namespace flurry::scene::detail {
namespace {

Eigen::Vector3f rgb(const Eigen::Vector4d& c) {
  return c.head<3>().cast<float>();
}

template <typename F>
void subTable(TableReader& parent, std::string_view name, F&& visit) {
  const toml::node* n = parent.node(name);
  if (!n) return;
  if (!n->is_table()) fail(*n, parent.where(quoted(name) + " must be a table"));
  TableReader r(*n->as_table(), std::string("[render.").append(name).append("]"), parent.log(),
                parent.prefix() + std::string(name) + ".");
  visit(r);
  r.finish();
}

}  // namespace
}  // namespace flurry::scene::detail

namespace flurry::scene {

render::Camera startCamera(const sim::Model& m, float aspect) {
  std::vector<Vec3> points = m.positions;
  for (const sim::Emitter& e : m.emitters) {
    points.push_back(e.boxMin);
    points.push_back(e.boxMax);
  }
  Vec3 lo = points[0], hi = points[0];
  for (const Vec3& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return fitCamera(lo, hi, m.dimension, aspect);
}

}  // namespace flurry::scene

namespace flurry::scene::detail {
namespace {

// The colliders as geometry to draw ([render.planes], [render.spheres]: shown by default).
void readScenery(TableReader& r, const sim::Model& m, render::Scenery& out) {
  bool planes = true, balls = true;
  subTable(r, "planes", [&](TableReader& p) {
    planes = p.boolean("show", true);
    out.planeColor = rgb(color(p, "color", {0.30, 0.31, 0.34, 1}));
    out.gridColor = rgb(color(p, "grid_color", {0.42, 0.43, 0.47, 1}));
    out.gridSpacing = float(p.number("grid", out.gridSpacing, 0, kInf, false, "m"));
    out.fade = float(p.number("fade", out.fade, 0, kInf, true, "m"));
    out.fog = float(p.number("fog", 0.0, 0, kInf, false, "m"));
    if (out.fog > 0 && p.node("fade"))
      fail(*p.node("fade"), p.where("'fade' and 'fog' both fade the planes: give one"));
  });
  subTable(r, "spheres", [&](TableReader& b) {
    balls = b.boolean("show", true);
    out.ballColor = rgb(color(b, "color", {0.55, 0.52, 0.48, 1}));
  });
  for (const sim::ColliderSpec& spec : m.colliders) {
    if (const auto* p = std::get_if<sim::PlaneCollider>(&spec); p && planes)
      out.planes.push_back({p->point.cast<float>(), p->normal.normalized().cast<float>()});
    if (const auto* b = std::get_if<sim::SphereCollider>(&spec); b && balls)
      out.balls.push_back({b->center.cast<float>(), float(b->radius)});
  }
}

// Reads a string key (or the fallback when it is absent; std::nullopt: required).
std::string text(TableReader& r, std::string_view key, std::optional<std::string> fallback) {
  const toml::node* n = r.node(key);
  if (!n) {
    if (fallback) return *fallback;
    r.missing(key, "(a string)");
  }
  if (!n->is_string()) fail(*n, r.where(quoted(key) + " must be a string"));
  return *n->value<std::string>();
}

// `anchor` and `at` of an [[overlay]] or a [[plot]]: where it sits in the frame.
void readPlace(TableReader& r, const char* fallback, render::Overlay::Anchor& anchor, bool& atGiven,
               Eigen::Vector2f& at) {
  static const std::vector<std::string> anchors = {"top_left",    "top",    "top_right",
                                                   "left",        "center", "right",
                                                   "bottom_left", "bottom", "bottom_right"};
  const std::string name = r.choice("anchor", fallback, anchors);
  anchor =
      render::Overlay::Anchor(std::find(anchors.begin(), anchors.end(), name) - anchors.begin());
  if (!r.has("at")) return;
  const Vec3 p = r.vector("at", std::nullopt, 2, "px");
  atGiven = true;
  at = Eigen::Vector2f(float(p.x()), float(p.y()));
}

// [[plot]]: a chart of a series against time over every frame.
// series = "distance": the reference run's method and step. Its particles are the run's, one
// for one, so a scene with emitters (whose particles are born at step times) has none.
void readReference(TableReader& r, const sim::Model& m, render::Plot& p) {
  if (p.series != "distance") {
    for (const char* key : {"reference_method", "reference_dt"})
      if (r.has(key))
        fail(*r.node(key),
             r.where(std::string("'") + key + "' only applies with series = \"distance\""));
    return;
  }
  if (!m.emitters.empty())
    fail(*r.node("series"), r.where("series = \"distance\" compares each particle with itself in "
                                    "a reference run: not for a scene with emitters"));
  std::vector<std::string> methods;
  for (sim::Method meth : sim::kAllMethods) methods.emplace_back(sim::methodName(meth));
  p.referenceMethod = r.choice("reference_method", "rk4", methods);
  p.referenceDt = r.number("reference_dt", 0.0, 0, kInf, true, "s");
  if (r.has("reference_dt")) {
    const Status ok = sim::checkStepCount("duration", m.duration + m.prewarm, p.referenceDt);
    if (!ok) fail(*r.node("reference_dt"), r.where(ok.error().message));
  }
}

// Where `key` was given, or the table's place when it was not.
SourceLocation placeOf(TableReader& r, std::string_view key) {
  const toml::source_region& at = r.has(key) ? r.node(key)->source() : r.table().source();
  return {at.path ? *at.path : std::string(), int(at.begin.line), int(at.begin.column)};
}

render::Plot readPlot(TableReader& r, const sim::Model& m) {
  render::Plot p;
  const std::vector<std::string> series(render::Plot::kSeries.begin(), render::Plot::kSeries.end());
  p.series = r.choice("series", std::nullopt, series);
  readReference(r, m, p);
  p.title = text(r, "title", "");
  readPlace(r, "top_right", p.anchor, p.atGiven, p.at);
  // The frame is checked against when the plot is laid out (render::checkPlotFits); here, a
  // bound for any frame, so that no later arithmetic sees 1e9 px.
  const double most = render::Plot::kMaxExtent;
  if (p.atGiven && !(p.at.x() >= 0 && p.at.y() >= 0 && p.at.x() <= most && p.at.y() <= most))
    fail(*r.node("at"), r.where("'at' must be [x, y] px from the frame's top-left corner, each "
                                "from 0 to " +
                                format(most)));
  const Vec3 size = r.vector("size", Vec3(p.size.x(), p.size.y(), 0), 2, "px");
  if (!(size.x() >= 40 && size.y() >= 40 && size.x() <= most && size.y() <= most))
    fail(*r.node("size"),
         r.where("'size' must be [width, height] of 40 to " + format(most) + " px each"));
  p.size = Eigen::Vector2f(float(size.x()), float(size.y()));
  p.sizeAt = placeOf(r, "size");
  p.atAt = placeOf(r, "at");
  p.color = color(r, "color", p.color.cast<double>()).cast<float>();
  return p;
}

// [[overlay]]: text drawn over every frame, its placeholders checked here.
render::Overlay readOverlay(TableReader& r) {
  render::Overlay o;
  o.text = text(r, "text", std::nullopt);
  std::string why;
  std::size_t at = 0;
  if (!render::parseTextTemplate(o.text, render::kOverlayPlaceholderNames, why, at))
    fail(*r.node("text"),
         r.where("'text': " + why + " (at character " + std::to_string(at + 1) + ")"));
  readPlace(r, "top_left", o.anchor, o.atGiven, o.at);
  o.size = float(r.number("size", 24, 0, 1000, true, "px"));
  o.color = color(r, "color", {1, 1, 1, 1}).cast<float>();
  o.box = r.boolean("box", false);
  o.boxColor = color(r, "box_color", {0, 0, 0, 0.55}).cast<float>();
  return o;
}

}  // namespace

}  // namespace flurry::scene::detail

namespace flurry::scene {

render::Camera clipCamera(const sim::Model& model, const sim::Box& all, float aspect) {
  if (all.empty()) return startCamera(model, aspect);  // nothing drawn: the scenery at the start
  return fitCamera(all.lo, all.hi, model.dimension, aspect);
}

render::Camera fitCamera(const sim::Vec3& lo, const sim::Vec3& hi, int dimension, float aspect) {
  const sim::Vec3 centre = 0.5 * (lo + hi);
  const double extent = std::max(1.0, (hi - lo).maxCoeff());
  render::Camera c;
  if (dimension == 2) {
    c.kind = render::Camera::Kind::Orthographic;
    const double half = 0.6 * extent;
    c.rect = Eigen::Vector4f(float(centre.x() - half), float(centre.x() + half),
                             float(centre.y() - half), float(centre.y() + half));
    c.position = Eigen::Vector3f(float(centre.x()), float(centre.y()), 10);
    c.lookAt = Eigen::Vector3f(float(centre.x()), float(centre.y()), 0);
  } else {
    const double radius = 0.5 * (hi - lo).norm() + 0.5;
    const double distance = 1.2 * radius / std::tan(0.5 * 45 * M_PI / 180) / std::min(1.0f, aspect);
    c.lookAt = centre.cast<float>();
    c.position = (centre + sim::Vec3(0, 0, distance + radius)).cast<float>();
    c.farPlane = float(10 * (distance + 2 * radius));
  }
  return c;
}

}  // namespace flurry::scene

namespace flurry::scene::detail {

// [render.surface] and the light that shades it (and springs coloured by normal).
static void readSurface(TableReader& r, sim::Look& look) {
  subTable(r, "surface", [&](TableReader& s) {
    look.showSurface = s.boolean("show", true);
    look.surfaceColor = color(s, "color", look.surfaceColor);
  });
  look.light = r.vector("light", look.light, 3, "direction");
  if (look.light.norm() == 0) fail(*r.node("light"), r.where("'light' must not be zero"));
  look.ambient = r.number("ambient", look.ambient, 0, 1, false, "");
}

render::View readView(TableReader& top, sim::Model& m) {
  render::View v;
  const toml::node* node = top.node("render");
  if (node && !node->is_table()) fail(*node, "'render' must be a table, written [render]");
  const toml::table empty;
  TableReader r(node ? *node->as_table() : empty, "[render]", top.log(), "render.");
  v.width = int(r.integer("width", 1280, 1, 16384));
  v.height = int(r.integer("height", 720, 1, 16384));
  v.fps = r.number("fps", 30.0, 0, 1000, true, "frames/s");
  v.msaa = r.boolean("msaa", true);
  v.settledLayer = r.number("settled_layer", 0.0, 0, 1e6, false, "s");
  v.blend = r.choice("blend", "alpha", {"alpha", "additive"}) == "additive"
                ? render::Blend::Additive
                : render::Blend::Alpha;
  const Eigen::Vector4d black(0, 0, 0, 1);
  const Eigen::Vector4d flat = color(r, "background", black);
  v.backgroundTop = rgb(color(r, "background_top", flat));
  v.backgroundBottom = rgb(color(r, "background_bottom", flat));

  // Without [render.camera] the camera stays unset here: the render fits it to the whole clip
  // (pipeline::prepareRender). A partial [render.camera] takes its defaults from the starting
  // positions' fit.
  subTable(r, "camera", [&](TableReader& c) {
    v.cameraGiven = true;
    v.camera = startCamera(m, float(v.width) / float(v.height));
    render::Camera& cam = v.camera;
    const std::string kind = c.choice("type", m.dimension == 2 ? "orthographic" : "perspective",
                                      {"perspective", "orthographic"});
    cam.kind = kind == "orthographic" ? render::Camera::Kind::Orthographic
                                      : render::Camera::Kind::Perspective;
    cam.position = c.vector("position", cam.position.cast<double>(), 3, "m").cast<float>();
    cam.lookAt = c.vector("look_at", cam.lookAt.cast<double>(), 3, "m").cast<float>();
    cam.up = c.vector("up", Vec3(0, 1, 0), 3, "direction").cast<float>();
    cam.fovDegrees = float(c.number("fov", 45, 0, 180, true, "degrees"));
    cam.nearPlane = float(c.number("near", cam.nearPlane, 0, kInf, true, "m"));
    cam.farPlane = float(c.number("far", std::max(double(cam.farPlane), 2.0 * cam.nearPlane),
                                  cam.nearPlane, kInf, true, "m"));
    cam.orbitDegreesPerSecond = float(c.number("orbit", 0, -kInf, kInf, false, "degrees/s"));
    if (const toml::node* rect = c.node("rect")) {
      const toml::array* a = rect->as_array();
      const std::string expect =
          "'rect' must be [left, right, bottom, top] in m, left < right, bottom < top";
      if (!a || a->size() != 4) fail(*rect, c.where(expect));
      for (int k = 0; k < 4; ++k) {
        std::optional<double> value = a->get(std::size_t(k))->value<double>();
        if (!value) fail(*rect, c.where(expect));
        cam.rect[k] = float(*value);
      }
      if (!(cam.rect[0] < cam.rect[1] && cam.rect[2] < cam.rect[3])) fail(*rect, c.where(expect));
    }
    if ((cam.lookAt - cam.position).norm() == 0)
      fail(c.table().source(), c.where("the camera's position and look_at must differ"));
  });
  subTable(r, "points", [&](TableReader& p) {
    m.look.showParticles = p.boolean("show", true);
    m.look.pointSize = p.number("size", m.look.pointSize, 0, kInf, true, "m");
    m.look.pointColor = color(p, "color", m.look.pointColor);
    m.look.pinnedSize = p.number("pinned_size", m.look.pointSize, 0, kInf, true, "m");
    m.look.pinnedColor = color(p, "pinned_color", m.look.pointColor);
  });
  subTable(r, "springs", [&](TableReader& s) {
    m.look.showSprings = s.boolean("show", true);
    m.look.springColor = color(s, "color", m.look.springColor);
    const std::string by = s.choice("color_by", "none", {"none", "strain", "normal"});
    m.look.springColorBy = by == "strain"   ? sim::Look::SpringColoring::Strain
                           : by == "normal" ? sim::Look::SpringColoring::Normal
                                            : sim::Look::SpringColoring::Plain;
    m.look.strainScale = s.number("strain_scale", m.look.strainScale, 0, kInf, true, "");
    v.lineWidth = float(s.number("width", v.lineWidth, 0, 64, true, "px"));
  });
  subTable(r, "bloom", [&](TableReader& b) {
    const bool show = b.boolean("show", true);
    const double strength = b.number("strength", 1.0, 0, 16, false, "");
    v.bloom.radius = float(b.number("radius", v.bloom.radius, 0, 64, true, "px"));
    v.bloom.threshold = float(b.number("threshold", v.bloom.threshold, 0, 1, false, ""));
    v.bloom.strength = show ? float(strength) : 0.0f;
  });
  readSurface(r, m.look);
  readScenery(r, m, v.scenery);
  v.font = text(r, "font", "");
  r.finish();
  eachTable(top, "overlay", [&](TableReader& o) { v.overlays.push_back(readOverlay(o)); });
  eachTable(top, "plot", [&](TableReader& o) { v.plots.push_back(readPlot(o, m)); });
  return v;
}

}  // namespace flurry::scene::detail
