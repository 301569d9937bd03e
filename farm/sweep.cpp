// A sweep's TOML file (docs/farm.md, "Sweeps on Slurm") becomes one task per (scene, method, dt,
// seed), and `flurry farm gather` joins the tasks' accuracy.csv into OUT/sweep.csv.
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "farm/plan.h"
#include "io/output_file.h"
#include "scene/clip_checks.h"
#include "scene/scene_loader.h"
#include "scene/toml_reader.h"  // the scene loader's checked table reader: the same errors
#include "sim/method.h"

namespace flurry::farm {
namespace {

namespace fs = std::filesystem;
using scene::fail;
using scene::quoted;
using scene::TableReader;

// The most runs one sweep submits: Slurm's default MaxArraySize is 1001 (indices 0-1000).
constexpr std::size_t kMaxTasks = 1000;

const toml::array& nonEmptyArray(TableReader& r, std::string_view key, const std::string& example) {
  const toml::node* n = r.node(key);
  if (!n) r.missing(key, ", an array, e.g. " + std::string(key) + " = " + example);
  const toml::array* a = n->as_array();
  if (!a || a->empty())
    fail(*n,
         quoted(key) + " must be a non-empty array, e.g. " + std::string(key) + " = " + example);
  return *a;
}

// A scene of the sweep as `flurry bench accuracy` will load it: its seed (the runs' without
// 'seeds') and its duration (the span each run simulates without 'until').
struct SweepScene {
  std::string path;
  std::int64_t seed = 0;
  double duration = 0;
};

// farm.json keeps numbers as JSON doubles: a seed past 2^53 would not read back as written.
constexpr std::int64_t kMaxSeed = std::int64_t(1) << 53;

// The scenes, each loaded (an error in one is reported at its own key), relative to the sweep.
// bench accuracy's reference solver refuses emitters and colliders (study/accuracy.cpp): they
// are refused here, before any run is submitted that would fail.
std::vector<SweepScene> readScenes(TableReader& r, const fs::path& folder) {
  std::vector<SweepScene> out;
  for (const toml::node& e : nonEmptyArray(r, "scenes", "[\"../scenes/oscillator.toml\"]")) {
    if (!e.is_string()) fail(e, "'scenes' must hold scene file names (strings)");
    const fs::path path = (folder / *e.value<std::string>()).lexically_normal();
    scene::LoadResult loaded = scene::loadSceneFile(path.string());
    if (!loaded) fail(e, "scene " + path.string() + " does not load: " + loaded.error().text());
    const sim::Model& m = loaded->model;
    if (!m.emitters.empty() || !m.colliders.empty())
      fail(e, "scene " + path.string() + " has " +
                  (m.emitters.empty() ? "[[collider]] tables: the accuracy study's reference "
                                        "solver cannot follow contact constraints"
                                      : "[[emitter]] tables: the accuracy study's reference "
                                        "solver follows a fixed set of particles") +
                  " (`flurry bench accuracy` refuses it); remove them or the scene");
    if (m.seed > std::uint64_t(kMaxSeed))
      fail(e, "scene " + path.string() + "'s seed " + std::to_string(m.seed) +
                  " is past 2^53, which farm.json cannot keep; give 'seeds'");
    out.push_back(
        {fs::absolute(path).lexically_normal().string(), std::int64_t(m.seed), m.duration});
  }
  return out;
}

std::vector<std::string> readMethods(TableReader& r) {
  std::vector<std::string> out;
  for (const toml::node& e : nonEmptyArray(r, "methods", "[\"symplectic_euler\", \"rk4\"]")) {
    const std::optional<std::string> name = e.value<std::string>();
    if (!e.is_string() || !sim::parseMethod(*name))
      fail(e, "'methods' holds integrator names; valid: " + sim::methodList());
    out.push_back(*name);
  }
  return out;
}

// The time steps, each giving every scene a run of 1 to kMaxSteps steps over its span (until,
// or the scene's duration): at dt = 1e-300 a run would never end, at a dt past the span it
// would take no step. scene::checkStepSpan is the check `flurry bench accuracy` makes of each
// run, so a sweep is refused at plan time exactly where its runs would fail.
std::vector<double> readDts(TableReader& r, const std::vector<SweepScene>& scenes, double until) {
  std::vector<double> out;
  for (const toml::node& e : nonEmptyArray(r, "dts", "[0.01, 0.005]")) {
    const std::optional<double> v = e.value<double>();
    if (!e.is_number() || !v || !(*v > 0) || !std::isfinite(*v))
      fail(e, "'dts' holds time steps in s, each > 0");
    for (const SweepScene& s : scenes) {
      const double span = until > 0 ? until : s.duration;
      if (Status ok = scene::checkStepSpan(until > 0 ? "until" : "duration", span, *v); !ok)
        fail(e, ok.error().message + " (scene " + s.path + ")");
    }
    out.push_back(*v);
  }
  return out;
}

// The seeds; without the key, none: each scene's own seed is its runs' (docs/farm.md).
std::vector<std::int64_t> readSeeds(TableReader& r) {
  if (!r.node("seeds")) return {};  // node(), not has(): a key asked for is a valid one
  std::vector<std::int64_t> out;
  for (const toml::node& e : nonEmptyArray(r, "seeds", "[1, 2, 3]")) {
    if (!e.is_integer() || *e.value<std::int64_t>() < 0 || *e.value<std::int64_t>() > kMaxSeed)
      fail(e, "'seeds' holds whole numbers from 0 to 2^53 (9007199254740992)");
    out.push_back(*e.value<std::int64_t>());
  }
  return out;
}

void readSweep(const toml::table& root, const fs::path& folder, FarmPlan& p) {
  TableReader top(root, "");
  const std::vector<SweepScene> scenes = readScenes(top, folder);
  const std::vector<std::string> methods = readMethods(top);
  // Read before the dts, whose step counts it sets; toml++ keeps the keys' places either way.
  if (top.node("until")) p.until = top.number("until", std::nullopt, 0, scene::kInf, true, "s");
  const std::vector<double> dts = readDts(top, scenes, p.until);
  const std::vector<std::int64_t> seeds = readSeeds(top);
  top.finish();
  for (const SweepScene& s : scenes)
    for (const std::string& m : methods)
      for (double dt : dts)
        for (std::int64_t seed : seeds.empty() ? std::vector<std::int64_t>{s.seed} : seeds) {
          const int index = int(p.tasks.size());
          char dir[32];
          std::snprintf(dir, sizeof dir, "sweep/task_%04d", index);
          p.tasks.push_back({index, s.path, m, dir, dt, seed});
        }
  if (p.tasks.size() > kMaxTasks)
    fail(root.source(), std::to_string(p.tasks.size()) +
                            " runs (scenes x methods x dts x seeds) are more than one array "
                            "takes (1000); split the sweep");
}

}  // namespace

Status readSweepFile(const std::string& path, FarmPlan& p) {
  if (Status ok = checkRegularFile(path, "sweep file (TOML: scenes, methods, dts)"); !ok) return ok;
  Result<std::vector<unsigned char>> bytes = io::readFile(path);
  if (!bytes) return bytes.error();
  const std::string text(bytes->begin(), bytes->end());
  p.kind = FarmPlan::Kind::Sweep;
  try {  // toml++ and the checked reader report by throwing; here, once, that becomes the Result
    const toml::table root = toml::parse(text, std::string_view(path));
    readSweep(root, fs::path(path).parent_path(), p);
  } catch (const toml::parse_error& e) {
    const toml::source_position at = e.source().begin;
    return badInput(std::string(e.description()),
                    SourceLocation{path, int(at.line), int(at.column)});
  } catch (const scene::SceneError& e) {
    return badInput(e.message, SourceLocation{path, e.line, e.column});
  }
  p.sweep = fs::absolute(path).lexically_normal().string();
  return {};
}

}  // namespace flurry::farm
