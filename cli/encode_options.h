// The video options `flurry render` and `flurry encode` share, and what both do with them.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <memory>
#include <string>

#include "cli/frame_pipeline.h"
#include "media/video.h"

namespace flurry::cli {

struct EncodeOptions {
  std::string output, quality = "final", codec, preset;
  int crf = -1;
  bool draft() const { return quality == "draft"; }
};

// -o/--output, --quality, --crf, --preset, --codec on cmd.
void addEncodeOptions(CLI::App* cmd, EncodeOptions& o, const std::string& outputHelp);

// Creates the output's folder and opens the encoder for frames of width x height. Null with a
// message (bad extension, codec or preset with the valid ones listed; folder not writable).
// draft halves the video's size unless the frames are already drawn at the draft size.
// threadNice: media::EncodeSettings::threadNice.
std::unique_ptr<media::VideoEncoder> openVideo(const EncodeOptions& o, int width, int height,
                                               double fps, bool halve, std::string& error,
                                               int threadNice = 0);

// out/snow.mp4 -> out/snow.partial.mp4: where an interrupted clip's frames so far go.
std::string partialPath(const std::string& target);

// "flurry render: interrupted before the first frame; nothing was written" on stderr; returns
// kInterruptedExit.
int reportInterruptedBeforeFrames(const char* command);

// After the frame loop of `command` ("flurry render"): drains the pipeline and finishes its
// video under `output` (empty: the pipeline has none), or under partialPath(output) when
// `interrupted`. Prints why it failed, or what an interruption kept. Returns kOk,
// kInterruptedExit or kBadInput; `path` is where the video went.
int finishClip(FramePipeline& pipeline, const char* command, const std::string& output,
               bool interrupted, std::string& path);

// "out/snow.mp4: 300 frames (10.00 s at 30 fps), 1280x720 libx264, 8.1 MB"
std::string describeVideo(const std::string& path, const media::VideoEncoder& video);

}  // namespace flurry::cli
