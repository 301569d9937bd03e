// `flurry bench accuracy SCENE [--methods LIST] [--dts LIST] [--until T] [--min-time S] [-o DIR]
//  [--no-plot]`
// `flurry bench stability SCENE [--methods LIST] [-o DIR] [--no-plot]`
// `flurry bench cloth [SCENE] [--sizes LIST] [--until T] [--min-time S] [-o DIR] [--no-plot]`
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "cli/commands.h"
#include "cli/validators.h"
#include "io/output_file.h"
#include "json/json.h"
#include "scene/clip_checks.h"
#include "scene/cloth_sheet.h"
#include "scene/scene_loader.h"
#include "sim/simulation.h"
#include "study/accuracy.h"
#include "study/charts.h"
#include "study/cloth_bench.h"

namespace flurry::cli {
namespace {

namespace fs = std::filesystem;

struct BenchOptions {
  std::string scene, out = "out/bench", methods;
  std::vector<double> dts;
  double until = 0, energyDt = 0;
  double minTime = 0.2;    // s: each point's runs repeated to this, their median wall time kept
  std::int64_t seed = -1;  // replaces the scene's (a sweep's seeds, docs/farm.md); -1: the scene's
  bool noPlot = false;
  std::vector<int> sizes{64, 128};  // bench cloth: the sheets, n x n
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
    std::cerr << loaded.error().text() << "\n";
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

// Writes text to DIR/name through a temporary; false with a message on failure.
bool writeText(const std::string& dir, const std::string& name, const std::string& text) {
  io::OutputFile f((fs::path(dir) / name).string());
  if (f.ok()) std::fputs(text.c_str(), f.file());
  if (Status written = f.commit(); !written) {
    std::cerr << "flurry bench: " << written.error().message << "\n";
    return false;
  }
  return true;
}

void plot(const BenchOptions& o, const char* kind) {
  if (o.noPlot) return;
  if (const study::ChartRun chart = study::drawCharts(kind, o.out); !chart.drawn)
    std::cerr << "flurry bench: the charts were not drawn (" << chart.command
              << " failed; is python3-matplotlib installed?); the CSV and JSON are complete\n";
}

using RunsByMethod = std::map<sim::Method, std::vector<study::Run>>;

std::string runsCsv(const RunsByMethod& byMethod) {
  std::string csv =
      "method,dt,steps,force_evals,work,wall_s,repetitions,error_final,error_l2,blew_up\n";
  for (const auto& [method, runs] : byMethod)
    for (const study::Run& r : runs) {
      char line[512];
      std::snprintf(
          line, sizeof line, "%s,%.17g,%" PRId64 ",%" PRId64 ",%" PRId64 ",%.6g,%d,%.9g,%.9g,%d\n",
          std::string(sim::methodName(method)).c_str(), r.dt, r.steps, r.forceEvals, r.work,
          r.wallSeconds, r.repetitions, r.errorFinal, r.errorL2, r.blewUp ? 1 : 0);
      csv += line;
    }
  return csv;
}

std::string runsJson(const RunsByMethod& byMethod) {
  std::string json;
  for (const auto& [method, runs] : byMethod)
    for (const study::Run& r : runs)
      json += std::string(json.empty() ? "" : ",\n") + "    {\"method\": \"" +
              std::string(sim::methodName(method)) + "\", \"dt\": " + json::number(r.dt) +
              ", \"steps\": " + std::to_string(r.steps) +
              ", \"force_evals\": " + std::to_string(r.forceEvals) +
              ", \"work\": " + std::to_string(r.work) +
              ", \"wall_s\": " + json::number(r.wallSeconds) +
              ", \"repetitions\": " + std::to_string(r.repetitions) +
              ", \"error_final\": " + json::number(r.errorFinal) +
              ", \"error_l2\": " + json::number(r.errorL2) +
              ", \"blew_up\": " + (r.blewUp ? "true" : "false") + "}";
  return json;
}

// "methods" and "orders" (each fitted order with the dt range and count of the runs fitted), and
// the orders on stderr.
std::string ordersJson(const RunsByMethod& byMethod, double size) {
  std::string orders, names;
  for (const auto& [method, runs] : byMethod) {
    const std::string name(sim::methodName(method));
    names += std::string(names.empty() ? "" : ", ") + "\"" + name + "\"";
    const auto fit = study::fittedOrder(runs, size);
    orders += std::string(orders.empty() ? "" : ", ") + "\"" + name + "\": ";
    orders += fit ? "{\"order\": " + json::number(fit->order) +
                        ", \"dt_min\": " + json::number(fit->dtMin) +
                        ", \"dt_max\": " + json::number(fit->dtMax) +
                        ", \"points\": " + std::to_string(fit->points) + "}"
                  : "null";
    if (fit)
      std::fprintf(stderr, "  %-17s fitted order %.3f over dt = %.4g..%.4g s (%d runs)\n",
                   name.c_str(), fit->order, fit->dtMin, fit->dtMax, fit->points);
    else
      std::fprintf(stderr, "  %-17s fitted order n/a\n", name.c_str());
  }
  return "  \"methods\": [" + names + "],\n  \"orders\": {" + orders + "},\n";
}

// The reference at T/8 multiples (dopri5 at 1e-12) and how far fehlberg78 at 1e-13 is from it.
Result<double> crossCheckedReference(const BenchOptions& o, const sim::Model& model,
                                     study::Trajectory& reference) {
  std::vector<double> times;
  for (int k = 1; k <= 8; ++k) times.push_back(model.duration * k / 8);
  if (Status ok = study::referenceTrajectory(model, times, study::ReferenceStepper::DormandPrince5,
                                             1e-12, reference);
      !ok)
    return badInput(ok.error().message, SourceLocation{o.scene});
  study::Trajectory check;  // the same scene passed above: the cross-check cannot be refused
  (void)study::referenceTrajectory(model, times, study::ReferenceStepper::Fehlberg78, 1e-13, check);
  const double difference = study::maxDifference(reference, check);
  std::fprintf(stderr, "reference: dopri5 at 1e-12; fehlberg78 at 1e-13 differs by %.3g m\n",
               difference);
  return difference;
}

int runAccuracy(const BenchOptions& o) {
  sim::Model model;
  std::vector<sim::Method> methods;
  if (!loadForBench(o, model, methods)) return kBadInput;
  const double T = model.duration;
  // Samples at T/8 multiples; default dts T/8 ... T/2048, each a divisor of the sample spacing.
  std::vector<double> dts = o.dts;
  if (dts.empty())
    for (int j = 0; j < 9; ++j) dts.push_back(T / 8 / std::pow(2.0, j));
  // Each run steps from 0 to T: at least one step (a row of 0 steps is no run) and no more than
  // one run takes, refused before the reference is computed; --until also at the scene's dt, as
  // `flurry sim --until` (the reference follows the scene as finely as its dt or finer).
  if (o.until > 0)
    if (Status ok = sim::checkStepCount("--until", T, model.dt); !ok)
      return report(badInput(o.scene + ": " + ok.error().message), "flurry bench");
  for (double dt : dts)
    if (Status ok = scene::checkStepSpan(o.until > 0 ? "--until" : "duration", T, dt); !ok)
      return report(badInput("--dts " + json::number(dt) + ": " + ok.error().message),
                    "flurry bench");
  study::Trajectory reference;
  const Result<double> crossCheck = crossCheckedReference(o, model, reference);
  if (!crossCheck) return report(crossCheck.error(), "flurry bench");
  std::map<sim::Method, std::vector<study::Run>> byMethod;
  for (sim::Method method : methods)
    for (double dt : dts)
      byMethod[method].push_back(study::runAgainst(model, method, dt, reference, o.minTime));
  const std::string json =
      "{\n  \"scene\": " + json::quote(o.scene) + ",\n  \"until\": " + json::number(T) +
      ",\n  \"min_time_s\": " + json::number(o.minTime) +
      ",\n  \"reference\": {\"stepper\": \"runge_kutta_dopri5\", \"tolerance\": 1e-12, "
      "\"cross_check\": {\"stepper\": \"runge_kutta_fehlberg78\", \"tolerance\": 1e-13, "
      "\"max_difference\": " +
      json::number(*crossCheck) + "}},\n" + ordersJson(byMethod, study::sceneSize(model)) +
      "  \"runs\": [\n" + runsJson(byMethod) + "\n  ]\n}\n";
  const std::string csv = runsCsv(byMethod);
  if (!writeText(o.out, "accuracy.csv", csv) || !writeText(o.out, "accuracy.json", json))
    return kBadInput;
  plot(o, "accuracy");
  std::fprintf(stderr, "flurry bench accuracy: %zu runs; wrote %s/accuracy.csv, accuracy.json\n",
               methods.size() * dts.size(), o.out.c_str());
  return kOk;
}

int runStability(const BenchOptions& o) {
  sim::Model model;
  std::vector<sim::Method> methods;
  if (!loadForBench(o, model, methods)) return kBadInput;
  const double omega = study::maxAngularFrequency(model);
  const double start = omega > 0 ? 0.5 / omega : model.dt;
  const double ceiling = omega > 0 ? 1e4 / omega : model.dt * 1e6;
  std::string csv = "method,max_stable_dt,omega,omega_h,theory_omega_h,theory\n";
  std::fprintf(stderr, "largest angular frequency of the linearised springs: %.6g rad/s\n", omega);
  for (sim::Method method : methods) {
    auto dt = study::maxStableDt(model, method, start, ceiling, 0.001, 1000);
    auto theory = study::theoreticalLimit(method);
    char line[512];
    std::snprintf(line, sizeof line, "%s,%s,%.9g,%s,%s,%s\n",
                  std::string(sim::methodName(method)).c_str(),
                  dt ? json::number(*dt).c_str() : "inf", omega,
                  dt && omega > 0 ? json::number(*dt * omega).c_str() : "",
                  theory ? json::number(*theory).c_str() : "", study::theoryText(method).c_str());
    csv += line;
    std::fprintf(stderr, "  %-17s max stable dt %-12s wh %-10s theory %s\n",
                 std::string(sim::methodName(method)).c_str(),
                 dt ? json::number(*dt).c_str() : "unbounded",
                 dt && omega > 0 ? json::number(*dt * omega).c_str() : "-",
                 study::theoryText(method).c_str());
  }
  // Energy over time for every method at one common dt: wh = 0.3 where w is known.
  const double common = o.energyDt > 0 ? o.energyDt : omega > 0 ? 0.3 / omega : model.dt;
  std::string energy = "method,dt,time,energy\n";
  const std::int64_t steps = std::max<std::int64_t>(200, sim::stepsToReach(model.duration, common));
  for (sim::Method method : methods) {
    sim::Model m = model;
    m.method = method;
    m.dt = common;
    auto s = sim::Simulation::create(m);
    const std::int64_t every = std::max<std::int64_t>(1, steps / 400);
    for (std::int64_t i = 0; i <= steps; ++i) {
      if (i % every == 0) {
        char line[256];
        std::snprintf(line, sizeof line, "%s,%.9g,%.9g,%.9g\n",
                      std::string(sim::methodName(method)).c_str(), common, s->time(), s->energy());
        energy += line;
      }
      if (i < steps) s->step();
      if (!std::isfinite(s->energy())) break;
    }
  }
  if (!writeText(o.out, "stability.csv", csv) || !writeText(o.out, "energy.csv", energy))
    return kBadInput;
  plot(o, "stability");
  std::fprintf(stderr, "flurry bench stability: wrote %s/stability.csv, energy.csv\n",
               o.out.c_str());
  return kOk;
}

// bench cloth: the converged implicit Euler solution (Newton to a step of 1e-11 m, checked
// against 1e-12 m) and a small-dt reference (velocity Verlet at dt/256,
// checked against dt/512: the motion the implicit Euler step approximates).
constexpr double kConvergedTolerance = 1e-11;  // m
constexpr int kSmallDtDivisor = 256;

struct ClothReferences {
  std::vector<sim::Vec3> converged, smallDt;
  double convergedCheck = 0, smallDtCheck = 0;  // m: against the tighter solve, the half dt
  double convergedIterations = 0;               // a step
};

ClothReferences clothReferences(const sim::Model& model, double until) {
  ClothReferences r;
  r.converged = study::positionsAfter(study::convergedSetting(model, kConvergedTolerance), until,
                                      nullptr, &r.convergedIterations);
  r.convergedCheck = study::maxDistance(
      r.converged,
      study::positionsAfter(study::convergedSetting(model, kConvergedTolerance / 10), until));
  sim::Model m = model;
  m.method = sim::Method::Verlet;
  m.precision = sim::Precision::Double;
  m.dt = model.dt / kSmallDtDivisor;
  r.smallDt = study::positionsAfter(m, until);
  m.dt /= 2;
  r.smallDtCheck = study::maxDistance(r.smallDt, study::positionsAfter(m, until));
  return r;
}

struct ClothCase {
  std::string name;  // "64x64", or the scene file
  sim::Model model;
  ClothReferences refs;
  std::vector<study::ClothRun> runs;
};

// Issue 19's goal: within 1 mm of the converged solution after the run.
constexpr double kClothGoal = 1e-3;  // m

// The setting with the fewest ms a step among those within `goal` of the converged solution
// ("" if none): what a scene asking for that accuracy should use.
std::string cheapestWithin(const ClothCase& c, double goal) {
  const study::ClothRun* best = nullptr;
  for (const auto& r : c.runs)
    if (r.errorConverged <= goal && (!best || r.msPerStep < best->msPerStep)) best = &r;
  return best ? best->setting : "";
}

std::string clothCsv(const std::vector<ClothCase>& cases) {
  std::string csv =
      "case,particles,setting,ms_per_step,time_vs_local_global_2,repetitions,iterations_per_step,"
      "error_converged_m,error_small_dt_m,max_strain\n";
  for (const ClothCase& c : cases) {
    double baseline = 0;
    for (const auto& r : c.runs)
      if (r.setting == "local_global_2") baseline = r.msPerStep;
    for (const auto& r : c.runs) {
      char line[512];
      std::snprintf(line, sizeof line, "%s,%zu,%s,%.6g,%.4g,%d,%.4g,%.6g,%.6g,%.6g\n",
                    c.name.c_str(), c.model.particleCount(), r.setting.c_str(), r.msPerStep,
                    baseline > 0 ? r.msPerStep / baseline : 0.0, r.repetitions, r.iterationsPerStep,
                    r.errorConverged, r.errorSmallDt, r.maxStrain);
      csv += line;
    }
  }
  return csv;
}

std::string clothJson(const BenchOptions& o, const std::vector<ClothCase>& cases) {
  std::string json = "{\n  \"until\": " + json::number(o.until) +
                     ",\n  \"min_time_s\": " + json::number(o.minTime) + ",\n  \"cases\": [";
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const ClothCase& c = cases[k];
    json += std::string(k ? "," : "") + "\n    {\"case\": \"" + c.name +
            "\", \"particles\": " + std::to_string(c.model.particleCount()) +
            ", \"dt\": " + json::number(c.model.dt) + ",\n     \"cheapest_within_1mm\": \"" +
            cheapestWithin(c, kClothGoal) + "\"" +
            ",\n     \"converged\": {\"solver\": \"newton\", \"tolerance_m\": " +
            json::number(kConvergedTolerance) +
            ", \"iterations_per_step\": " + json::number(c.refs.convergedIterations) +
            ", \"change_at_tolerance_over_10_m\": " + json::number(c.refs.convergedCheck) +
            "},\n     \"small_dt\": {\"method\": \"verlet\", \"dt\": " +
            json::number(c.model.dt / kSmallDtDivisor) +
            ", \"change_at_half_dt_m\": " + json::number(c.refs.smallDtCheck) +
            "},\n     \"runs\": [";
    for (std::size_t i = 0; i < c.runs.size(); ++i) {
      const auto& r = c.runs[i];
      json += std::string(i ? "," : "") + "\n       {\"setting\": \"" + r.setting +
              "\", \"ms_per_step\": " + json::number(r.msPerStep) +
              ", \"repetitions\": " + std::to_string(r.repetitions) +
              ", \"iterations_per_step\": " + json::number(r.iterationsPerStep) +
              ", \"error_converged_m\": " + json::number(r.errorConverged) +
              ", \"error_small_dt_m\": " + json::number(r.errorSmallDt) +
              ", \"max_strain\": " + json::number(r.maxStrain) + "}";
    }
    json += "]}";
  }
  return json + "\n  ]\n}\n";
}

// The cases: the scene given, else the bench sheet at each size.
bool clothCases(const BenchOptions& o, std::vector<ClothCase>& cases) {
  if (o.scene.empty()) {
    for (int n : o.sizes)
      cases.push_back({std::to_string(n) + "x" + std::to_string(n), scene::clothSheet(n), {}, {}});
    return true;
  }
  auto loaded = scene::loadSceneFile(o.scene);
  if (!loaded) {
    std::cerr << loaded.error().text() << "\n";
    return false;
  }
  // Newton, the converged reference, takes contact as a projection after the step, while plain
  // and Chebyshev local/global hold it inside theirs: their steps would not be the same step.
  if (!loaded->model.colliders.empty()) {
    std::cerr << o.scene
              << ": the converged reference (Newton) cannot follow contact, which local/global "
                 "holds inside its solve: remove the [[collider]] tables for bench cloth\n";
    return false;
  }
  cases.push_back({o.scene, loaded->model, {}, {}});
  return true;
}

int runClothBench(BenchOptions o) {
  std::vector<ClothCase> cases;
  if (!clothCases(o, cases)) return kBadInput;
  if (o.until <= 0) o.until = 1.0;
  std::error_code ec;
  fs::create_directories(o.out, ec);
  for (ClothCase& c : cases) {
    c.refs = clothReferences(c.model, o.until);
    std::fprintf(stderr,
                 "%s: converged solve %.0f iterations a step, changes %.3g m at 1/10 the "
                 "tolerance; small-dt reference changes %.3g m at half its dt\n",
                 c.name.c_str(), c.refs.convergedIterations, c.refs.convergedCheck,
                 c.refs.smallDtCheck);
    for (const auto& setting : study::clothSettings()) {
      c.runs.push_back(
          study::runCloth(c.model, setting, o.until, c.refs.converged, c.refs.smallDt, o.minTime));
      const auto& r = c.runs.back();
      std::fprintf(stderr,
                   "  %-22s %9.3f ms/step %7.1f it/step  %.3g m from converged, %.3g m "
                   "from small dt\n",
                   r.setting.c_str(), r.msPerStep, r.iterationsPerStep, r.errorConverged,
                   r.errorSmallDt);
    }
    const std::string cheapest = cheapestWithin(c, kClothGoal);
    std::fprintf(stderr, "%s: cheapest within 1 mm of converged: %s\n", c.name.c_str(),
                 cheapest.empty() ? "none" : cheapest.c_str());
  }
  if (!writeText(o.out, "cloth.csv", clothCsv(cases)) ||
      !writeText(o.out, "cloth.json", clothJson(o, cases)))
    return kBadInput;
  plot(o, "cloth");
  std::fprintf(stderr, "flurry bench cloth: wrote %s/cloth.csv, cloth.json\n", o.out.c_str());
  return kOk;
}

void addClothCommand(CLI::App* bench, const std::shared_ptr<BenchOptions>& o, int* exitCode) {
  CLI::App* cloth = bench->add_subcommand(
      "cloth", "Cloth solvers: ms a step against the error from the converged implicit Euler");
  cloth->add_option("scene", o->scene, "Scene file (.toml)")->default_str("the bench sheet");
  cloth->add_option("--sizes", o->sizes, "Sheets n x n without a scene")
      ->delimiter(',')
      ->check(CLI::Range(4, 1024))
      ->default_str("64,128");
  cloth->add_option("--until", o->until, "Span in s")->check(positiveNumber())->default_str("1");
  cloth->add_option("--min-time", o->minTime, "Repeat each run to S seconds; report the median")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cloth->add_option("-o,--out", o->out, "Output folder")->default_str("out/bench");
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
    cmd->add_option("-o,--out", o->out, "Output folder")->capture_default_str();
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
      "stability", "Largest stable dt of each method (bisection to 1%) and energy over time");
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
