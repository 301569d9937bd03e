// `flurry render -o` and `flurry encode` end to end: default output, both outputs at once, PNG
// sequences, bad input, a full disk, Ctrl-C, and flat memory as clips get longer.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <sstream>
#include <thread>

#include "media/image.h"
#include "support/read_png.h"
#include "support/run_flurry.h"
#include "support/temp_dir.h"
#include "support/video_probe.h"

namespace flurry::media {
namespace {

namespace fs = std::filesystem;
using flurry::test::probeVideo;
using flurry::test::runFlurry;

const std::string kScene = std::string(FLURRY_SOURCE_DIR) + "/scenes/demo_burst.toml";
const std::string kSmall = " --width 320 --height 180 ";

class VideoCommand : public flurry::test::TempDirTest {
 protected:
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  // Every file under dir_ (recursively), to check that no temporary is left behind.
  std::vector<std::string> files() const {
    std::vector<std::string> names;
    for (const auto& e : fs::recursive_directory_iterator(dir_))
      if (e.is_regular_file()) names.push_back(fs::relative(e.path(), dir_).string());
    std::sort(names.begin(), names.end());
    return names;
  }
  std::string read(const std::string& p) const {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
  }
  // Waits (60 s at most) until the run's log shows its first progress line: frames are flowing.
  void waitForTheFirstFrame(const std::string& log) const {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (read(log).find("frame ") == std::string::npos &&
           std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
};

// A child flurry with stdout and stderr into `log`; waitFor gives its exit code (128 + signal
// if killed) and its peak resident memory from wait4.
pid_t spawnFlurry(const std::vector<std::string>& args, const std::string& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1);
    dup2(fd, 2);
    std::vector<char*> argv{const_cast<char*>(FLURRY_BINARY)};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(FLURRY_BINARY, argv.data());
    _exit(127);
  }
  return pid;
}

int waitFor(pid_t pid, long* peakKiB = nullptr) {
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  if (peakKiB) *peakKiB = usage.ru_maxrss;  // KiB on Linux
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

TEST_F(VideoCommand, RenderWithNoOutputWritesOutSceneMp4) {
  auto r =
      runFlurry("render " + kScene + kSmall + "--duration 1 -q", "cd " + dir_.string() + " &&");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(files(), std::vector<std::string>{"out/demo_burst.mp4"});
  const auto info = probeVideo(path("out/demo_burst.mp4"));
  EXPECT_EQ(info.codec, "h264");
  EXPECT_EQ(info.frames, 30);  // 1 s at the scene's 30 fps
  EXPECT_EQ(info.width, 320);
}

// Both outputs from one run: the video's frames are the PNG frames, through H.264 at CRF 18.
// Sparse bright sparks on a dark gradient are harder than flat bands (chroma of one-pixel
// points is subsampled away), hence 30 dB, not 35; a wrong frame order or offset costs far more.
TEST_F(VideoCommand, VideoAndFramesAtOnceAgree) {
  auto r = runFlurry("render " + kScene + kSmall + "--duration 0.5 --crf 18 -q -o " +
                     path("clip.mp4") + " --frames " + path("f"));
  ASSERT_EQ(r.status, 0) << r.output;
  int k = 0;
  double worst = INFINITY;
  const auto info = probeVideo(path("clip.mp4"), [&](const Image& decoded) {
    Image png;
    std::string error;
    char name[32];
    std::snprintf(name, sizeof name, "f/frame_%05d.png", k++);
    ASSERT_TRUE(flurry::test::readPng(path(name), png, error)) << error;
    worst = std::min(worst, flurry::test::psnrRgb(png, decoded));
  });
  EXPECT_EQ(info.frames, 15);
  EXPECT_GE(worst, 30.0);
}

// `flurry render --help` lists every option with its default (CLI11 prints OPTION=DEFAULT).
TEST_F(VideoCommand, RenderHelpListsEveryOptionWithItsDefault) {
  auto r = runFlurry("render --help");
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* option :
       {"-o,--output TEXT=out/SCENE.mp4", "--quality TEXT:{draft,final}=final", "--crf INT",
        "--preset TEXT=by --quality", "--codec TEXT=by extension", "--frames TEXT:DIR=none",
        "--width INT", "--height INT", "--fps FLOAT", "--duration FLOAT", "--prewarm FLOAT",
        "--frame-range TEXT=all", "--seed INT", "--gl TEXT:{auto,osmesa,egl}=auto", "--threads INT",
        "--no-msaa", "--transparent", "-q,--quiet"})
    EXPECT_NE(r.output.find(option), std::string::npos) << option << "\n" << r.output;
}

// The help texts name every container of the table (media/video.h).
TEST_F(VideoCommand, HelpTextsNameEveryVideoContainer) {
  const std::pair<const char*, const char*> helps[] = {
      {"render --help",
       "Video file: .mp4 (H.264), .webm (VP9), .mov (ProRes 4444), .mkv (H.264 or VP9) or .gif; "
       "or one still, .png (--at)"},
      {"encode --help",
       "Video file: .mp4 (H.264), .webm (VP9), .mov (ProRes 4444), .mkv (H.264 or VP9) or .gif "
       "(required)"}};
  for (auto [command, output] : helps) {
    auto r = runFlurry(command);
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find(output), std::string::npos) << command << "\n" << r.output;
    EXPECT_NE(r.output.find("Encoder: libx264 or libx265 (.mp4), libvpx-vp9 or libvpx (.webm), "
                            "prores_ks (.mov), libx264 or libx265 or libvpx-vp9 or libvpx (.mkv), "
                            "gif (.gif)"),
              std::string::npos)
        << command << "\n"
        << r.output;
  }
  EXPECT_NE(runFlurry("--help").output.find(
                "render it to a video (.mp4, .webm, .mov, .mkv, .gif) and/or"),
            std::string::npos);
}

TEST_F(VideoCommand, SummaryLineNamesPathFramesDurationSize) {
  auto r = runFlurry("render " + kScene + kSmall + "--duration 0.2 -o " + path("c.mp4"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(std::regex_search(
      r.output,
      std::regex(
          R"(c\.mp4: 6 frames \(0\.20 s at 30 fps\), 320x180 libx264, [0-9.]+ [kM]B, in [0-9.]+ s)")))
      << r.output;
}

TEST_F(VideoCommand, EncodeAPngSequence) {
  ASSERT_EQ(
      runFlurry("render " + kScene + kSmall + "--duration 0.4 -q --frames " + path("f")).status, 0);
  auto r = runFlurry("encode '" + path("f") + "/frame_%05d.png' -o " + path("enc.webm") +
                     " --fps 24 -q");
  ASSERT_EQ(r.status, 0) << r.output;
  const auto info = probeVideo(path("enc.webm"));
  EXPECT_EQ(info.codec, "vp9");
  EXPECT_EQ(info.frames, 12);
  EXPECT_NEAR(info.streamDuration, 0.5, 0.002);  // 12 frames at 24 fps
  // A folder means its frame_%05d.png.
  r = runFlurry("encode " + path("f") + " -o " + path("enc.mp4") + " -q");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(probeVideo(path("enc.mp4")).frames, 12);
}

// The user's folder and pattern are text, never a printf format: a '%' in the folder's name, or
// one before the conversion, used to crash `encode` (issue 18, finding 1; exit 139).
TEST_F(VideoCommand, EncodeTakesAPercentSignInTheFolderOrPatternAsText) {
  const std::string folder = path("100% sure");
  ASSERT_EQ(
      runFlurry("render " + kScene + kSmall + "--duration 0.2 -q --frames '" + folder + "'").status,
      0);
  auto r = runFlurry("encode '" + folder + "' -o " + path("pct.mp4") + " -q");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(probeVideo(path("pct.mp4")).frames, 6);
  r = runFlurry("encode '" + folder + "/frame_%n%05d.png' -o " + path("n.mp4") + " -q");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("no frames match"), std::string::npos) << r.output;
  r = runFlurry("encode '" + path("%s%s%s/frame_%05d.png") + "' -o " + path("s.mp4") + " -q");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_FALSE(fs::exists(path("n.mp4")));
  EXPECT_FALSE(fs::exists(path("s.mp4")));
}

TEST_F(VideoCommand, EncodeRejectsAGapOrAFrameOfAnotherSize) {
  ASSERT_EQ(
      runFlurry("render " + kScene + kSmall + "--duration 0.2 -q --frames " + path("f")).status, 0);
  fs::remove(path("f/frame_00003.png"));
  auto r = runFlurry("encode " + path("f") + " -o " + path("gap.mp4") + " -q");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("frame_00003.png: missing, a gap in the sequence"), std::string::npos)
      << r.output;
  ASSERT_TRUE(writePng(Image(16, 16), path("f/frame_00003.png")));
  r = runFlurry("encode " + path("f") + " -o " + path("size.mp4") + " -q");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("frame_00003.png: is 16x16, the first frame"), std::string::npos)
      << r.output;
  for (const std::string& f : files()) EXPECT_EQ(f.rfind("f/", 0), 0u) << f;  // no video left
}

// The first frame carries the start-up (scene, GL context, prewarm): an ETA from it alone was
// several times too long (1:59 for a 9 s render). No rate until half a second after it.
TEST_F(VideoCommand, TheFirstProgressLineGivesNoEtaAndTheLastAShortOne) {
  auto r = runFlurry("render " + kScene + kSmall + "--duration 3 -o " + path("clip.mp4"));
  ASSERT_EQ(r.status, 0) << r.output;
  std::istringstream lines(r.output);
  std::vector<std::string> progress;
  for (std::string l; std::getline(lines, l);)
    if (l.find(": frame ") != std::string::npos) progress.push_back(l);
  ASSERT_GE(progress.size(), 3u) << r.output;
  EXPECT_NE(progress.front().find("-- frames/s  ETA --:--"), std::string::npos) << r.output;
  const std::string last = progress.back();
  const std::string eta = last.substr(last.find("ETA ") + 4);
  EXPECT_TRUE(eta == "0:00" || eta == "0:01" || eta == "0:02" || eta == "0:03") << r.output;
}

TEST_F(VideoCommand, EncodeOfAFolderThatIsNotThereSaysSo) {
  auto r = runFlurry("encode " + path("no/such/dir") + " -q -o " + path("x.mp4"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("no/such/dir: no such folder; give the folder"), std::string::npos)
      << r.output;
  EXPECT_TRUE(files().empty());
}

TEST_F(VideoCommand, BadOutputsAreClearErrors) {
  auto r = runFlurry("render " + kScene + kSmall + "-q -o " + path("clip.avi"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("unknown video extension; use one of .mp4 (H.264), .webm (VP9), .mov "
                          "(ProRes 4444), .mkv (H.264 or VP9), .gif"),
            std::string::npos)
      << r.output;
  r = runFlurry("render " + kScene + kSmall + "-q -o " + path("clip.mp4") + " --codec libvpx-vp9");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("cannot go into .mp4; use one of libx264, libx265"), std::string::npos)
      << r.output;
  std::ofstream(path("file")) << "x";  // a file where a folder would have to be
  r = runFlurry("render " + kScene + kSmall + "-q -o " + path("file/clip.mp4"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("cannot create the folder"), std::string::npos) << r.output;
  EXPECT_EQ(files(), std::vector<std::string>{"file"});
  // An output that exists and is no regular file is refused before any frame, and kept: the
  // rename made a FIFO or a link a regular file (render -o, compare --diff).
  ASSERT_EQ(::mkfifo(path("fifo.mp4").c_str(), 0600), 0);
  fs::create_symlink("/dev/null", path("null.png"));
  r = runFlurry("render " + kScene + kSmall + "-q -o " + path("fifo.mp4"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("fifo.mp4: exists and is a FIFO (named pipe)"), std::string::npos)
      << r.output;
  const std::string png = std::string(FLURRY_SOURCE_DIR) + "/tests/render/golden/points.png";
  r = runFlurry("compare " + png + " " + png + " --diff " + path("null.png"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("null.png: exists and is a symbolic link"), std::string::npos)
      << r.output;
  EXPECT_TRUE(fs::is_fifo(path("fifo.mp4")));
  EXPECT_TRUE(fs::is_symlink(path("null.png")));
}

// A full disk, simulated with a 64 KiB file size limit: writes fail with EFBIG, flurry says so,
// exits with the I/O error's code (74, EX_IOERR; it was 2, as if the input were bad) and leaves
// neither the clip nor its temporary. The same for PNG frames and for sim's dump.
TEST_F(VideoCommand, AFullDiskIsAnErrorAndLeavesNothing) {
  auto r = runFlurry("render " + kScene + kSmall + "--duration 2 -q -o " + path("clip.mp4"),
                     "ulimit -f 64 &&");
  EXPECT_EQ(r.status, 74) << r.output;
  EXPECT_NE(r.output.find("File too large"), std::string::npos) << r.output;
  EXPECT_TRUE(files().empty()) << r.output;
  r = runFlurry(
      "render " + kScene + " --width 640 --height 360 --duration 1 -q --frames " + path("f"),
      "ulimit -f 1 &&");
  EXPECT_EQ(r.status, 74) << r.output;
  EXPECT_NE(r.output.find("writing"), std::string::npos) << r.output;
  r = runFlurry("sim " + kScene + " --dump " + path("d.csv") + " -q", "ulimit -f 1 &&");
  EXPECT_EQ(r.status, 74) << r.output;
  EXPECT_NE(r.output.find("writing failed"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(path("d.csv")));
}

TEST_F(VideoCommand, CtrlCLeavesAPlayablePartialClip) {
  const std::string log = path("log.txt");
  const pid_t pid = spawnFlurry({"render", kScene, "--width", "320", "--height", "180",
                                 "--duration", "30", "-o", path("clip.mp4")},
                                log);
  waitForTheFirstFrame(log);                                    // then interrupt mid-clip
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // some frames into the clip
  kill(pid, SIGINT);
  EXPECT_EQ(waitFor(pid), 130);
  const std::string output = read(log);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(
      output, m, std::regex(R"(interrupted after (\d+) frames; they are in (\S+) \(playable\))")))
      << output;
  EXPECT_EQ(m[2].str(), path("clip.partial.mp4"));
  const auto info = probeVideo(path("clip.partial.mp4"));
  ASSERT_TRUE(info.opened) << info.error;
  EXPECT_GE(info.frames, std::stoll(m[1].str()));
  EXPECT_GE(info.frames, 1);
  EXPECT_LT(info.frames, 900);
  EXPECT_EQ(files(), (std::vector<std::string>{"clip.partial.mp4", "log.txt"}));
}

// Ctrl-C stops every phase of a render within 0.5 s (issue 28): the preparation pass of a scene
// without a camera (snow, its camera taken out: a 30 s prewarm and the clip boxed before the
// first frame), snow's prewarm on the feed's thread, and the frames. Each phase shows progress
// first, which is how the test knows it is in it. The sanitizer lane steps several times slower
// and may take 2 s.
TEST_F(VideoCommand, CtrlCStopsEveryPhaseWithinHalfASecond) {
  const double limit = FLURRY_SANITIZED ? 2.0 : 0.5;  // s from the signal to the exit
  const std::string snow = std::string(FLURRY_SOURCE_DIR) + "/scenes/snow.toml";
  std::string text = read(snow);
  const std::size_t camera = text.find("[render.camera]");
  ASSERT_NE(camera, std::string::npos);
  text.erase(camera, text.find("\n[", camera + 1) - camera);
  const struct {
    std::string scene, phase;
  } runs[] = {{"cameraless.toml", "preparing frame"}, {snow, "prewarm"}, {kScene, "frame "}};
  for (const auto& run : runs) {
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::ofstream(path("cameraless.toml")) << text;
    const std::string scene = run.scene == "cameraless.toml" ? path(run.scene) : run.scene;
    const std::string log = path("log.txt");
    const pid_t pid = spawnFlurry({"render", scene, "--width", "320", "--height", "180",
                                   "--duration", "30", "-o", path("clip.mp4")},
                                  log);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (read(log).find(run.phase) == std::string::npos &&
           std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    ASSERT_NE(read(log).find(run.phase), std::string::npos) << read(log);
    const auto signalled = std::chrono::steady_clock::now();
    kill(pid, SIGINT);
    EXPECT_EQ(waitFor(pid), 130) << run.phase << ": " << read(log);
    const double took =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - signalled).count();
    EXPECT_LE(took, limit) << run.phase << ": " << read(log);
    for (const std::string& f : files())  // a partial clip only once a frame was drawn
      EXPECT_TRUE(f == "log.txt" || f == "cameraless.toml" ||
                  (run.phase == "frame " && f == "clip.partial.mp4"))
          << run.phase << ": " << f;
  }
}

// GNU timeout (without --foreground) sends SIGTERM to its child and again to the child's group:
// the same signal from the same process, moments apart, is one request to stop, which keeps the
// frames so far. (Taken as "stop now", it died with 143 and left its temporary.)
TEST_F(VideoCommand, ASignalRepeatedByItsSenderIsOneInterruption) {
  const std::string log = path("log.txt");
  const pid_t pid = spawnFlurry({"render", kScene, "--width", "320", "--height", "180",
                                 "--duration", "30", "-o", path("clip.mp4")},
                                log);
  waitForTheFirstFrame(log);
  kill(pid, SIGTERM);
  std::this_thread::sleep_for(std::chrono::milliseconds(5));  // the first one is handled by now
  kill(pid, SIGTERM);
  EXPECT_EQ(waitFor(pid), 130) << read(log);
  EXPECT_EQ(files(), (std::vector<std::string>{"clip.partial.mp4", "log.txt"})) << read(log);
}

// A Ctrl-C at any moment of the start-up (scene, GL context, encoder) ends with 130 and leaves no
// temporary; a partial clip is kept only when it has a frame. The handler was installed after
// the GL context, the video's temporary opened before it: 0.1-1.2 s in, the process died with
// X.mp4.tmp-PID left, and an interrupt before frame 0 kept a .partial.mp4 without a stream.
TEST_F(VideoCommand, CtrlCAtAnyMomentOfTheStartLeavesNoTemporary) {
  for (int delayMs : {0, 40, 120, 250, 500, 900}) {
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    const std::string log = path("log.txt");
    const pid_t pid = spawnFlurry({"render", kScene, "--width", "320", "--height", "180",
                                   "--duration", "30", "-o", path("clip.mp4")},
                                  log);
    std::this_thread::sleep_for(std::chrono::milliseconds(delayMs));
    kill(pid, SIGINT);
    EXPECT_EQ(waitFor(pid), 130) << delayMs << " ms: " << read(log);
    for (const std::string& f : files()) {
      if (f == "log.txt") continue;
      EXPECT_EQ(f, "clip.partial.mp4") << delayMs << " ms: " << read(log);
      const auto info = probeVideo(path(f));
      EXPECT_TRUE(info.opened && info.frames >= 1) << delayMs << " ms: " << info.error;
    }
  }
}

// SIGKILL cannot be caught: the killed run's temporaries stay until the next run that writes into
// the same folder removes those whose process is gone (and only those).
TEST_F(VideoCommand, TheTemporariesOfAKilledRunAreClearedByTheNext) {
  const std::string log = path("log.txt");
  const pid_t pid = spawnFlurry({"render", kScene, "--width", "320", "--height", "180",
                                 "--duration", "30", "-o", path("clip.gif"), "--frames", path("f")},
                                log);
  waitForTheFirstFrame(log);
  kill(pid, SIGKILL);
  EXPECT_EQ(waitFor(pid), 128 + SIGKILL);
  const std::string dead = std::to_string(pid), alive = std::to_string(getpid());
  std::ofstream(path("f/frame_00054.png.tmp-" + dead)) << "half a frame";
  std::ofstream(path("other.mp4.tmp-" + alive)) << "a live process's";
  auto stale = [&] {
    int n = 0;
    for (const std::string& f : files())
      n += f.find(".tmp-" + dead) != std::string::npos ||
           f.find(".spool-" + dead) != std::string::npos;
    return n;
  };
  ASSERT_GE(stale(), 2) << "the killed run left no temporaries to clear";
  auto r = runFlurry("render " + kScene + kSmall + "--duration 0.2 -q -o " + path("clip.gif") +
                     " --frames " + path("f"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(stale(), 0);
  EXPECT_TRUE(fs::exists(path("other.mp4.tmp-" + alive)));
}

// The pipeline holds a fixed number of frames: a 40 s clip peaks within 10% of a 10 s one's
// resident memory (wait4's ru_maxrss of each child). Held frames would add 230 kB each here,
// 207 MB for the 900 extra frames.
TEST_F(VideoCommand, PeakMemoryIsFlatAsTheClipGetsLonger) {
  long peak[2] = {0, 0};
  const char* durations[2] = {"10", "40"};
  for (int k = 0; k < 2; ++k) {
    const pid_t pid = spawnFlurry(
        {"render", kScene, "--width", "320", "--height", "180", "--preset", "ultrafast",
         "--duration", durations[k], "-q", "-o", path(std::string("clip") + durations[k] + ".mp4")},
        path("log.txt"));
    ASSERT_EQ(waitFor(pid, &peak[k]), 0) << read(path("log.txt"));
  }
  std::printf("peak RSS: 10 s clip %ld KiB, 40 s clip %ld KiB\n", peak[0], peak[1]);
  EXPECT_LT(std::abs(double(peak[1] - peak[0])), 0.10 * double(peak[0]))
      << "peak RSS 10 s: " << peak[0] << " KiB, 40 s: " << peak[1] << " KiB";
}

}  // namespace
}  // namespace flurry::media
