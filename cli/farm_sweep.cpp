// A sweep's TOML file (docs/farm.md, "Sweeps on Slurm") becomes one task per (scene, method, dt,
// seed), and `flurry farm gather` joins the tasks' accuracy.csv into OUT/sweep.csv.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli/farm_plan.h"
#include "io/output_file.h"
#include "scene/scene_loader.h"
#include "scene/scene_reader.h"  // the scene loader's checked table reader: the same errors
#include "sim/method.h"

namespace flurry::cli {
namespace {

namespace fs = std::filesystem;
using scene::detail::fail;
using scene::detail::quoted;
using scene::detail::Reader;

// The most runs one sweep submits: Slurm's default MaxArraySize is 1001 (indices 0-1000).
constexpr std::size_t kMaxTasks = 1000;

const toml::array& nonEmptyArray(Reader& r, std::string_view key, const std::string& example) {
  const toml::node* n = r.node(key);
  if (!n) r.missing(key, ", an array, e.g. " + std::string(key) + " = " + example);
  const toml::array* a = n->as_array();
  if (!a || a->empty())
    fail(*n,
         quoted(key) + " must be a non-empty array, e.g. " + std::string(key) + " = " + example);
  return *a;
}

// The scenes, each loaded (an error in one is reported at its own key), relative to the sweep.
std::vector<std::string> readScenes(Reader& r, const fs::path& folder) {
  std::vector<std::string> out;
  for (const toml::node& e : nonEmptyArray(r, "scenes", "[\"../scenes/oscillator.toml\"]")) {
    if (!e.is_string()) fail(e, "'scenes' must hold scene file names (strings)");
    const fs::path path = (folder / *e.value<std::string>()).lexically_normal();
    scene::LoadResult loaded = scene::loadSceneFile(path.string());
    if (!loaded) fail(e, "scene " + path.string() + " does not load: " + loaded.error().text());
    out.push_back(fs::absolute(path).lexically_normal().string());
  }
  return out;
}

std::vector<std::string> readMethods(Reader& r) {
  std::vector<std::string> out;
  for (const toml::node& e : nonEmptyArray(r, "methods", "[\"symplectic_euler\", \"rk4\"]")) {
    const std::optional<std::string> name = e.value<std::string>();
    if (!e.is_string() || !sim::parseMethod(*name))
      fail(e, "'methods' holds integrator names; valid: " + sim::methodList());
    out.push_back(*name);
  }
  return out;
}

std::vector<double> readDts(Reader& r) {
  std::vector<double> out;
  for (const toml::node& e : nonEmptyArray(r, "dts", "[0.01, 0.005]")) {
    const std::optional<double> v = e.value<double>();
    if (!e.is_number() || !v || !(*v > 0) || !std::isfinite(*v))
      fail(e, "'dts' holds time steps in s, each > 0");
    out.push_back(*v);
  }
  return out;
}

// The seeds; without the key, the one each scene gives (-1 here: bench's --seed not passed).
std::vector<std::int64_t> readSeeds(Reader& r) {
  if (!r.node("seeds")) return {-1};  // node(), not has(): a key asked for is a valid one
  std::vector<std::int64_t> out;
  for (const toml::node& e : nonEmptyArray(r, "seeds", "[1, 2, 3]")) {
    if (!e.is_integer() || *e.value<std::int64_t>() < 0)
      fail(e, "'seeds' holds whole numbers >= 0");
    out.push_back(*e.value<std::int64_t>());
  }
  return out;
}

void readSweep(const toml::table& root, const fs::path& folder, FarmPlan& p) {
  Reader top(root, "");
  const std::vector<std::string> scenes = readScenes(top, folder);
  const std::vector<std::string> methods = readMethods(top);
  const std::vector<double> dts = readDts(top);
  const std::vector<std::int64_t> seeds = readSeeds(top);
  if (top.node("until"))
    p.until = top.number("until", std::nullopt, 0, scene::detail::kInf, true, "s");
  top.finish();
  for (const std::string& s : scenes)
    for (const std::string& m : methods)
      for (double dt : dts)
        for (std::int64_t seed : seeds) {
          const int index = int(p.tasks.size());
          char dir[32];
          std::snprintf(dir, sizeof dir, "sweep/task_%04d", index);
          p.tasks.push_back({index, s, m, dir, dt, seed});
        }
  if (p.tasks.size() > kMaxTasks)
    fail(root.source(), std::to_string(p.tasks.size()) +
                            " runs (scenes x methods x dts x seeds) are more than one array "
                            "takes (1000); split the sweep");
}

}  // namespace

Status readSweepFile(const std::string& path, FarmPlan& p) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    return badInput("cannot open the sweep file; give a TOML file with scenes, methods, dts",
                    SourceLocation{path});
  std::stringstream text;
  text << in.rdbuf();
  p.kind = FarmPlan::Kind::Sweep;
  try {  // toml++ and the checked reader report by throwing; here, once, that becomes the Result
    const toml::table root = toml::parse(text.str(), std::string_view(path));
    readSweep(root, fs::path(path).parent_path(), p);
  } catch (const toml::parse_error& e) {
    const toml::source_position at = e.source().begin;
    return badInput(std::string(e.description()),
                    SourceLocation{path, int(at.line), int(at.column)});
  } catch (const scene::detail::SceneError& e) {
    return badInput(e.message, SourceLocation{path, e.line, e.column});
  }
  p.sweep = fs::absolute(path).lexically_normal().string();
  return {};
}

}  // namespace flurry::cli
