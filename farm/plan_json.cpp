// OUT/farm.json read back: `flurry farm status` and `flurry farm gather` act on the plan the
// scripts were written from, never on options typed again.
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>
#include <string>
#include <utility>

#include "farm/plan.h"
#include "io/output_file.h"
#include "json/json.h"
#include "sim/method.h"

namespace flurry::farm {
namespace {

namespace fs = std::filesystem;
using json::Value;
constexpr double kInf = std::numeric_limits<double>::infinity();

// The largest whole number a JSON double holds exactly: indices, frame counts, seeds.
constexpr double kMaxWhole = 9007199254740992.0;  // 2^53

// Reads the fields of one object, each checked against what it vouches for (a count in its
// range, a path absolute); the first field that is missing, of the wrong type or out of range
// stops it with an error that names the file, the object (`where`: "chunks[2]: ") and the field.
class Fields {
 public:
  Fields(const Value& object, const std::string& file, std::string where = "")
      : v_(object), file_(file), where_(std::move(where)) {
    if (v_.type != Value::Type::Object) bad("not an object");
  }

  std::string text(const char* key) {
    const Value* f = field(key, Value::Type::String, "a string");
    return f ? f->string : std::string();
  }
  // A path the jobs use on other machines: absolute, as `flurry farm slurm` wrote it.
  std::string path(const char* key) {
    std::string p = text(key);
    if (ok() && (p.empty() || p[0] != '/')) fail(key, "an absolute path");
    return p;
  }
  // A finite number in [lo, hi], or (lo, hi] when openLo.
  double number(const char* key, double lo, double hi, bool openLo = false) {
    const Value* f = field(key, Value::Type::Number, "a number");
    const double v = f ? f->number : 0;
    if (ok() && !(std::isfinite(v) && (openLo ? v > lo : v >= lo) && v <= hi))
      bad(named(key) + " is " + shown(v) + ", not a number " + (openLo ? "> " : ">= ") + shown(lo) +
          (std::isfinite(hi) ? " and <= " + shown(hi) : std::string()));
    return ok() ? v : lo;
  }
  // A whole number in [lo, hi] (both within 2^53).
  std::int64_t integer(const char* key, double lo, double hi) {
    const Value* f = field(key, Value::Type::Number, "a number");
    const double v = f ? f->number : 0;
    if (ok() && !(v == std::floor(v) && v >= lo && v <= hi))
      bad(named(key) + " is " + shown(v) + ", not a whole number from " + shown(lo) + " to " +
          shown(hi));
    return ok() ? std::int64_t(v) : std::int64_t(lo);
  }
  const std::vector<Value>& array(const char* key) {
    static const std::vector<Value> none;
    const Value* f = field(key, Value::Type::Array, "an array");
    return f ? f->array : none;
  }
  // Any other check of the object: `message` unless `good`.
  void require(bool good, const std::string& message) {
    if (!good) bad(message);
  }
  bool ok() const { return error_.empty(); }
  Status status() const {
    if (ok()) return {};
    return badInput(where_ + error_ + "; write the plan again with `flurry farm slurm`",
                    SourceLocation{file_});
  }

 private:
  static std::string shown(double v) {
    std::ostringstream out;
    out << v;
    return out.str();
  }
  const Value* field(const char* key, Value::Type type, const char* what) {
    const Value* f = v_.find(key);
    if (!f || f->type != type) fail(key, what);
    return f && f->type == type ? f : nullptr;
  }
  // 'key', appended: GCC 12 warns falsely (-Wrestrict) on "'" + string.
  static std::string named(const char* key) {
    std::string s(1, '\'');
    return s.append(key).append(1, '\'');
  }
  void fail(const char* key, const char* what) { bad(named(key) + " is missing or not " + what); }
  void bad(const std::string& message) {
    if (ok()) error_ = message;
  }
  const Value& v_;
  const std::string& file_;
  std::string where_;
  std::string error_;
};

std::string at(const char* list, std::size_t i) {
  return std::string(list) + "[" + std::to_string(i) + "]: ";
}

// The chunks: 1 to 1000, numbered in order, each non-empty, together covering frames
// [0, frames) once and in order (what splitFrames made). The status and the retries act on them.
Status readChunks(Fields& top, const std::string& file, FarmPlan& p) {
  const std::vector<Value>& chunks = top.array("chunks");
  top.require(!chunks.empty() && chunks.size() <= 1000 && std::int64_t(chunks.size()) <= p.frames,
              "'chunks' holds " + std::to_string(chunks.size()) +
                  " chunks; a plan has 1 to 1000, and no more than its " +
                  std::to_string(p.frames) + " frames");
  if (Status ok = top.status(); !ok) return ok;
  for (std::size_t i = 0; i < chunks.size(); ++i) {
    Fields f(chunks[i], file, at("chunks", i));
    const FarmChunk c{int(f.integer("index", double(i), double(i))),
                      f.integer("first", 0, double(p.frames)),
                      f.integer("last", 0, double(p.frames))};
    const std::int64_t start = i ? p.chunks.back().last : 0;
    f.require(c.first == start, "starts at frame " + std::to_string(c.first) + ", not at " +
                                    std::to_string(start) +
                                    (i ? " where the chunk before ends" : "") +
                                    ": the chunks must cover the clip once, in order");
    f.require(c.last > c.first,
              "frames " + std::to_string(c.first) + ":" + std::to_string(c.last) + " are no frame");
    f.require(i + 1 < chunks.size() || c.last == p.frames,
              "the last chunk ends at frame " + std::to_string(c.last) + ", not at the clip's " +
                  std::to_string(p.frames));
    if (Status ok = f.status(); !ok) return ok;
    p.chunks.push_back(c);
  }
  return {};
}

// The runs: 1 to 1000, numbered in order, each with its own folder OUT/sweep/task_NNNN (joined
// to OUT: any other would read and write outside it), a valid method, dt and seed.
Status readTasks(Fields& top, const std::string& file, FarmPlan& p) {
  const std::vector<Value>& tasks = top.array("tasks");
  top.require(!tasks.empty() && tasks.size() <= 1000,
              "'tasks' holds " + std::to_string(tasks.size()) + " runs; a sweep has 1 to 1000");
  if (Status ok = top.status(); !ok) return ok;
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    Fields f(tasks[i], file, at("tasks", i));
    const int index = int(f.integer("index", double(i), double(i)));
    SweepTask t{index,
                f.path("scene"),
                f.text("method"),
                f.text("dir"),
                f.number("dt", 0, kInf, true),
                f.integer("seed", 0, kMaxWhole)};
    f.require(!f.ok() || sim::parseMethod(t.method).has_value(),
              "'method' " + t.method + " is no integrator; valid: " + sim::methodList());
    f.require(!f.ok() || t.dir == "sweep/" + taskName(index),
              "'dir' " + t.dir + " is not the run's folder, sweep/" + taskName(index));
    if (Status ok = f.status(); !ok) return ok;
    p.tasks.push_back(t);
  }
  return {};
}

// The fields every plan has; partition and time as planCommon let them into the scripts.
Status readCommon(Fields& top, FarmPlan& p) {
  top.integer("version", 1, 1);
  const std::string kind = top.text("kind");
  top.require(!top.ok() || kind == "clip" || kind == "sweep",
              "'kind' is \"" + kind + "\", not \"clip\" or \"sweep\"");
  p.kind = kind == "sweep" ? FarmPlan::Kind::Sweep : FarmPlan::Kind::Clip;
  p.out = top.text("out"), p.flurry = top.path("flurry");
  p.partition = top.text("partition"), p.time = top.text("time");
  p.throttle = int(top.integer("throttle", 0, 100000));
  p.threads = int(top.integer("threads", 0, 256));
  for (const auto& [what, text] : {std::pair{"'partition'", p.partition}, {"'time'", p.time}})
    if (Status ok = checkSbatchText(what, text); !ok && top.ok())
      top.require(false, ok.error().message);
  return top.status();
}

Status readPlan(const Value& root, const std::string& file, FarmPlan& p) {
  Fields top(root, file);
  if (Status ok = readCommon(top, p); !ok) return ok;
  if (p.kind == FarmPlan::Kind::Clip) {
    p.scene = top.path("scene");
    p.width = int(top.integer("width", 0, 16384)), p.height = int(top.integer("height", 0, 16384));
    p.seed = top.integer("seed", -1, kMaxWhole);
    p.every = top.number("every", 0, kInf, true), p.fps = top.number("fps", 0, kInf, true);
    p.frames = top.integer("frames", 1, 1e7);
    if (Status ok = top.status(); !ok) return ok;
    return readChunks(top, file, p);
  }
  p.sweep = top.path("sweep"), p.until = top.number("until", 0, kInf);
  if (Status ok = top.status(); !ok) return ok;
  return readTasks(top, file, p);
}

}  // namespace

Result<FarmPlan> readFarmJson(const std::string& out) {
  const std::string file = (fs::path(out) / "farm.json").string();
  std::error_code ec;
  if (!fs::is_directory(out, ec))
    return badInput(std::string(fs::exists(out, ec) ? "is not a folder" : "does not exist") +
                        ": give the folder `flurry farm slurm -o` wrote",
                    SourceLocation{out});
  if (!fs::exists(fs::symlink_status(file, ec)))
    return badInput("no farm.json: not a folder that `flurry farm slurm -o` wrote",
                    SourceLocation{file});
  if (Status ok = checkRegularFile(file, "plan (farm.json, as `flurry farm slurm` writes it)"); !ok)
    return ok.error();
  Result<std::vector<unsigned char>> bytes = io::readFile(file);
  if (!bytes) return bytes.error();
  Result<Value> root = json::parse(std::string(bytes->begin(), bytes->end()), file);
  if (!root) return root.error();
  FarmPlan p;
  if (Status ok = readPlan(*root, file, p); !ok) return ok.error();
  // The scripts write where the plan says, by absolute path: a moved folder is a new plan.
  if (!fs::equivalent(p.out, out, ec))
    return badInput("the plan is of " + p.out + ", its scripts write there; write a plan for " +
                        out + " with `flurry farm slurm -o`",
                    SourceLocation{file});
  return p;
}

}  // namespace flurry::farm
