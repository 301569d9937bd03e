// The video options `flurry render` and `flurry encode` share, and the encoder they open.
#pragma once

#include <memory>
#include <string>

#include "media/video.h"

namespace flurry::pipeline {

struct EncodeOptions {
  std::string output, quality = "final", codec, preset;
  int crf = -1;
  // --transparent: frames without a backdrop, their alpha kept in the video (media::
  // EncodeSettings::alpha) and the PNGs.
  bool transparent = false;
  bool draft() const { return quality == "draft"; }
};

// Creates the output's folder and opens the encoder for frames of width x height. Null with a
// message (bad extension, codec or preset with the valid ones listed; folder not writable).
// draft halves the video's size unless the frames are already drawn at the draft size.
// threadNice: media::EncodeSettings::threadNice.
std::unique_ptr<media::VideoEncoder> openVideo(const EncodeOptions& o, int width, int height,
                                               double fps, bool halve, std::string& error,
                                               int threadNice = 0);

// out/snow.mp4 -> out/snow.partial.mp4: where an interrupted clip's frames so far go.
std::string partialPath(const std::string& target);

// "out/snow.mp4: 300 frames (10.00 s at 30 fps), 1280x720 libx264, 8.1 MB"
std::string describeVideo(const std::string& path, const media::VideoEncoder& video);

}  // namespace flurry::pipeline
