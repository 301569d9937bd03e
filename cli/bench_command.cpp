// `flurry bench accuracy SCENE [--methods LIST] [--dts LIST] [--until T] [--min-time S] [-o DIR]
//  [--no-plot]`
// `flurry bench stability SCENE [--methods LIST] [-o DIR] [--no-plot]`
// `flurry bench cloth [SCENE] [--sizes LIST] [--until T] [--min-time S] [-o DIR] [--no-plot]`
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "base/plural.h"
#include "cli/commands.h"
#include "cli/validators.h"
#include "json/json.h"
#include "scene/clip_checks.h"
#include "scene/cloth_sheet.h"
#include "scene/scene_loader.h"
#include "sim/simulation.h"
#include "study/accuracy_bench.h"
#include "study/cloth_bench.h"
#include "study/outputs.h"

namespace flurry::cli {
namespace {

namespace fs = std::filesystem;

constexpr std::array kQuickClothSizes{16, 32};
constexpr std::array kThoroughClothSizes{64, 128};

struct BenchOptions {
  std::string scene, out = "out/bench", methods;
  std::vector<double> dts;
  double until = 0, energyDt = 0;
  double minTime = 0.2;    // s: each point's runs repeated to this, their median wall time kept
  std::int64_t seed = -1;  // replaces the scene's (a sweep's seeds, docs/farm.md); -1: the scene's
  bool noPlot = false;
  // bench cloth: the sheets, n x n. 64 and 128 with their Newton references took more than 30
  // minutes, which a first try takes for a hang; --thorough asks for them.
  std::vector<int> sizes{kQuickClothSizes.begin(), kQuickClothSizes.end()};
  bool thorough = false;
};

bool parseMethods(const std::string& text, std::vector<sim::Method>& out) {
  out.clear();
  if (text.empty()) {
    out.assign(sim::kAllMethods.begin(), sim::kAllMethods.end());
    return true;
  }
  std::stringstream in(text);
  std::string name;
  while (std::getline(in, name, ',')) {
    auto m = sim::parseMethod(name);
    if (!m) {
      std::cerr << "flurry bench: unknown method '" << name
                << "' in --methods; valid: " << sim::methodList() << "\n";
      return false;
    }
    out.push_back(*m);
  }
  return !out.empty();
}

bool loadForBench(const BenchOptions& o, sim::Model& model, std::vector<sim::Method>& methods) {
  scene::LoadOptions options;
  if (o.seed >= 0) options.seed = std::uint64_t(o.seed);
  auto loaded = scene::loadSceneFile(o.scene, options);
  if (!loaded) {
    report(loaded.error(), "flurry bench");  // prefixed unless it names its file:line:col
    return false;
  }
  model = loaded->model;
  model.precision = sim::Precision::Double;  // accuracy studies: double storage
  if (o.until > 0) model.duration = o.until;
  if (!parseMethods(o.methods, methods)) return false;
  std::error_code ec;
  fs::create_directories(o.out, ec);
  if (ec) {
    std::cerr << "flurry bench: cannot create the output folder " << o.out << "\n";
    return false;
  }
  return true;
}

// The study's files written, then its charts; false (with the message) when a file was not
// written. A file error is reported as bad input (2), as bench always has.
bool writeAndPlot(const BenchOptions& o, const char* kind, const Status& written) {
  if (!written) {
    std::cerr << "flurry bench: " << written.error().message << "\n";
    return false;
  }
  if (o.noPlot) return true;
  if (const study::ChartRun chart = study::drawCharts(kind, o.out); !chart.drawn)
    std::cerr << "flurry bench: the charts were not drawn (" << chart.command
              << " failed; is python3-matplotlib installed?); the CSV and JSON are complete\n";
  return true;
}

// Each run steps from 0 to T: at least one step (a row of 0 steps is no run) and no more than
// one run takes, refused before the reference is computed; --until also at the scene's dt, as
// `flurry sim --until` (the reference follows the scene as finely as its dt or finer).
Status checkAccuracySpans(const BenchOptions& o, const sim::Model& model,
                          const std::vector<double>& dts) {
  const double T = model.duration;
  if (o.until > 0)
    if (Status ok = sim::checkStepCount("--until", T, model.dt); !ok)
      return badInput(o.scene + ": " + ok.error().message);
  for (double dt : dts)
    if (Status ok = scene::checkStepSpan(o.until > 0 ? "--until" : "duration", T, dt); !ok)
      return badInput("--dts " + json::number(dt) + ": " + ok.error().message);
  return {};
}

void printOrders(const study::AccuracyBench& bench) {
  for (const auto& [method, fit] : study::fittedOrders(bench)) {
    const std::string name(sim::methodName(method));
    if (fit)
      std::fprintf(stderr, "  %-17s fitted order %.3f over dt = %.4g..%.4g s (%s)\n", name.c_str(),
                   fit->order, fit->dtMin, fit->dtMax, counted(fit->points, "run").c_str());
    else
      std::fprintf(stderr, "  %-17s fitted order n/a\n", name.c_str());
  }
}

int runAccuracy(const BenchOptions& o) {
  sim::Model model;
  std::vector<sim::Method> methods;
  if (!loadForBench(o, model, methods)) return kBadInput;
  const std::vector<double> dts = o.dts.empty() ? study::defaultAccuracyDts(model.duration) : o.dts;
  if (Status ok = checkAccuracySpans(o, model, dts); !ok) return report(ok.error(), "flurry bench");
  const Result<study::CrossCheckedReference> reference =
      study::crossCheckedReference(model, o.scene);
  if (!reference) return report(reference.error(), "flurry bench");
  std::fprintf(stderr, "reference: dopri5 at 1e-12; fehlberg78 at 1e-13 differs by %.3g m\n",
               reference->difference);
  const study::AccuracyBench bench =
      study::runAccuracyBench(model, o.scene, methods, dts, *reference, o.minTime);
  printOrders(bench);
  if (!writeAndPlot(o, "accuracy", study::writeAccuracyBench(bench, o.out))) return kBadInput;
  std::fprintf(stderr, "flurry bench accuracy: %s; wrote %s/accuracy.csv, accuracy.json\n",
               counted(std::int64_t(methods.size() * dts.size()), "run").c_str(), o.out.c_str());
  return kOk;
}

int runStability(const BenchOptions& o) {
  sim::Model model;
  std::vector<sim::Method> methods;
  if (!loadForBench(o, model, methods)) return kBadInput;
  const study::StabilityBench bench = study::runStabilityBench(model, methods, o.energyDt);
  std::fprintf(stderr, "largest angular frequency of the linearised springs: %.6g rad/s\n",
               bench.omega);
  for (const study::StabilityRow& r : bench.rows)
    std::fprintf(
        stderr, "  %-17s max stable dt %-12s wh %-10s theory %s\n",
        std::string(sim::methodName(r.method)).c_str(),
        r.maxStableDt ? json::number(*r.maxStableDt).c_str() : "unbounded",
        r.maxStableDt && bench.omega > 0 ? json::number(*r.maxStableDt * bench.omega).c_str() : "-",
        study::theoryText(r.method).c_str());
  if (!writeAndPlot(o, "stability", study::writeStabilityBench(bench, o.out))) return kBadInput;
  std::fprintf(stderr, "flurry bench stability: wrote %s/stability.csv, energy.csv\n",
               o.out.c_str());
  return kOk;
}

// The cases: the scene given, else the bench sheet at each size.
bool clothCases(const BenchOptions& o, std::vector<study::ClothCase>& cases) {
  if (o.scene.empty()) {
    for (int n : o.sizes)
      cases.push_back({std::to_string(n) + "x" + std::to_string(n), scene::clothSheet(n), {}, {}});
    return true;
  }
  auto loaded = scene::loadSceneFile(o.scene);
  if (!loaded) {
    report(loaded.error(), "flurry bench");  // prefixed unless it names its file:line:col
    return false;
  }
  Result<study::ClothCase> c = study::clothCase(o.scene, loaded->model);
  if (!c) {
    report(c.error(), "flurry bench");
    return false;
  }
  cases.push_back(std::move(*c));
  return true;
}

// "1:05" for 65 s.
std::string minutes(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  char text[32];
  std::snprintf(text, sizeof text, "%ld:%02ld", s / 60, s % 60);
  return text;
}

// How far the study is: runs done of all, and an ETA. The case under way is projected from its
// references' time and its runs' mean so far; each later case from that projection scaled by
// its particles (a step costs about that). "Time so far / runs done", spreading the references'
// time over the runs, said 2:08 after 32x32's references where 0:14 was left; this says 0:06
// (the runs are repeated to --min-time, so a small case's runs all take about as long, and the
// last ones, Newton's, longer); scaling the first case's time for each setting said the same.
struct ClothClock {
  using Clock = std::chrono::steady_clock;
  Clock::time_point start = Clock::now(), caseStart = start, referencedAt = start;
  std::vector<double> particles;  // of each case, in order
  std::size_t current = 0, settings = 0;
  int doneRuns = 0, inCase = 0;

  static double seconds(Clock::time_point from, Clock::time_point to) {
    return std::chrono::duration<double>(to - from).count();
  }
  void starting(std::size_t index) {
    current = index, inCase = 0;
    caseStart = Clock::now();
  }
  void referenced() { referencedAt = Clock::now(); }
  std::string after() {
    ++doneRuns, ++inCase;
    const Clock::time_point now = Clock::now();
    const double perRun = seconds(referencedAt, now) / inCase;
    const double caseTotal = seconds(caseStart, referencedAt) + perRun * double(settings);
    double left = perRun * double(int(settings) - inCase);
    for (std::size_t k = current + 1; k < particles.size(); ++k)
      left += caseTotal * particles[k] / particles[current];
    return "[" + std::to_string(doneRuns) + "/" + std::to_string(particles.size() * settings) +
           ", " + minutes(seconds(start, now)) + " so far, ETA " + minutes(left) + "]";
  }
};  // What each case's references and runs say, as the study goes.
study::ClothProgress clothProgress(const std::vector<study::ClothCase>& cases) {
  study::ClothProgress p;
  const std::size_t settings = study::clothSettings().size();
  auto clock = std::make_shared<ClothClock>();
  for (const study::ClothCase& c : cases)
    clock->particles.push_back(double(c.model.positions.size()));
  clock->settings = settings;
  // study::runClothBench calls back with the cases of this vector, in order.
  p.starting = [clock, &cases](const study::ClothCase& c) {
    clock->starting(std::size_t(&c - cases.data()));
    std::fprintf(stderr,
                 "%s: %zu particles; the references first (Newton to %.0e m, Verlet at "
                 "dt/%d)\n",
                 c.name.c_str(), c.model.positions.size(), study::kConvergedTolerance,
                 study::kSmallDtDivisor);
  };
  p.referenced = [clock](const study::ClothCase& c) {
    clock->referenced();
    std::fprintf(stderr,
                 "%s: converged solve %.0f iterations a step, changes %.3g m at 1/10 the "
                 "tolerance; small-dt reference changes %.3g m at half its dt\n",
                 c.name.c_str(), c.refs.convergedIterations, c.refs.convergedCheck,
                 c.refs.smallDtCheck);
  };
  p.ran = [settings, clock](const study::ClothCase& c, const study::ClothRun& r) {
    std::fprintf(stderr,
                 "  %-22s %9.3f ms/step %7.1f it/step  %.3g m from converged, %.3g m "
                 "from small dt  %s\n",
                 r.setting.c_str(), r.msPerStep, r.iterationsPerStep, r.errorConverged,
                 r.errorSmallDt, clock->after().c_str());
    if (c.runs.size() < settings) return;  // the case is done after its last setting
    const std::string cheapest = study::cheapestWithin(c, study::kClothGoal);
    std::fprintf(stderr, "%s: cheapest within 1 mm of converged: %s\n", c.name.c_str(),
                 cheapest.empty() ? "none" : cheapest.c_str());
  };
  return p;
}

int runClothBench(BenchOptions o) {
  if (o.thorough) o.sizes.assign(kThoroughClothSizes.begin(), kThoroughClothSizes.end());
  std::vector<study::ClothCase> cases;
  if (!clothCases(o, cases)) return kBadInput;
  if (o.until <= 0) o.until = 1.0;
  std::error_code ec;
  fs::create_directories(o.out, ec);
  study::runClothBench(cases, o.until, o.minTime, clothProgress(cases));
  if (!writeAndPlot(o, "cloth", study::writeClothBench(cases, o.until, o.minTime, o.out)))
    return kBadInput;
  std::fprintf(stderr, "flurry bench cloth: wrote %s/cloth.csv, cloth.json\n", o.out.c_str());
  return kOk;
}

void addClothCommand(CLI::App* bench, const std::shared_ptr<BenchOptions>& o, int* exitCode) {
  CLI::App* cloth = bench->add_subcommand(
      "cloth", "Cloth solvers: ms a step against the error from the converged implicit Euler");
  cloth->add_option("scene", o->scene, "Scene file (.toml)")->default_str("the bench sheet");
  CLI::Option* sizes = cloth->add_option("--sizes", o->sizes, "Sheets n x n without a scene")
                           ->delimiter(',')
                           ->check(CLI::Range(4, 1024))
                           ->default_str("16,32: about a minute");
  cloth
      ->add_flag("--thorough", o->thorough,
                 "The sheets 64 and 128 (--sizes 64,128): past 30 minutes, the study's table in "
                 "docs/accuracy.md")
      ->excludes(sizes);
  cloth->add_option("--until", o->until, "Span in s")->check(positiveNumber())->default_str("1");
  cloth->add_option("--min-time", o->minTime, "Repeat each run to S seconds; report the median")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cloth->add_option("-o,--output,--out", o->out, "Output folder")->default_str("out/bench");
  cloth->add_flag("--no-plot", o->noPlot, "Write CSV and JSON only, no chart");
  cloth->callback([o, exitCode] { *exitCode = runClothBench(*o); });
}

}  // namespace

void addBenchCommand(CLI::App& app, int* exitCode) {
  CLI::App* bench = app.add_subcommand("bench", "Speed against accuracy: charts of the methods");
  bench->require_subcommand(1);
  auto o = std::make_shared<BenchOptions>();
  auto common = [&](CLI::App* cmd) {
    cmd->add_option("scene", o->scene, "Scene file (.toml); must have no colliders")->required();
    cmd->add_option("--methods", o->methods, "Comma-separated methods: " + sim::methodList())
        ->default_str("all");
    cmd->add_option("-o,--output,--out", o->out, "Output folder")->capture_default_str();
    cmd->add_flag("--no-plot", o->noPlot, "Write CSV and JSON only, no charts");
  };
  CLI::App* accuracy = bench->add_subcommand(
      "accuracy", "Error against a reference (odeint dopri5 at 1e-12) for each method and dt");
  common(accuracy);
  accuracy->add_option("--dts", o->dts, "Time steps in s")
      ->delimiter(',')
      ->check(positiveNumber())
      ->default_str("T/8 halving 8 times");
  accuracy->add_option("--seed", o->seed, "Seed for every random choice, replaces the scene's")
      ->check(nonNegativeNumber())
      ->default_str("the scene's");
  accuracy->add_option("--until", o->until, "End time T in s")
      ->check(positiveNumber())
      ->default_str("the scene's duration");
  accuracy
      ->add_option("--min-time", o->minTime,
                   "Repeat each run until its runs add up to S seconds; report the median")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  accuracy->callback([o, exitCode] { *exitCode = runAccuracy(*o); });
  CLI::App* stability = bench->add_subcommand(
      "stability", "Largest stable dt of each method (bisection to " +
                       json::number(study::kStabilityBisection * 100) + "%) and energy over time");
  common(stability);
  stability->add_option("--until", o->until, "Duration in s (at least 1000 steps are taken)")
      ->check(positiveNumber())
      ->default_str("the scene's duration");
  stability->add_option("--energy-dt", o->energyDt, "dt of the energy chart")
      ->check(positiveNumber())
      ->default_str("wh = 0.3");
  stability->callback([o, exitCode] { *exitCode = runStability(*o); });
  addClothCommand(bench, o, exitCode);
}

}  // namespace flurry::cli
