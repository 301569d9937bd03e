#include "pipeline/encode_options.h"

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <filesystem>

#include "base/plural.h"
#include "pipeline/progress.h"

namespace flurry::pipeline {

namespace fs = std::filesystem;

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
  s.alpha = o.transparent;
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
  if (target == media::kStdoutPath) return target;  // a pipe has no name to change
  fs::path p(target);
  return (p.parent_path() / (p.stem().string() + ".partial" + p.extension().string())).string();
}

std::string describeVideo(const std::string& path, const media::VideoEncoder& video) {
  const media::EncodeSettings& s = video.settings();
  std::error_code ec;
  const bool piped = path == media::kStdoutPath;
  const std::uintmax_t bytes = piped ? 0 : fs::file_size(path, ec);
  char text[512];
  std::snprintf(text, sizeof text, "%s: %s (%.2f s at %g fps), %dx%d %s, %s",
                piped ? "stdout (Matroska)" : path.c_str(),
                counted(video.frames(), "frame").c_str(), double(video.frames()) / s.fps, s.fps,
                s.width, s.height, s.codec.c_str(), piped || ec ? "?" : humanBytes(bytes).c_str());
  return text;
}

}  // namespace flurry::pipeline
