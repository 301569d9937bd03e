#include "regress/judge.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>

#include "io/output_file.h"
#include "json/json.h"
#include "media/compare.h"
#include "regress/golden.h"
#include "regress/ssim.h"

namespace flurry::regress {
namespace {

namespace fs = std::filesystem;

// The report's copy of an image, written (atomically) beside report.html.
std::string reportImage(const JudgeContext& run, const std::string& name, const media::Image& image,
                        std::string& error) {
  if (image.width == 0) return {};
  if (Status written = media::writePng(image, (fs::path(run.report) / name).string()); !written) {
    error = written.error().message;
    return {};
  }
  return name;
}

Sidecar sidecarFor(const JudgeContext& run, const Case& c, const DrawnFrame& d) {
  Sidecar s;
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
void compareWithGolden(const GoldenPaths& paths, const DrawnFrame& d, FrameResult& r,
                       media::Image& golden) {
  Result<Golden> read = readGolden(paths);
  if (!read) {
    r.verdict = Verdict::CouldNotRun;
    r.why = read.error().message;
    return;
  }
  golden = std::move(read->image);
  r.goldenHash = read->sidecar.stateHash;
  const std::uint64_t goldenHash = read->sidecar.stateHash;
  if (read->sidecar.frame != d.frame) {  // the golden of another frame: no verdict of this one
    r.verdict = Verdict::CouldNotRun;
    r.why = paths.sidecar + ": the golden is of frame " + std::to_string(read->sidecar.frame) +
            ", this case draws frame " + std::to_string(d.frame) +
            " here: write it again with --update=all";
    return;
  }
  if (golden.width != d.image.width || golden.height != d.image.height) {
    r.verdict = goldenHash != d.stateHash ? Verdict::PhysicsChanged : Verdict::DrawingChanged;
    r.why = "the golden is " + std::to_string(golden.width) + "x" + std::to_string(golden.height) +
            ", the new frame " + std::to_string(d.image.width) + "x" +
            std::to_string(d.image.height);
    return;
  }
  r.metrics = media::compareImages(d.image, golden, r.thresholds.compare);
  r.ssim = ssim(d.image, golden);
  r.compared = true;
  r.verdict = judge(goldenHash, d.stateHash, r.metrics, r.ssim, r.thresholds, r.why);
}

// --update: writes the golden (and its sidecar) where it was found, or as name.png.
void updateGolden(const JudgeContext& run, const Case& c, const DrawnFrame& d,
                  const GoldenPaths& paths, FrameResult& r) {
  if (Status ok = writeGolden(d.image, sidecarFor(run, c, d), paths); !ok) {
    r.verdict = Verdict::CouldNotRun;
    r.why = ok.error().message;
    return;
  }
  r.verdict = Verdict::Updated;
  r.goldenHash = d.stateHash;
  r.why = "wrote " + paths.png + " and its sidecar";
}

// `word` as one shell word: as it is when it holds only safe characters, else in single quotes
// (a ' inside as '\''), so that a pasted command reads the same path.
std::string shellWord(const std::string& word) {
  if (!word.empty() && word.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                              "0123456789_-./=:+,@%") == std::string::npos)
    return word;
  std::string out = "'";
  for (const char ch : word) out += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return out + "'";
}

}  // namespace

std::string reproduceCommand(const Case& c, double time, const std::string& output) {
  std::string out = "flurry render " + shellWord(c.scene) + " --at " + json::exact(time) + " -o " +
                    shellWord(output);
  if (c.width > 0) out += " --width " + std::to_string(c.width);
  if (c.height > 0) out += " --height " + std::to_string(c.height);
  if (c.seed) out += " --seed " + std::to_string(*c.seed);
  if (!c.method.empty()) out += " --method " + shellWord(c.method);
  if (c.dt > 0) out += " --dt " + json::exact(c.dt);
  return out;
}

std::string updateCommand(const RunInfo& run, const std::string& caseName) {
  return "flurry regress " + shellWord(run.suite) +
         (run.goldens.empty() ? "" : " --goldens " + shellWord(run.goldens)) + " --filter " +
         shellWord(caseName) + " --update=all";
}

FrameResult judgeFrame(const JudgeContext& run, const Case& c, const DrawnFrame& d,
                       const std::string& name) {
  FrameResult r;
  r.caseName = c.name, r.name = name, r.frame = d.frame, r.time = d.time;
  r.scene = c.scene;
  r.reproduce = reproduceCommand(c, d.time, name + ".png");
  r.stateHash = d.stateHash;
  r.thresholds = c.thresholds;
  const GoldenPaths paths = findGolden(run.goldens, name, run.slug);
  const std::string& update = run.update;
  media::Image golden;
  if (update == "all" || (update == "missing" && !paths.exists)) {
    updateGolden(run, c, d, paths, r);
  } else if (!paths.exists) {
    r.verdict = Verdict::MissingGolden;
    r.why = "no golden " + paths.png + " with its sidecar " +
            fs::path(paths.sidecar).filename().string() + "; write them with --update=missing";
  } else {
    r.golden = paths.png;
    compareWithGolden(paths, d, r, golden);
  }
  r.width = d.image.width, r.height = d.image.height;
  r.goldenWidth = golden.width, r.goldenHeight = golden.height;
  std::string error;
  r.newImage = reportImage(run, name + ".new.png", d.image, error);
  r.goldenImage = reportImage(run, name + ".golden.png", golden, error);
  if (r.compared)
    r.diff = reportImage(run, name + ".diff.png", media::errorHeatMap(d.image, golden), error);
  if (!error.empty()) r.verdict = Verdict::CouldNotRun, r.why = error;
  return r;
}

// The golden's name of frame k of case c: the case's name, or name-fK for a case of several.
std::string frameName(const Case& c, std::size_t frames, std::int64_t k) {
  return frames == 1 ? c.name : c.name + "-f" + std::to_string(k);
}

FrameResult caseCouldNotRun(const Case& c, const Error& e) {
  FrameResult r;
  r.caseName = r.name = c.name;
  r.scene = c.scene;
  r.verdict = Verdict::CouldNotRun;
  r.why = e.text();
  r.thresholds = c.thresholds;
  return r;
}

namespace {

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

}  // namespace

// An unwritable --report is bad input (2), as compare's unwritable --diff.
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

}  // namespace flurry::regress
