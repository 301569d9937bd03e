#include "bake/chunk_record.h"

#include <cinttypes>
#include <cstdio>
#include <filesystem>
#include <set>
#include <sstream>

#include "base/fnv.h"
#include "io/output_file.h"
#include "json/fields.h"
#include "json/json.h"

namespace flurry::bake {
namespace {

namespace fs = std::filesystem;
namespace jf = json::fields;
using json::Value;

const std::string kRemedy = "delete it, and the chunk is rendered again";

// The render's own limits: frames in one clip (cli/render_plan.cpp) and an image's side.
constexpr double kMaxChunkFrame = 1e7;
constexpr std::int64_t kMaxImageSide = 16384;

Result<ChunkFrame> readFrame(const Value& entry, const std::string& file) {
  if (entry.type != Value::Type::Object)
    return badInput("'frames' must hold objects {index, file, hash, state_hash}; " + kRemedy,
                    SourceLocation{file});
  ChunkFrame f;
  auto index = jf::integer(entry, "index", file, kRemedy);
  if (!index) return index.error();
  auto name = jf::text(entry, "file", file, kRemedy);
  if (!name) return name.error();
  auto hash = jf::hash(entry, "hash", file, kRemedy);
  if (!hash) return hash.error();
  auto state = jf::hash(entry, "state_hash", file, kRemedy);
  if (!state) return state.error();
  if (name->empty() || fs::path(*name).filename() != *name)
    return badInput("frame file '" + *name + "' must be a name beside the record; " + kRemedy,
                    SourceLocation{file});
  f.index = *index, f.file = *name, f.hash = *hash, f.stateHash = *state;
  return f;
}

Status readHeader(const Value& root, const std::string& file, ChunkRecord& r) {
  auto version = jf::integer(root, "version", file, kRemedy);
  if (!version) return version.error();
  if (*version != kChunkRecordVersion)
    return badInput(
        "'version' " + std::to_string(*version) + " is not one this flurry reads; " + kRemedy,
        SourceLocation{file});
  auto scene = jf::text(root, "scene", file, kRemedy);
  if (!scene) return scene.error();
  auto hash = jf::hash(root, "scene_hash", file, kRemedy);
  if (!hash) return hash.error();
  std::int64_t seed = 0, width = 0, height = 0;
  std::int64_t* fields[] = {&seed, &r.first, &r.last, &width, &height};
  const char* keys[] = {"seed", "first", "last", "width", "height"};
  for (int i = 0; i < 5; ++i) {
    auto v = jf::integer(root, keys[i], file, kRemedy);
    if (!v) return v.error();
    *fields[i] = *v;
  }
  double* clip[] = {&r.dt, &r.fps, &r.start, &r.duration};
  const char* clipKeys[] = {"dt", "fps", "start", "duration"};
  for (int i = 0; i < 4; ++i) {
    auto v = jf::number(root, clipKeys[i], file, kRemedy);
    if (!v) return v.error();
    *clip[i] = *v;
  }
  auto method = jf::text(root, "method", file, kRemedy);
  if (!method) return method.error();
  // Each range-checked before it becomes an int or a count: a record is edited text.
  if (seed < 0 || r.first < 0 || r.last <= r.first || double(r.last) > kMaxChunkFrame)
    return badInput(
        "'seed' must be >= 0 and 'first', 'last' frames 0 <= first < last <= 1e7; " + kRemedy,
        SourceLocation{file});
  if (width < 1 || width > kMaxImageSide || height < 1 || height > kMaxImageSide)
    return badInput("'width' and 'height' must be 1 to 16384 pixels; " + kRemedy,
                    SourceLocation{file});
  if (!(r.dt > 0) || !(r.fps > 0) || r.start < 0 || !(r.duration > 0))
    return badInput("'dt', 'fps' and 'duration' must be > 0, 'start' >= 0; " + kRemedy,
                    SourceLocation{file});
  r.method = *method;
  r.scene = *scene, r.sceneHash = *hash, r.seed = std::uint64_t(seed);
  r.width = int(width), r.height = int(height);
  return {};
}

// Why frame entry `i` of the record at `path` does not vouch for frame want.first + i: its
// index, its file (the name the render writes for that index, once, a regular file: not a
// link or a folder) or its bytes' hash. Empty when it does.
std::string whyFrameIsNotAsRecorded(const ChunkRecord& want, const std::string& dir,
                                    const std::string& path, std::size_t i, const ChunkFrame& f,
                                    std::set<std::string>& seen) {
  const std::int64_t index = want.first + std::int64_t(i);
  if (f.index != index) return path + " lists frames out of order";
  const std::string frame = framePath(dir, index);
  const std::string name = fs::path(frame).filename().string();
  if (f.file != name)
    return path + ": frame " + std::to_string(index) + "'s 'file' is '" + f.file +
           "', not the render's " + name;
  if (!seen.insert(f.file).second) return path + " lists " + f.file + " twice";
  std::error_code ec;
  if (fs::symlink_status(frame, ec).type() != fs::file_type::regular)
    return frame + " is missing or not a regular file";
  auto hash = fileHash(frame);
  if (!hash) return frame + " is missing";
  if (*hash != f.hash) return frame + " differs from the recorded hash";
  return {};
}

}  // namespace

std::string framePath(const std::string& dir, std::int64_t frame) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%05" PRId64 ".png", frame);
  return (std::filesystem::path(dir) / name).string();
}

std::string chunkRecordPath(const std::string& dir, std::int64_t first, std::int64_t last) {
  return (fs::path(dir) / ("chunk_" + std::to_string(first) + "_" + std::to_string(last) + ".json"))
      .string();
}

std::string encodeChunkRecord(const ChunkRecord& r) {
  std::ostringstream out;
  out << "{\n  \"format\": \"flurry-chunk\",\n  \"version\": " << kChunkRecordVersion
      << ",\n  \"scene\": " << json::quote(r.scene) << ",\n  \"scene_hash\": \""
      << jf::hex16(r.sceneHash) << "\",\n  \"seed\": " << r.seed << ",\n  \"first\": " << r.first
      << ",\n  \"last\": " << r.last << ",\n  \"width\": " << r.width
      << ",\n  \"height\": " << r.height << ",\n  \"method\": \"" << r.method
      << "\",\n  \"dt\": " << jf::exact(r.dt) << ",\n  \"fps\": " << jf::exact(r.fps)
      << ",\n  \"start\": " << jf::exact(r.start) << ",\n  \"duration\": " << jf::exact(r.duration)
      << ",\n  \"frames\": [";
  for (std::size_t i = 0; i < r.frames.size(); ++i) {
    const ChunkFrame& f = r.frames[i];
    out << (i ? ",\n" : "\n") << "    {\"index\": " << f.index << ", \"file\": \"" << f.file
        << "\", \"hash\": \"" << jf::hex16(f.hash) << "\", \"state_hash\": \""
        << jf::hex16(f.stateHash) << "\"}";
  }
  out << "\n  ]\n}\n";
  return out.str();
}

Result<ChunkRecord> readChunkRecord(const std::string& path) {
  auto bytes = io::readFile(path);
  if (!bytes) return bytes.error();
  auto root = json::parse(std::string(bytes->begin(), bytes->end()), path);
  if (!root) return root.error();
  if (root->type != Value::Type::Object)
    return badInput("not a chunk record (a JSON object); " + kRemedy, SourceLocation{path});
  ChunkRecord r;
  if (Status ok = readHeader(*root, path, r); !ok) return ok.error();
  auto frames = jf::array(*root, "frames", path, kRemedy);
  if (!frames) return frames.error();
  for (const Value& entry : (*frames)->array) {
    auto f = readFrame(entry, path);
    if (!f) return f.error();
    r.frames.push_back(*f);
  }
  return r;
}

Result<std::uint64_t> fileHash(const std::string& path) {
  auto bytes = io::readFile(path);
  if (!bytes) return bytes.error();
  return fnv1a(bytes->data(), bytes->size());
}

std::string whyRenderAgain(const ChunkRecord& want, const std::string& dir) {
  const std::string path = chunkRecordPath(dir, want.first, want.last);
  std::error_code ec;
  if (!fs::exists(path, ec)) return "no chunk record " + path;
  auto have = readChunkRecord(path);
  if (!have) return have.error().text();
  if (have->sceneHash != want.sceneHash || have->seed != want.seed)
    return path + " is of another scene or seed";
  if (have->width != want.width || have->height != want.height)
    return path + " is of frames of another size";
  if (have->method != want.method || have->dt != want.dt || have->fps != want.fps ||
      have->start != want.start || have->duration != want.duration)
    return path + " is of another clip (method, dt, fps, start or duration)";
  if (have->frames.size() != std::size_t(want.last - want.first))
    return path + " does not list every frame of the range";
  std::set<std::string> seen;
  for (std::size_t i = 0; i < have->frames.size(); ++i)
    if (std::string why = whyFrameIsNotAsRecorded(want, dir, path, i, have->frames[i], seen);
        !why.empty())
      return why;
  return {};
}

Status writeChunkRecord(ChunkRecord want, const std::string& dir,
                        const std::vector<std::uint64_t>& stateHashes) {
  const std::string path = chunkRecordPath(dir, want.first, want.last);
  if (stateHashes.size() != std::size_t(want.last - want.first))
    return badInput("the simulation handed out " + std::to_string(stateHashes.size()) +
                    " frames of the chunk's " + std::to_string(want.last - want.first) +
                    "; no record written to " + path);
  want.frames.clear();
  for (std::int64_t f = want.first; f < want.last; ++f) {
    const std::string frame = framePath(dir, f);
    auto hash = fileHash(frame);
    if (!hash) return hash.error();
    want.frames.push_back(
        {f, fs::path(frame).filename().string(), *hash, stateHashes[std::size_t(f - want.first)]});
  }
  const std::string text = encodeChunkRecord(want);
  return io::writeFileAtomically(path, std::vector<unsigned char>(text.begin(), text.end()));
}

}  // namespace flurry::bake
