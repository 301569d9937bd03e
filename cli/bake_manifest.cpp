#include "cli/bake_manifest.h"

#include <cinttypes>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "cli/json_fields.h"
#include "io/output_file.h"
#include "json/json.h"

namespace flurry::cli {
namespace {

namespace fs = std::filesystem;
namespace jf = json_fields;
using json::Value;

const std::string kRemedy = "bake the scene again (flurry bake SCENE --every S -o DIR)";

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

// The 3 numbers of `key` in `object`.
Result<sim::Vec3> vec3(const Value& object, const char* key, const std::string& file) {
  auto a = jf::array(object, key, file, kRemedy);
  if (!a) return a.error();
  sim::Vec3 v;
  bool ok = (*a)->array.size() == 3;
  for (std::size_t i = 0; ok && i < 3; ++i) {
    ok = (*a)->array[i].type == Value::Type::Number;
    if (ok) v[int(i)] = (*a)->array[i].number;
  }
  if (!ok)
    return badInput(std::string("'bounds.") + key + "' must be 3 numbers; " + kRemedy,
                    SourceLocation{file});
  return v;
}

Status readBounds(const Value& root, const std::string& file, BakeManifest& m) {
  const Value* bounds = root.find("bounds");
  if (!bounds || bounds->type == Value::Type::Null) return {};  // the scene has a camera
  if (bounds->type != Value::Type::Object)
    return badInput("'bounds' must be null or {\"lo\": [x, y, z], \"hi\": [x, y, z]}; " + kRemedy,
                    SourceLocation{file});
  m.cameraFitted = true;
  const Value* empty = bounds->find("lo");
  if (empty && empty->type == Value::Type::Null) return {};  // nothing was drawn
  auto lo = vec3(*bounds, "lo", file);
  if (!lo) return lo.error();
  auto hi = vec3(*bounds, "hi", file);
  if (!hi) return hi.error();
  m.bounds.lo = *lo, m.bounds.hi = *hi;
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
  if (name->empty() || fs::path(*name).filename() != *name || *step < 0)
    return badInput("checkpoint '" + *name +
                        "' must be a file name beside the manifest, at a step >= 0; " + kRemedy,
                    SourceLocation{file});
  c.file = *name, c.step = *step, c.time = *time, c.stateHash = *hash;
  return c;
}

Status readCheckpoints(const Value& root, const std::string& file, BakeManifest& m) {
  auto list = jf::array(root, "checkpoints", file, kRemedy);
  if (!list) return list.error();
  for (const Value& entry : (*list)->array) {
    auto c = readCheckpoint(entry, file);
    if (!c) return c.error();
    if (!m.checkpoints.empty() && c->step <= m.checkpoints.back().step)
      return badInput("'checkpoints' must be in ascending order of step; " + kRemedy,
                      SourceLocation{file});
    m.checkpoints.push_back(*c);
  }
  if (m.checkpoints.empty())
    return badInput("'checkpoints' is empty; " + kRemedy, SourceLocation{file});
  return {};
}

// The clip's numbers: each present, dt and fps positive.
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
  if (!(m.dt > 0) || !(m.fps > 0) || m.prewarm < 0 || !(m.duration > 0) || m.frames < 1)
    return badInput("'dt', 'fps', 'duration' and 'frames' must be > 0, 'prewarm' >= 0; " + kRemedy,
                    SourceLocation{file});
  return {};
}

Status readIdentity(const Value& root, const std::string& file, BakeManifest& m) {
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
  if (Status ok = readCheckpoints(*root, file, m); !ok) return ok.error();
  return m;
}

}  // namespace flurry::cli
