// `flurry regress SUITE.toml [--goldens DIR] [--report DIR] [--update[=missing|all]]
//  [--filter GLOB] [--jobs N] [--gl B] [-q]`: every case's frames drawn and compared with their
// goldens; report.html, results.json and junit.xml in the report folder. Exit codes as
// `flurry compare`: 0 all pass, 1 warnings, 2 failures (or a bad suite), 4 a case could not run.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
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
#include "media/compare.h"
#include "pipeline/regress_frames.h"
#include "regress/golden.h"
#include "regress/report.h"
#include "regress/ssim.h"

namespace flurry::cli {
namespace {

namespace fs = std::filesystem;

constexpr int kCouldNotRun = exitCode(ErrorKind::Unreadable);  // 4, as compare's unreadable input

struct RegressOptions {
  std::string suite, goldens, report, update = "none", filter, gl = "auto";
  int jobs = 1;
  bool quiet = false;
};

// What every frame is judged with: this machine's GL and where things go.
struct RunContext {
  const RegressOptions* o = nullptr;
  std::string goldens, report, slug;
  regress::RunInfo info;
};

std::string glString(render::GlContext& context, GLenum name) {
  const GLubyte* s = context.gl().GetString(name);
  return s ? reinterpret_cast<const char*>(s) : "unknown";
}

// The report's copy of an image, written (atomically) beside report.html.
std::string reportImage(const RunContext& run, const std::string& name, const media::Image& image,
                        std::string& error) {
  if (image.width == 0) return {};
  if (Status written = media::writePng(image, (fs::path(run.report) / name).string()); !written) {
    error = written.error().message;
    return {};
  }
  return name;
}

regress::Sidecar sidecarFor(const RunContext& run, const regress::Case& c,
                            const pipeline::DrawnFrame& d) {
  regress::Sidecar s;
  s.stateHash = d.stateHash;
  s.flurryVersion = run.info.flurryVersion;
  s.glRenderer = run.info.glRenderer;
  s.glVersion = run.info.glVersion;
  s.width = d.image.width, s.height = d.image.height;
  s.frame = d.frame, s.time = d.time;
  s.thresholds = c.thresholds;
  return s;
}

// A golden that exists: compared, its hash checked (a corrupt one could not run).
void compareWithGolden(const regress::GoldenPaths& paths, const pipeline::DrawnFrame& d,
                       regress::FrameResult& r, media::Image& golden) {
  Result<regress::Golden> read = regress::readGolden(paths);
  if (!read) {
    r.verdict = regress::Verdict::CouldNotRun;
    r.why = read.error().message;
    return;
  }
  golden = std::move(read->image);
  r.goldenHash = read->sidecar.stateHash;
  if (read->sidecar.frame != d.frame) {  // the golden of another frame: no verdict of this one
    r.verdict = regress::Verdict::CouldNotRun;
    r.why = paths.sidecar + ": the golden is of frame " + std::to_string(read->sidecar.frame) +
            ", this case draws frame " + std::to_string(d.frame) +
            " here: write it again with --update=all";
    return;
  }
  if (golden.width != d.image.width || golden.height != d.image.height) {
    r.verdict = r.goldenHash != d.stateHash ? regress::Verdict::PhysicsChanged
                                            : regress::Verdict::DrawingChanged;
    r.why = "the golden is " + std::to_string(golden.width) + "x" + std::to_string(golden.height) +
            ", the new frame " + std::to_string(d.image.width) + "x" +
            std::to_string(d.image.height);
    return;
  }
  r.metrics = media::compareImages(d.image, golden, r.thresholds.compare);
  r.ssim = regress::ssim(d.image, golden);
  r.compared = true;
  r.verdict = regress::judge(r.goldenHash, d.stateHash, r.metrics, r.ssim, r.thresholds, r.why);
}

// --update: writes the golden (and its sidecar) where it was found, or as name.png.
void updateGolden(const RunContext& run, const regress::Case& c, const pipeline::DrawnFrame& d,
                  const regress::GoldenPaths& paths, regress::FrameResult& r) {
  if (Status ok = regress::writeGolden(d.image, sidecarFor(run, c, d), paths); !ok) {
    r.verdict = regress::Verdict::CouldNotRun;
    r.why = ok.error().message;
    return;
  }
  r.verdict = regress::Verdict::Updated;
  r.goldenHash = d.stateHash;
  r.why = "wrote " + paths.png + " and its sidecar";
}

regress::FrameResult judgeFrame(const RunContext& run, const regress::Case& c,
                                const pipeline::DrawnFrame& d, const std::string& name) {
  regress::FrameResult r;
  r.caseName = c.name, r.name = name, r.frame = d.frame, r.time = d.time;
  r.stateHash = d.stateHash;
  r.thresholds = c.thresholds;
  const regress::GoldenPaths paths = regress::findGolden(run.goldens, name, run.slug);
  const std::string& update = run.o->update;
  media::Image golden;
  if (update == "all" || (update == "missing" && !paths.exists)) {
    updateGolden(run, c, d, paths, r);
  } else if (!paths.exists) {
    r.verdict = regress::Verdict::MissingGolden;
    r.why = "no golden " + paths.png + " with its sidecar " +
            fs::path(paths.sidecar).filename().string() + "; write them with --update=missing";
  } else {
    r.golden = paths.png;
    compareWithGolden(paths, d, r, golden);
  }
  std::string error;
  r.newImage = reportImage(run, name + ".new.png", d.image, error);
  r.goldenImage = reportImage(run, name + ".golden.png", golden, error);
  if (r.compared)
    r.diff = reportImage(run, name + ".diff.png", media::errorHeatMap(d.image, golden), error);
  if (!error.empty()) r.verdict = regress::Verdict::CouldNotRun, r.why = error;
  return r;
}

// The golden's name of frame k of case c: the case's name, or name-fK for a case of several.
std::string frameName(const regress::Case& c, std::size_t frames, std::int64_t k) {
  return frames == 1 ? c.name : c.name + "-f" + std::to_string(k);
}

void printResult(const RegressOptions& o, const regress::FrameResult& r) {
  if (o.quiet && r.verdict == regress::Verdict::Pass) return;
  std::printf("%-16s %s: %s\n", regress::verdictName(r.verdict), r.name.c_str(), r.why.c_str());
  std::fflush(stdout);
}

// A case that could not run, named, with the reason.
void caseFailed(const regress::Case& c, const Error& e, std::vector<regress::FrameResult>& out) {
  regress::FrameResult r;
  r.caseName = r.name = c.name;
  r.verdict = regress::Verdict::CouldNotRun;
  r.why = e.text();
  r.thresholds = c.thresholds;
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
      regress::FrameResult r =
          judgeFrame(run, *c, drawn->frames[k], frameName(*c, wanted.size(), k));
      r.seconds = drawn->seconds / double(wanted.size() * g.cases.size());
      if (r.verdict == regress::Verdict::CouldNotRun)
        std::cerr << "flurry regress: case '" << c->name << "' could not run: " << r.why << "\n";
      printResult(*run.o, r);
      out.push_back(std::move(r));
    }
  }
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
                                      std::cref(groups[next]), std::cref(run.report)));
  };
  for (const pipeline::CaseGroup& g : groups) {
    launch();
    Result<pipeline::SimulatedGroupPtr> simulated = simulating.front().get();
    simulating.pop_front();
    launch();  // the next simulates while this one is drawn
    if (interrupted()) return false;
    judgeGroup(run, g, simulated ? pipeline::drawGroup(**simulated, context) : simulated.error(),
               out);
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

// The report folder's lock: held by the run writing into it, from before its first image to
// after its report, so that a report is one run's verdicts with that run's images. Two runs into
// one folder would otherwise interleave their images and the last to finish would write its
// verdicts over them. flock is released when the process ends, however it ends (SIGKILL too):
// no stale lock. Refused, not waited for: a second run waiting for minutes on a long suite
// looks hung; "give another --report" says what to do.
constexpr const char* kReportLock = ".flurry-regress.lock";

// The pid the holder wrote into the lock, for the message ("" if unreadable).
std::string lockHolder(int fd) {
  char text[32] = {};
  const ssize_t n = ::pread(fd, text, sizeof text - 1, 0);
  return n > 0 ? std::string(text, std::size_t(n)) : "";
}

// Takes the lock (its descriptor stays open until the process ends), then clears the old run's
// report files: while this run writes its images, no report of another run shows them.
Status lockReport(const std::string& folder) {
  const std::string path = (fs::path(folder) / kReportLock).string();
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0)
    return badInput(folder + ": cannot create the report's lock " + kReportLock +
                    "; choose a writable --report DIR");
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const std::string holder = lockHolder(fd);
    ::close(fd);
    return badInput(folder + ": another flurry regress" +
                    (holder.empty() ? "" : " (pid " + holder + ")") +
                    " is writing its report into this folder; wait for it to end, or give "
                    "another --report DIR");
  }
  const std::string pid = std::to_string(::getpid());
  // The pid is for another run's message only: a failed write just leaves it out.
  const bool noted = ::ftruncate(fd, 0) == 0 && ::pwrite(fd, pid.data(), pid.size(), 0) > 0;
  (void)noted;
  std::error_code ec;
  for (const char* name : {"report.html", "results.json", "junit.xml"})
    fs::remove(fs::path(folder) / name, ec);
  return {};
}

// The report folder exists, takes a file and is this run's (lockReport), found before anything
// runs: an unwritable --report is bad input (2), as compare's unwritable --diff.
Status prepareReport(const std::string& folder) {
  std::error_code ec;
  fs::create_directories(folder, ec);
  io::OutputFile probe((fs::path(folder) / "report.html").string());  // removed, never committed
  if (ec || !probe.ok())
    return badInput(folder +
                    ": cannot write the report into this folder; choose a writable "
                    "--report DIR");
  return lockReport(folder);
}

std::string defaultReport(const std::string& suite) {
  return (fs::path("out") / "regress" / fs::path(suite).stem()).string();
}

int finish(RunContext& run, std::vector<regress::FrameResult>& results,
           std::chrono::steady_clock::time_point start) {
  run.info.exitCode = regress::suiteExitCode(results);
  run.info.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (Status ok = regress::writeReports(run.report, run.info, results); !ok)
    return report(ok.error(), "flurry regress");
  int failed = 0;
  for (const auto& r : results) failed += regress::isFailure(r.verdict);
  if (!run.o->quiet || run.info.exitCode != 0)
    std::fprintf(stderr, "flurry regress: %zu frames, %d failed, exit %d; report %s/report.html\n",
                 results.size(), failed, run.info.exitCode, run.report.c_str());
  return run.info.exitCode;
}

int runRegress(const RegressOptions& o) {
  catchInterrupts();  // from the first moment: a Ctrl-C never leaves a temporary
  const auto start = std::chrono::steady_clock::now();
  Result<regress::Suite> suite = regress::loadSuite(o.suite);
  if (!suite) return report(suite.error(), "flurry regress");
  auto cases = selectCases(*suite, o.filter);
  if (!cases) return report(cases.error(), "flurry regress");
  const render::Backend backend = o.gl == "osmesa" ? render::Backend::OSMesa
                                  : o.gl == "egl"  ? render::Backend::Egl
                                                   : render::Backend::Auto;
  render::ContextResult context = render::createContext(backend, render::Raster::Threads);
  if (!context) {
    std::cerr << "flurry regress: no case could run: no GL context (--gl " << o.gl
              << "): " << context.error().message << "\n";
    return kCouldNotRun;
  }
  RunContext run{&o,
                 o.goldens.empty() ? suite->goldens : o.goldens,
                 o.report.empty() ? defaultReport(o.suite) : o.report,
                 "",
                 {}};
  run.info = {
      o.suite, FLURRY_VERSION, glString(**context, GL_RENDERER), glString(**context, GL_VERSION), 0,
      0};
  run.slug = regress::rendererSlug(run.info.glRenderer);
  if (Status ok = prepareReport(run.report); !ok) return report(ok.error(), "flurry regress");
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
      "Run a regression suite against its goldens: exit 0 pass, 1 warning, 2 fail, 4 a case "
      "could not run");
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
  cmd->add_flag("--quiet,-q", o->quiet, "Print only the frames that did not pass");
  cmd->callback([o, exitCode] { *exitCode = runRegress(*o); });
}

}  // namespace flurry::cli
