#include "cli/encode_options.h"

#include <cinttypes>
#include <cstdio>
#include <filesystem>

#include "cli/commands.h"
#include "cli/interrupt.h"
#include "cli/progress.h"
#include "cli/validators.h"

namespace flurry::cli {

namespace fs = std::filesystem;

void addEncodeOptions(CLI::App* cmd, EncodeOptions& o, const std::string& outputHelp) {
  cmd->add_option("-o,--output", o.output, outputHelp)->check(replaceableOutput());
  cmd->add_option("--quality", o.quality,
                  "draft: half size, x264 veryfast CRF 23 (VP9 realtime CRF 36); final: x264 "
                  "slow CRF 19 tune ssim (VP9 good CRF 30)")
      ->check(CLI::IsMember({"draft", "final"}))
      ->capture_default_str();
  cmd->add_option("--crf", o.crf, "Constant rate factor, replaces the quality's (lower: better)")
      ->check(numberIn(0, 63))
      ->default_str("by --quality");
  cmd->add_option("--preset", o.preset,
                  "x264/x265 preset (ultrafast..veryslow) or VP9 deadline (realtime|good|best)")
      ->default_str("by --quality");
  cmd->add_option("--codec", o.codec, "Encoder: " + media::videoCodecList())
      ->default_str("by extension");
}

std::unique_ptr<media::VideoEncoder> openVideo(const EncodeOptions& o, int width, int height,
                                               double fps, bool halve, std::string& error,
                                               int threadNice) {
  media::EncodeSettings s;
  s.inputWidth = width;
  s.inputHeight = height;
  if (halve) {
    s.width = std::max(2, width / 2);
    s.height = std::max(2, height / 2);
  }
  s.fps = fps;
  s.quality = o.draft() ? media::Quality::Draft : media::Quality::Final;
  s.codec = o.codec;
  s.preset = o.preset;
  s.crf = o.crf;
  s.threadNice = threadNice;
  const fs::path parent = fs::path(o.output).parent_path();
  std::error_code ec;
  if (!parent.empty() && !fs::is_directory(parent) && !fs::create_directories(parent, ec)) {
    error = o.output + ": cannot create the folder " + parent.string() + " (" + ec.message() +
            "); choose a writable -o path";
    return nullptr;
  }
  return media::VideoEncoder::open(o.output, s, error);
}

std::string partialPath(const std::string& target) {
  fs::path p(target);
  return (p.parent_path() / (p.stem().string() + ".partial" + p.extension().string())).string();
}

int reportInterruptedBeforeFrames(const char* command) {
  std::fprintf(stderr, "%s: interrupted before the first frame; nothing was written\n", command);
  return kInterruptedExit;
}

int finishClip(FramePipeline& pipeline, const char* command, const std::string& output,
               bool interrupted, std::string& path) {
  path = interrupted && !output.empty() ? partialPath(output) : output;
  // No frame at all: a .partial clip would have no video stream (the pipeline's destructor
  // abandons the temporary).
  if (interrupted && pipeline.drain() && pipeline.written() == 0)
    return reportInterruptedBeforeFrames(command);
  if (Status finished = pipeline.finish(path); !finished) return report(finished.error(), command);
  if (!interrupted) return kOk;
  std::fprintf(stderr, "%s: interrupted after %" PRId64 " frames", command, pipeline.written());
  if (!output.empty())
    std::fprintf(stderr, "; they are in %s (playable), the full clip was not written",
                 path.c_str());
  std::fputc('\n', stderr);
  return kInterruptedExit;
}

std::string describeVideo(const std::string& path, const media::VideoEncoder& video) {
  const media::EncodeSettings& s = video.settings();
  std::error_code ec;
  const std::uintmax_t bytes = fs::file_size(path, ec);
  char text[512];
  std::snprintf(text, sizeof text, "%s: %" PRId64 " frames (%.2f s at %g fps), %dx%d %s, %s",
                path.c_str(), video.frames(), double(video.frames()) / s.fps, s.fps, s.width,
                s.height, s.codec.c_str(), ec ? "?" : humanBytes(bytes).c_str());
  return text;
}

}  // namespace flurry::cli
