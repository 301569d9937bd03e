#include "farm/plan.h"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "io/output_file.h"
#include "json/json.h"
#include "pipeline/render_plan.h"

namespace flurry::farm {
namespace {

namespace fs = std::filesystem;

std::string absolute(const std::string& path) {
  return fs::absolute(path).lexically_normal().string();
}

// The running binary, for the scripts to call: the same build on every node of a cluster whose
// file system is shared. --flurry names another (a module's).
Result<std::string> flurryBinary(const FarmOptions& o) {
  if (!o.flurry.empty()) {
    if (!fs::is_regular_file(o.flurry))
      return badInput("--flurry " + o.flurry + " is not a file; give the flurry binary's path");
    return absolute(o.flurry);
  }
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return badInput("cannot tell this binary's path (/proc/self/exe); give --flurry PATH");
  return self.string();
}

// The options every plan shares; the binary and OUT made absolute.
Status planCommon(const FarmOptions& o, FarmPlan& p) {
  if (o.out.empty()) return badInput("give the output folder, -o OUT");
  if (Status ok = checkSbatchText("--partition", o.partition); !ok) return ok;
  if (Status ok = checkSbatchText("--time", o.time); !ok) return ok;
  Result<std::string> binary = flurryBinary(o);
  if (!binary) return binary.error();
  p.flurry = *binary, p.out = absolute(o.out);
  if (Status ok = checkSbatchText("-o", p.out); !ok) return ok;
  p.partition = o.partition, p.time = o.time, p.throttle = o.throttle, p.threads = o.threads;
  return {};
}

// A character as the message shows it: 'x', or \xNN for a control character.
std::string shown(unsigned char c) {
  char text[8];
  std::snprintf(text, sizeof text, c < 0x20 || c == 0x7f ? "\\x%02x" : "'%c'", c);
  return text;
}

// The text with each control character as \xNN: a message keeps to its one line.
std::string printable(const std::string& text) {
  std::string out;
  for (unsigned char c : text) out += c < 0x20 || c == 0x7f ? shown(c) : std::string(1, char(c));
  return out;
}

}  // namespace

std::string farmFile(const FarmPlan& plan, const std::string& name) {
  return (fs::path(plan.out) / name).string();
}
std::string bakeDir(const FarmPlan& plan) {
  return farmFile(plan, "bake");
}
std::string framesDir(const FarmPlan& plan) {
  return farmFile(plan, "frames");
}
std::string clipPath(const FarmPlan& plan) {
  return farmFile(plan, "clip.mp4");
}
std::string failedRecord(const FarmPlan& plan, const std::string& name) {
  return farmFile(plan, "status/" + name + ".failed");
}
std::string taskName(int index) {
  char name[32];
  std::snprintf(name, sizeof name, "task_%04d", index);
  return name;
}

std::vector<FarmChunk> splitFrames(std::int64_t frames, int chunks) {
  std::vector<FarmChunk> out;
  for (int i = 0; i < chunks; ++i)
    out.push_back({i, frames * i / chunks, frames * (i + 1) / chunks});
  return out;
}

Result<FarmPlan> planClip(const FarmOptions& o) {
  if (o.chunks < 1) return badInput("give --chunks K, the number of render tasks (>= 1)");
  // farm.json keeps numbers as JSON doubles: a seed past 2^53 would not read back as given.
  if (o.seed > (std::int64_t(1) << 53))
    return badInput("--seed " + std::to_string(o.seed) +
                    " is past 2^53 (9007199254740992), which farm.json cannot keep; give a "
                    "smaller seed");
  pipeline::RenderOptions r;  // the frame count as `flurry render` settles it with the same options
  r.scene = o.scene, r.width = o.width, r.height = o.height, r.seed = o.seed;
  r.threads = o.threads;
  Result<pipeline::RenderPlan> render = pipeline::planRender(r);
  if (!render) return render.error();
  FarmPlan p;
  if (Status ok = planCommon(o, p); !ok) return ok.error();
  p.frames = render->last;
  if (o.chunks > p.frames)
    return badInput("--chunks " + std::to_string(o.chunks) + " is more than the clip's " +
                    std::to_string(p.frames) + " frames; give at most " + std::to_string(p.frames));
  p.scene = absolute(o.scene);
  p.width = o.width, p.height = o.height, p.seed = o.seed, p.every = o.every;
  p.fps = render->view.fps;
  p.chunks = splitFrames(p.frames, o.chunks);
  return p;
}

Result<FarmPlan> planSweep(const FarmOptions& o) {
  FarmPlan p;
  if (Status ok = planCommon(o, p); !ok) return ok.error();
  if (Status ok = readSweepFile(o.sweep, p); !ok) return ok.error();
  return p;
}

// sbatch reads an #SBATCH line up to an unquoted '#', takes '\\' as an escape and quotes as
// quoting, and Slurm's file name patterns take '%' (and turn off after a '\\'). Escaping them
// would work for sbatch but not for the same text in `scontrol show job` and the logs' names;
// refusing them keeps every path one plain word everywhere.
Status checkSbatchText(const std::string& what, const std::string& text) {
  for (unsigned char c : text) {
    if (c >= 0x20 && c != 0x7f && !std::strchr(" '\"\\#%$", c)) continue;
    return badInput(what + " " + printable(text) + ": " + shown(c) +
                    " cannot be in a script's #SBATCH line (sbatch reads '#' as a comment, '\\' "
                    "as an escape, '%' as a file name pattern; blanks, quotes, '$' and control "
                    "characters are refused too); give " +
                    (what == "-o" ? "another folder" : "it without them"));
  }
  return {};
}

Status checkRegularFile(const std::string& path, const std::string& what) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    return badInput("cannot read (" + std::string(std::strerror(errno)) + "); give a " + what,
                    SourceLocation{path});
  if (S_ISREG(st.st_mode)) return {};
  const char* kind = S_ISDIR(st.st_mode)    ? "a folder"
                     : S_ISFIFO(st.st_mode) ? "a FIFO (named pipe)"
                     : S_ISSOCK(st.st_mode) ? "a socket"
                                            : "a device";
  return badInput(std::string("is ") + kind + ", not a " + what, SourceLocation{path});
}

std::string arrayList(std::vector<int> indices) {
  std::sort(indices.begin(), indices.end());
  indices.erase(std::unique(indices.begin(), indices.end()), indices.end());
  std::string out;
  for (std::size_t i = 0; i < indices.size();) {
    std::size_t j = i;
    while (j + 1 < indices.size() && indices[j + 1] == indices[j] + 1) ++j;
    // Appended, not "," + to_string(...): GCC 12 warns falsely (-Wrestrict) on the operator+.
    if (!out.empty()) out += ',';
    out += std::to_string(indices[i]);
    if (j > i) out.append(1, '-').append(std::to_string(indices[j]));
    i = j + 1;
  }
  return out;
}

std::string encodeFarmJson(const FarmPlan& p) {
  std::string s = "{\n  \"version\": 1,\n  \"kind\": \"" +
                  std::string(p.kind == FarmPlan::Kind::Clip ? "clip" : "sweep") + "\",\n";
  s += "  \"out\": " + json::quote(p.out) + ",\n  \"flurry\": " + json::quote(p.flurry) + ",\n";
  s += "  \"partition\": " + json::quote(p.partition) + ", \"time\": " + json::quote(p.time) +
       ", \"throttle\": " + std::to_string(p.throttle) +
       ", \"threads\": " + std::to_string(p.threads) + ",\n";
  if (p.kind == FarmPlan::Kind::Clip) {
    s += "  \"scene\": " + json::quote(p.scene) + ", \"width\": " + std::to_string(p.width) +
         ", \"height\": " + std::to_string(p.height) + ", \"seed\": " + std::to_string(p.seed) +
         ",\n  \"every\": " + json::exact(p.every) + ", \"fps\": " + json::exact(p.fps) +
         ", \"frames\": " + std::to_string(p.frames) + ",\n  \"chunks\": [";
    for (const FarmChunk& c : p.chunks)
      s += std::string(c.index ? "," : "") + "\n    {\"index\": " + std::to_string(c.index) +
           ", \"first\": " + std::to_string(c.first) + ", \"last\": " + std::to_string(c.last) +
           "}";
    s += "\n  ],\n  \"scripts\": [\"bake.sbatch\", \"render.sbatch\", \"encode.sbatch\"]\n}\n";
    return s;
  }
  s += "  \"sweep\": " + json::quote(p.sweep) + ", \"until\": " + json::exact(p.until) +
       ",\n  \"tasks\": [";
  for (const SweepTask& t : p.tasks)
    s += std::string(t.index ? "," : "") + "\n    {\"index\": " + std::to_string(t.index) +
         ", \"scene\": " + json::quote(t.scene) + ", \"method\": " + json::quote(t.method) +
         ", \"dt\": " + json::exact(t.dt) + ", \"seed\": " + std::to_string(t.seed) +
         ", \"dir\": " + json::quote(t.dir) + "}";
  s += "\n  ],\n  \"scripts\": [\"sweep.sbatch\", \"gather.sbatch\"]\n}\n";
  return s;
}

}  // namespace flurry::farm
