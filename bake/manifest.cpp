#include "bake/manifest.h"

#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "io/output_file.h"
#include "json/fields.h"
#include "json/json.h"
#include "render/view.h"
#include "scene/clip_checks.h"
#include "scene/scene_loader.h"
#include "sim/method.h"
#include "sim/simulation.h"

namespace flurry::bake {
namespace {

namespace fs = std::filesystem;
namespace jf = json::fields;
using json::Value;

const std::string kRemedy = "bake the scene again (flurry bake SCENE --every S -o DIR)";

// A box coordinate further than this from the origin is no scene's: flurry's camera is float
// (7 digits), and no clip it draws spans 1e9 m (the Moon is 3.8e8 m away).
constexpr double kMaxCoordinate = 1e9;
// The largest image side, as the scene loader's [render] width and height.
constexpr std::int64_t kMaxImageSide = 16384;

// %.9g: a float reads back to the same bits from 9 significant digits.
std::string floats(const float* v, int n) {
  std::string out = "[";
  for (int i = 0; i < n; ++i) {
    char text[32];
    std::snprintf(text, sizeof text, "%.9g", double(v[i]));
    out += (i ? ", " : "") + std::string(text);
  }
  return out + "]";
}

std::string doubles(const sim::Vec3& v) {
  std::string out = "[";
  for (int i = 0; i < 3; ++i) out.append(i ? ", " : "").append(jf::exact(v[i]));
  return out + "]";
}

std::string encodeCamera(const BakeManifest& m) {
  const render::Camera& c = m.camera;
  std::ostringstream out;
  out << "{\"kind\": \""
      << (c.kind == render::Camera::Kind::Orthographic ? "orthographic" : "perspective")
      << "\", \"position\": " << floats(c.position.data(), 3)
      << ", \"look_at\": " << floats(c.lookAt.data(), 3) << ", \"up\": " << floats(c.up.data(), 3)
      << ", \"fov_degrees\": " << jf::exact(c.fovDegrees)
      << ", \"rect\": " << floats(c.rect.data(), 4) << ", \"near\": " << jf::exact(c.nearPlane)
      << ", \"far\": " << jf::exact(c.farPlane) << ", \"width\": " << m.width
      << ", \"height\": " << m.height << "}";
  return out.str();
}

// The 3 numbers of `key` in `object`, each finite and within kMaxCoordinate of the origin.
Result<sim::Vec3> vec3(const Value& object, const char* key, const std::string& file) {
  auto a = jf::array(object, key, file, kRemedy);
  if (!a) return a.error();
  sim::Vec3 v;
  bool ok = (*a)->array.size() == 3;
  for (std::size_t i = 0; ok && i < 3; ++i) {
    const Value& e = (*a)->array[i];
    ok = e.type == Value::Type::Number && std::fabs(e.number) <= kMaxCoordinate;
    if (ok) v[int(i)] = e.number;
  }
  if (!ok)
    return badInput(std::string("'bounds.") + key +
                        "' must be 3 finite numbers within 1e9 m of the origin (a box no scene "
                        "draws is no bake's); " +
                        kRemedy,
                    SourceLocation{file});
  return v;
}

Status readBounds(const Value& root, const std::string& file, BakeManifest& m) {
  const Value* bounds = root.find("bounds");
  if (!bounds) return badInput("'bounds' is missing; " + kRemedy, SourceLocation{file});
  if (bounds->type == Value::Type::Null) return {};  // the scene has a camera
  if (bounds->type != Value::Type::Object)
    return badInput("'bounds' must be null or {\"lo\": [x, y, z], \"hi\": [x, y, z]}; " + kRemedy,
                    SourceLocation{file});
  m.cameraFitted = true;
  const Value* empty = bounds->find("lo");
  const Value* emptyHi = bounds->find("hi");
  if (empty && empty->type == Value::Type::Null && emptyHi && emptyHi->type == Value::Type::Null)
    return {};  // nothing was drawn
  auto lo = vec3(*bounds, "lo", file);
  if (!lo) return lo.error();
  auto hi = vec3(*bounds, "hi", file);
  if (!hi) return hi.error();
  // lo == hi on an axis is a flat clip (a 2D scene's z, a single particle at rest).
  if (((*lo).array() > (*hi).array()).any())
    return badInput("'bounds' is inverted: 'lo' must be <= 'hi' on every axis; " + kRemedy,
                    SourceLocation{file});
  m.bounds.lo = *lo, m.bounds.hi = *hi;
  return {};
}

// The n numbers of the camera's `key`, as the floats they were written from.
bool cameraFloats(const Value& camera, const char* key, float* out, int n) {
  const Value* v = camera.find(key);
  if (!v) return false;
  if (n == 1 && v->type == Value::Type::Number) return out[0] = float(v->number), true;
  if (v->type != Value::Type::Array || v->array.size() != std::size_t(n)) return false;
  for (int i = 0; i < n; ++i) {
    if (v->array[std::size_t(i)].type != Value::Type::Number) return false;
    out[i] = float(v->array[std::size_t(i)].number);
  }
  return true;
}

// The camera the bake fitted to its bounds: the same fit again (scene::fitCamera, at the
// camera's size), bit for bit, so that 'bounds' and 'camera' vouch for each other and an edit of
// one alone (a zero box, another box) is found. Its width and height are an image's.
Status readCamera(const Value& root, const std::string& file, BakeManifest& m) {
  const Value* camera = root.find("camera");
  const bool want = m.cameraFitted && !m.bounds.empty();
  if (!want) {
    if (camera && camera->type == Value::Type::Null) return {};
    return badInput("'camera' must be null when 'bounds' is null or empty; " + kRemedy,
                    SourceLocation{file});
  }
  const std::string wrong = "'camera' is not the fit of 'bounds' the bake made; " + kRemedy;
  if (!camera || camera->type != Value::Type::Object) return badInput(wrong, SourceLocation{file});
  auto width = jf::integer(*camera, "width", file, kRemedy);
  if (!width) return width.error();
  auto height = jf::integer(*camera, "height", file, kRemedy);
  if (!height) return height.error();
  if (*width < 1 || *width > kMaxImageSide || *height < 1 || *height > kMaxImageSide)
    return badInput("'camera.width' and 'camera.height' must be 1 to 16384 pixels; " + kRemedy,
                    SourceLocation{file});
  m.width = int(*width), m.height = int(*height);
  auto kind = jf::text(*camera, "kind", file, kRemedy);
  if (!kind) return kind.error();
  const int dimension = *kind == "orthographic" ? 2 : 3;
  m.camera =
      scene::fitCamera(m.bounds.lo, m.bounds.hi, dimension, float(m.width) / float(m.height));
  render::Camera read;
  const render::Camera& c = m.camera;
  const bool same =
      (*kind == "orthographic" || *kind == "perspective") &&
      cameraFloats(*camera, "position", read.position.data(), 3) && read.position == c.position &&
      cameraFloats(*camera, "look_at", read.lookAt.data(), 3) && read.lookAt == c.lookAt &&
      cameraFloats(*camera, "up", read.up.data(), 3) && read.up == c.up &&
      cameraFloats(*camera, "fov_degrees", &read.fovDegrees, 1) &&
      read.fovDegrees == c.fovDegrees && cameraFloats(*camera, "rect", read.rect.data(), 4) &&
      read.rect == c.rect && cameraFloats(*camera, "near", &read.nearPlane, 1) &&
      read.nearPlane == c.nearPlane && cameraFloats(*camera, "far", &read.farPlane, 1) &&
      read.farPlane == c.farPlane;
  if (!same) return badInput(wrong, SourceLocation{file});
  return {};
}

Result<BakedCheckpoint> readCheckpoint(const Value& entry, const std::string& file) {
  if (entry.type != Value::Type::Object)
    return badInput("'checkpoints' must hold objects {file, step, time, state_hash}; " + kRemedy,
                    SourceLocation{file});
  BakedCheckpoint c;
  auto name = jf::text(entry, "file", file, kRemedy);
  if (!name) return name.error();
  auto step = jf::integer(entry, "step", file, kRemedy);
  if (!step) return step.error();
  auto time = jf::number(entry, "time", file, kRemedy);
  if (!time) return time.error();
  auto hash = jf::hash(entry, "state_hash", file, kRemedy);
  if (!hash) return hash.error();
  c.file = *name, c.step = *step, c.time = *time, c.stateHash = *hash;
  return c;
}

// The checkpoints are those the bake takes (bakedSteps) under the manifest's clip and 'every',
// each named as the bake names it (state_%06zu.flck, by index), at time = step x dt, a regular
// file beside the manifest.
Status readCheckpoints(const Value& root, const std::string& file, BakeManifest& m) {
  auto list = jf::array(root, "checkpoints", file, kRemedy);
  if (!list) return list.error();
  const std::vector<std::int64_t> steps = bakedSteps(m.every, m.dt, m.prewarm, m.duration);
  if ((*list)->array.size() != steps.size())
    return badInput("'checkpoints' lists " + std::to_string((*list)->array.size()) +
                        " checkpoints; a bake of this clip every " + jf::exact(m.every) +
                        " s takes " + std::to_string(steps.size()) + "; " + kRemedy,
                    SourceLocation{file});
  const std::string dir = fs::path(file).parent_path().string();
  for (std::size_t i = 0; i < steps.size(); ++i) {
    auto c = readCheckpoint((*list)->array[i], file);
    if (!c) return c.error();
    const std::string at = "'checkpoints[" + std::to_string(i) + "]' ";
    if (c->file != checkpointName(i))
      return badInput(
          at + "'file' is '" + c->file + "', not the bake's " + checkpointName(i) + "; " + kRemedy,
          SourceLocation{file});
    if (c->step != steps[i] || c->time != double(c->step) * m.dt)
      return badInput(at + "is at step " + std::to_string(c->step) + ", t = " + jf::exact(c->time) +
                          " s; the bake takes it at step " + std::to_string(steps[i]) +
                          ", t = " + jf::exact(double(steps[i]) * m.dt) + " s; " + kRemedy,
                      SourceLocation{file});
    std::error_code ec;
    if (fs::symlink_status(fs::path(dir) / c->file, ec).type() != fs::file_type::regular)
      return badInput(
          at + (fs::path(dir) / c->file).string() + " is missing or not a regular file; " + kRemedy,
          SourceLocation{file});
    m.checkpoints.push_back(*c);
  }
  return {};
}

// The clip's numbers: each present, dt, fps, duration and every positive, the prewarm >= 0, the
// spans within what one run takes (sim::checkStepCount, render's frame limit) and 'frames' the
// clip's frame count (render::clipFrameCount), as the bake and `flurry render` check them.
Status readClip(const Value& root, const std::string& file, BakeManifest& m) {
  double* fields[] = {&m.dt, &m.fps, &m.prewarm, &m.duration, &m.every};
  const char* keys[] = {"dt", "fps", "prewarm", "duration", "every"};
  for (int i = 0; i < 5; ++i) {
    auto v = jf::number(root, keys[i], file, kRemedy);
    if (!v) return v.error();
    *fields[i] = *v;
  }
  auto frames = jf::integer(root, "frames", file, kRemedy);
  if (!frames) return frames.error();
  m.frames = *frames;
  if (!(m.dt > 0) || !(m.fps > 0) || m.prewarm < 0 || !(m.duration > 0) || !(m.every > 0))
    return badInput("'dt', 'fps', 'duration' and 'every' must be > 0, 'prewarm' >= 0; " + kRemedy,
                    SourceLocation{file});
  Status spans = scene::checkClipLength(m.duration, m.fps, m.prewarm, m.dt);
  if (spans) spans = sim::checkStepCount("prewarm + duration", m.prewarm + m.duration, m.dt);
  if (!spans)
    return badInput("'dt': " + spans.error().message + "; " + kRemedy, SourceLocation{file});
  if (checkpointCount(m.every, m.prewarm + m.duration) > kMaxCheckpoints)
    return badInput(
        "'every' " + jf::exact(m.every) + " s takes more than 1e5 checkpoints; " + kRemedy,
        SourceLocation{file});
  if (const std::int64_t count = render::clipFrameCount(m.duration, m.fps); m.frames != count)
    return badInput("'frames' is " + std::to_string(m.frames) + "; a clip of " +
                        jf::exact(m.duration) + " s at " + jf::exact(m.fps) + " frames/s has " +
                        std::to_string(count) + "; " + kRemedy,
                    SourceLocation{file});
  return {};
}

Status readIdentity(const Value& root, const std::string& file, BakeManifest& m) {
  auto format = jf::text(root, "format", file, kRemedy);
  if (!format) return format.error();
  if (*format != "flurry-bake")
    return badInput("'format' is '" + *format + "', not flurry-bake; " + kRemedy,
                    SourceLocation{file});
  auto version = jf::integer(root, "version", file, kRemedy);
  if (!version) return version.error();
  if (*version != kBakeManifestVersion)
    return badInput("'version' " + std::to_string(*version) + " is not " +
                        std::to_string(kBakeManifestVersion) + ", the version this flurry reads; " +
                        kRemedy,
                    SourceLocation{file});
  auto scene = jf::text(root, "scene", file, kRemedy);
  if (!scene) return scene.error();
  auto hash = jf::hash(root, "scene_hash", file, kRemedy);
  if (!hash) return hash.error();
  auto seed = jf::integer(root, "seed", file, kRemedy);
  if (!seed) return seed.error();
  auto method = jf::text(root, "method", file, kRemedy);
  if (!method) return method.error();
  const std::pair<bool, std::string> checks[] = {
      {scene->empty(), "'scene' is empty; it is the path the bake was given"},
      {*seed < 0, "'seed' is " + std::to_string(*seed) + "; a seed is >= 0"},
      {!sim::parseMethod(*method),
       "'method' is '" + *method + "'; it is one of " + sim::methodList()},
  };
  for (const auto& [bad, why] : checks)
    if (bad) return badInput(why + "; " + kRemedy, SourceLocation{file});
  m.scene = *scene, m.sceneHash = *hash, m.seed = std::uint64_t(*seed), m.method = *method;
  return {};
}

}  // namespace

std::string manifestPath(const std::string& dir) {
  return (fs::path(dir) / "manifest.json").string();
}

std::string checkpointName(std::size_t index) {
  char name[32];
  std::snprintf(name, sizeof name, "state_%06zu.flck", index);
  return name;
}

std::string encodeManifest(const BakeManifest& m) {
  std::ostringstream out;
  out << "{\n  \"format\": \"flurry-bake\",\n  \"version\": " << kBakeManifestVersion
      << ",\n  \"scene\": " << json::quote(m.scene) << ",\n  \"scene_hash\": \""
      << jf::hex16(m.sceneHash) << "\",\n  \"seed\": " << m.seed << ",\n  \"method\": \""
      << m.method << "\",\n  \"dt\": " << jf::exact(m.dt) << ",\n  \"fps\": " << jf::exact(m.fps)
      << ",\n  \"prewarm\": " << jf::exact(m.prewarm)
      << ",\n  \"duration\": " << jf::exact(m.duration) << ",\n  \"frames\": " << m.frames
      << ",\n  \"every\": " << jf::exact(m.every)
      << ",\n  \"camera\": " << (m.cameraFitted && !m.bounds.empty() ? encodeCamera(m) : "null")
      << ",\n  \"bounds\": ";
  if (!m.cameraFitted)
    out << "null";
  else if (m.bounds.empty())
    out << "{\"lo\": null, \"hi\": null}";
  else
    out << "{\"lo\": " << doubles(m.bounds.lo) << ", \"hi\": " << doubles(m.bounds.hi) << "}";
  out << ",\n  \"checkpoints\": [";
  for (std::size_t i = 0; i < m.checkpoints.size(); ++i) {
    const BakedCheckpoint& c = m.checkpoints[i];
    out << (i ? ",\n" : "\n") << "    {\"file\": \"" << c.file << "\", \"step\": " << c.step
        << ", \"time\": " << jf::exact(c.time) << ", \"state_hash\": \"" << jf::hex16(c.stateHash)
        << "\"}";
  }
  out << "\n  ]\n}\n";
  return out.str();
}

Result<BakeManifest> readManifest(const std::string& dir) {
  const std::string file = manifestPath(dir);
  auto bytes = io::readFile(file);
  if (!bytes) {  // its message names the file
    Error missing = bytes.error();
    missing.message +=
        "; no bake there: bake one first (flurry bake SCENE --every S -o " + dir + ")";
    return missing;
  }
  auto root = json::parse(std::string(bytes->begin(), bytes->end()), file);
  if (!root) return root.error();
  if (root->type != Value::Type::Object)
    return badInput("not a bake manifest (a JSON object); " + kRemedy, SourceLocation{file});
  BakeManifest m;
  if (Status ok = readIdentity(*root, file, m); !ok) return ok.error();
  if (Status ok = readClip(*root, file, m); !ok) return ok.error();
  if (Status ok = readBounds(*root, file, m); !ok) return ok.error();
  if (Status ok = readCamera(*root, file, m); !ok) return ok.error();
  if (Status ok = readCheckpoints(*root, file, m); !ok) return ok.error();
  return m;
}

double checkpointCount(double every, double end) {
  // The relative slack keeps t = end when end / S is a whole number that rounding made 9.999...
  return std::floor(end / every * (1 + 1e-12)) + 1;
}

std::vector<std::int64_t> bakedSteps(double every, double dt, double prewarm, double duration) {
  std::vector<std::int64_t> steps;
  const double count = checkpointCount(every, prewarm + duration);
  for (std::int64_t k = 0; k < std::int64_t(count); ++k)
    steps.push_back(std::llround(double(k) * every / dt));
  steps.push_back(sim::stepAtOrBefore(prewarm, dt));
  std::sort(steps.begin(), steps.end());
  steps.erase(std::unique(steps.begin(), steps.end()), steps.end());
  return steps;
}

Status checkBakedCheckpoint(const std::string& dir, const BakeManifest& m, const BakedCheckpoint& c,
                            const sim::CheckpointInfo& info) {
  const std::string method(sim::methodName(info.method));
  const struct {
    bool same;
    const char* field;
    std::string says, header;
  } fields[] = {
      {info.sceneHash == m.sceneHash, "scene_hash", jf::hex16(m.sceneHash),
       jf::hex16(info.sceneHash)},
      {method == m.method, "method", m.method, method},
      {info.dt == m.dt, "dt", jf::exact(m.dt), jf::exact(info.dt)},
  };
  for (const auto& f : fields)
    if (!f.same) {
      // Appended, not "'" + string: GCC 12 warns falsely (-Wrestrict) on the inlined concatenation.
      std::string why(1, '\'');
      why.append(f.field).append("' is ").append(f.says).append(", where the header of ");
      why.append(c.file).append(" (the checkpoint it vouches for) says ").append(f.header);
      why.append(": the manifest or the file is not the bake's; ").append(kRemedy);
      return badInput(why, SourceLocation{manifestPath(dir)});
    }
  return {};
}

}  // namespace flurry::bake
