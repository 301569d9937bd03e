// OUT/farm.json read back: `flurry farm status` and `flurry farm gather` act on the plan the
// scripts were written from, never on options typed again.
#include <cmath>
#include <filesystem>
#include <string>

#include "cli/farm_plan.h"
#include "io/output_file.h"
#include "json/json.h"

namespace flurry::cli {
namespace {

namespace fs = std::filesystem;
using json::Value;

// Reads the fields of one object; the first field that is missing or of the wrong type stops
// it with an error that names the file and the field.
class Fields {
 public:
  Fields(const Value& object, const std::string& file) : v_(object), file_(file) {}

  std::string text(const char* key) {
    const Value* f = field(key, Value::Type::String, "a string");
    return f ? f->string : std::string();
  }
  double number(const char* key) {
    const Value* f = field(key, Value::Type::Number, "a number");
    return f ? f->number : 0;
  }
  // A whole number: the indices, frame counts, seeds (all far below 2^53).
  std::int64_t integer(const char* key) {
    const double v = number(key);
    if (error_.empty() && (v != std::floor(v) || std::fabs(v) > 9007199254740992.0))
      fail(key, "a whole number");
    return std::int64_t(v);
  }
  const std::vector<Value>& array(const char* key) {
    static const std::vector<Value> none;
    const Value* f = field(key, Value::Type::Array, "an array");
    return f ? f->array : none;
  }
  Status status() const {
    if (error_.empty()) return {};
    return badInput(error_ + "; write the plan again with `flurry farm slurm`",
                    SourceLocation{file_});
  }

 private:
  const Value* field(const char* key, Value::Type type, const char* what) {
    const Value* f = v_.find(key);
    if (error_.empty() && (!f || f->type != type)) fail(key, what);
    return f && f->type == type ? f : nullptr;
  }
  void fail(const char* key, const char* what) {
    error_.assign(1, '\'');  // appended: GCC 12 warns falsely (-Wrestrict) on "'" + string
    error_.append(key).append("' is missing or not ").append(what);
  }
  const Value& v_;
  const std::string& file_;
  std::string error_;
};

Status readChunks(Fields& top, const std::string& file, FarmPlan& p) {
  for (const Value& c : top.array("chunks")) {
    Fields f(c, file);
    p.chunks.push_back({int(f.integer("index")), f.integer("first"), f.integer("last")});
    if (Status ok = f.status(); !ok) return ok;
  }
  return {};
}

Status readTasks(Fields& top, const std::string& file, FarmPlan& p) {
  for (const Value& t : top.array("tasks")) {
    Fields f(t, file);
    p.tasks.push_back({int(f.integer("index")), f.text("scene"), f.text("method"), f.text("dir"),
                       f.number("dt"), f.integer("seed")});
    if (Status ok = f.status(); !ok) return ok;
  }
  return {};
}

Status readPlan(const Value& root, const std::string& file, FarmPlan& p) {
  Fields top(root, file);
  const std::string kind = top.text("kind");
  p.kind = kind == "sweep" ? FarmPlan::Kind::Sweep : FarmPlan::Kind::Clip;
  p.out = top.text("out"), p.flurry = top.text("flurry");
  p.partition = top.text("partition"), p.time = top.text("time");
  p.throttle = int(top.integer("throttle")), p.threads = int(top.integer("threads"));
  if (p.kind == FarmPlan::Kind::Clip) {
    p.scene = top.text("scene"), p.width = int(top.integer("width"));
    p.height = int(top.integer("height")), p.seed = top.integer("seed");
    p.every = top.number("every"), p.fps = top.number("fps"), p.frames = top.integer("frames");
    if (Status ok = top.status(); !ok) return ok;
    return readChunks(top, file, p);
  }
  p.sweep = top.text("sweep"), p.until = top.number("until");
  if (Status ok = top.status(); !ok) return ok;
  return readTasks(top, file, p);
}

}  // namespace

Result<FarmPlan> readFarmJson(const std::string& out) {
  const std::string file = (fs::path(out) / "farm.json").string();
  if (!fs::exists(file))
    return badInput("no farm.json: not a folder that `flurry farm slurm -o` wrote",
                    SourceLocation{file});
  Result<std::vector<unsigned char>> bytes = io::readFile(file);
  if (!bytes) return bytes.error();
  Result<Value> root = json::parse(std::string(bytes->begin(), bytes->end()), file);
  if (!root) return root.error();
  FarmPlan p;
  if (Status ok = readPlan(*root, file, p); !ok) return ok.error();
  // The scripts write where the plan says, by absolute path: a moved folder is a new plan.
  std::error_code ec;
  if (!fs::equivalent(p.out, out, ec))
    return badInput("the plan is of " + p.out + ", its scripts write there; write a plan for " +
                        out + " with `flurry farm slurm -o`",
                    SourceLocation{file});
  return p;
}

}  // namespace flurry::cli
