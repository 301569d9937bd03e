// `flurry regress SUITE.toml [--goldens DIR] [--report DIR] [--update[=missing|all]]
//  [--filter GLOB] [--jobs N] [--gl B] [--strict] [-q]`: every case's frames drawn and compared
// with their goldens; report.html, results.json and junit.xml in the report folder. Exit codes
// (regress/verdict.h): 0 all pass (warnings too, unless --strict), 1 warnings with --strict,
// 2 a bad suite or option, 4 a case could not run, 5 regressions.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <deque>
#include <filesystem>
#include <functional>
#include <future>
#include <iostream>
#include <memory>

#include "cli/commands.h"
#include "cli/interrupt.h"
#include "cli/validators.h"
#include "io/output_file.h"
#include "pipeline/regress_frames.h"
#include "regress/golden.h"
#include "regress/judge.h"
#include "regress/report.h"

namespace flurry::cli {
namespace {

namespace fs = std::filesystem;

constexpr int kCouldNotRun = regress::kSuiteCouldNotRun;  // 4, as compare's unreadable input
static_assert(kCouldNotRun == exitCode(ErrorKind::Unreadable));

struct RegressOptions {
  std::string suite, goldens, report, update = "none", filter, gl = "auto";
  int jobs = 1;
  bool quiet = false, strict = false;
};

// What every frame is judged with, and the options.
struct RunContext {
  const RegressOptions* o = nullptr;
  regress::JudgeContext judge;
};

std::string glString(render::GlContext& context, GLenum name) {
  const GLubyte* s = context.gl().GetString(name);
  return s ? reinterpret_cast<const char*>(s) : "unknown";
}

void printResult(const RegressOptions& o, const regress::FrameResult& r) {
  if (o.quiet && r.verdict == regress::Verdict::Pass) return;
  std::printf("%-16s %s: %s\n", regress::verdictName(r.verdict), r.name.c_str(), r.why.c_str());
  std::fflush(stdout);
}

// A case that could not run, named, with the reason.
void caseFailed(const regress::Case& c, const Error& e, std::vector<regress::FrameResult>& out) {
  regress::FrameResult r = regress::caseCouldNotRun(c, e);
  if (e.kind != ErrorKind::Interrupted)  // the run's end says it once
    std::cerr << "flurry regress: case '" << c.name << "' could not run: " << e.text() << "\n";
  out.push_back(std::move(r));
}

// The group's frames judged against their goldens, in the suite's order.
void judgeGroup(const RunContext& run, const pipeline::CaseGroup& g,
                Result<pipeline::GroupFrames> drawn, std::vector<regress::FrameResult>& out) {
  for (const regress::Case* c : g.cases) {
    if (!drawn || drawn->failed.count(c->name)) {
      caseFailed(*c, drawn ? drawn->failed.at(c->name) : drawn.error(), out);
      continue;
    }
    const std::vector<std::int64_t>& wanted = drawn->wanted[c->name];
    for (std::int64_t k : wanted) {
      regress::FrameResult r = regress::judgeFrame(run.judge, *c, drawn->frames[k],
                                                   regress::frameName(*c, wanted.size(), k));
      r.seconds = drawn->seconds / double(wanted.size() * g.cases.size());
      if (r.verdict == regress::Verdict::CouldNotRun)
        std::cerr << "flurry regress: case '" << c->name << "' could not run: " << r.why << "\n";
      printResult(*run.o, r);
      out.push_back(std::move(r));
    }
  }
}

// "scene 3/7, 0:12 so far, ETA 0:16": the groups (a scene's cases simulated together) done, and
// the time left if the rest take as long on average.
void printProgress(std::size_t done, std::size_t total,
                   std::chrono::steady_clock::time_point start) {
  const double so = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double left = so / double(done) * double(total - done);
  auto minutes = [](double s) {
    char text[32];
    std::snprintf(text, sizeof text, "%ld:%02ld", long(s) / 60, long(s) % 60);
    return std::string(text);
  };
  std::fprintf(stderr, "flurry regress: scene %zu/%zu, %s so far, ETA %s\n", done, total,
               minutes(so).c_str(), minutes(left).c_str());
}

// Up to --jobs groups simulated at once, each on a thread of its own (no GL there), while the
// groups are drawn and judged in the suite's order on the GL context's thread: the results and
// every golden byte are those of --jobs 1. False on Ctrl-C (the simulations stop at their next
// step; the futures wait for them).
bool runGroups(const RunContext& run, const std::vector<pipeline::CaseGroup>& groups,
               render::GlContext& context, std::vector<regress::FrameResult>& out) {
  std::deque<std::future<Result<pipeline::SimulatedGroupPtr>>> simulating;
  std::size_t next = 0;
  auto launch = [&] {
    for (; next < groups.size() && simulating.size() < std::size_t(run.o->jobs); ++next)
      simulating.push_back(std::async(std::launch::async, pipeline::simulateGroup,
                                      std::cref(groups[next]), std::cref(run.judge.report),
                                      sim::StopToken(interrupted)));
  };
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t k = 0; k < groups.size(); ++k) {
    launch();
    Result<pipeline::SimulatedGroupPtr> simulated = simulating.front().get();
    simulating.pop_front();
    launch();  // the next simulates while this one is drawn
    if (interrupted()) return false;
    judgeGroup(run, groups[k],
               simulated ? pipeline::drawGroup(**simulated, context) : simulated.error(), out);
    if (!run.o->quiet) printProgress(k + 1, groups.size(), start);
  }
  return !interrupted();
}

// The cases --filter keeps; BadInput when it keeps none (a typo would pass an empty suite).
Result<std::vector<const regress::Case*>> selectCases(const regress::Suite& suite,
                                                      const std::string& filter) {
  std::vector<const regress::Case*> out;
  for (const regress::Case& c : suite.cases)
    if (regress::matchesFilter(c.name, filter)) out.push_back(&c);
  if (out.empty())
    return badInput("--filter '" + filter + "' matches none of the suite's " +
                    std::to_string(suite.cases.size()) + " cases");
  return out;
}

std::string defaultReport(const std::string& suite) {
  return (fs::path("out") / "regress" / fs::path(suite).stem()).string();
}

int finish(RunContext& run, std::vector<regress::FrameResult>& results,
           std::chrono::steady_clock::time_point start) {
  run.judge.info.exitCode = regress::suiteExitCode(results, run.o->strict);
  run.judge.info.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (Status ok = regress::writeReports(run.judge.report, run.judge.info, results); !ok)
    return report(ok.error(), "flurry regress");
  int failed = 0;
  for (const auto& r : results) failed += regress::failsSuite(r.verdict, run.o->strict);
  if (!run.o->quiet || run.judge.info.exitCode != 0)
    std::fprintf(stderr, "flurry regress: %zu frames, %d failed, exit %d; report %s/report.html\n",
                 results.size(), failed, run.judge.info.exitCode, run.judge.report.c_str());
  return run.judge.info.exitCode;
}

// What the reports say of the run besides its frames: the options the update commands repeat,
// the report folder absolute (junit.xml's attachment lines), when and where it ran.
void describeRun(const RegressOptions& o, const std::string& report, regress::RunInfo& info) {
  info.goldens = o.goldens;
  info.strict = o.strict;
  std::error_code ec;
  info.folder = fs::absolute(report, ec).lexically_normal().string();
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  char stamp[32] = "";
  if (gmtime_r(&now, &utc)) std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%S", &utc);
  info.timestamp = stamp;
  char host[256] = {};
  if (::gethostname(host, sizeof host - 1) == 0 && host[0]) info.hostname = host;
}

int runRegress(const RegressOptions& o) {
  catchInterrupts();  // from the first moment: a Ctrl-C never leaves a temporary
  const auto start = std::chrono::steady_clock::now();
  Result<regress::Suite> suite = regress::loadSuite(o.suite);
  if (!suite) return report(suite.error(), "flurry regress");
  auto cases = selectCases(*suite, o.filter);
  if (!cases) return report(cases.error(), "flurry regress");
  const render::Backend backend = render::backendNamed(o.gl);
  render::ContextResult context = render::createContext(backend, render::Raster::Threads);
  if (!context) {
    std::cerr << "flurry regress: no case could run: no GL context (--gl " << o.gl
              << "): " << context.error().message << "\n";
    return kCouldNotRun;
  }
  RunContext run{&o, {}};
  run.judge.goldens = o.goldens.empty() ? suite->goldens : o.goldens;
  run.judge.report = o.report.empty() ? defaultReport(o.suite) : o.report;
  run.judge.update = o.update;
  run.judge.info.suite = o.suite;
  run.judge.info.flurryVersion = FLURRY_VERSION;
  run.judge.info.glRenderer = glString(**context, GL_RENDERER);
  run.judge.info.glVersion = glString(**context, GL_VERSION);
  run.judge.slug = regress::rendererSlug(run.judge.info.glRenderer);
  describeRun(o, run.judge.report, run.judge.info);
  if (Status ok = regress::prepareReport(run.judge.report); !ok)
    return report(ok.error(), "flurry regress");
  std::vector<regress::FrameResult> results;
  if (!runGroups(run, pipeline::groupCases(*cases), **context, results)) {
    // Ctrl-C: the goldens written so far are whole pairs; no report of half a suite is written.
    std::cerr << "flurry regress: interrupted after " << results.size()
              << " frames; no report written\n";
    return kInterruptedExit;
  }
  return finish(run, results, start);
}

}  // namespace

void addRegressCommand(CLI::App& app, int* exitCode) {
  auto o = std::make_shared<RegressOptions>();
  CLI::App* cmd = app.add_subcommand(
      "regress",
      "Run a regression suite against its goldens: exit 0 pass (warnings too, unless --strict), "
      "1 warnings with --strict, 2 a bad suite or option, 4 a case could not run, 5 regressions");
  cmd->add_option("suite", o->suite, "Suite file (.toml)")->required();
  cmd->add_option("--goldens", o->goldens, "Goldens folder")->default_str("the suite's goldens");
  cmd->add_option("--report", o->report, "Report folder")->default_str("out/regress/SUITE");
  // With no value CLI11 takes the default string: --update alone is --update=all.
  cmd->add_option("--update", o->update,
                  "Write goldens: missing (only absent ones) or all; --update alone: all")
      ->expected(0, 1)
      ->default_str("all")
      ->check(CLI::IsMember({"missing", "all"}));
  cmd->add_option("--filter", o->filter, "Only the cases whose name matches this glob")
      ->default_str("all");
  cmd->add_option("--jobs", o->jobs,
                  "Scenes simulated at once, on threads of their own; drawn in order on one GL "
                  "context")
      ->check(numberIn(1, 256))
      ->capture_default_str();
  cmd->add_option("--gl", o->gl, "GL backend")
      ->check(CLI::IsMember({"auto", "osmesa", "egl"}))
      ->capture_default_str();
  cmd->add_flag("--strict", o->strict,
                "Warnings fail: exit 1 when nothing worse, and failures in junit.xml");
  cmd->add_flag("--quiet,-q", o->quiet, "Print only the frames that did not pass");
  cmd->callback([o, exitCode] { *exitCode = runRegress(*o); });
}

}  // namespace flurry::cli
