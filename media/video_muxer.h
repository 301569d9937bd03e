// Internal to media/: one encoder feeding one muxer, writing a temporary file that is renamed
// into place when complete (or stdout, as it comes). Shared by the YUV (MP4, WebM) and GIF
// encoders.
#pragma once

#include <map>
#include <memory>
#include <string>

#include "io/output_file.h"
#include "media/video.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
}

namespace flurry::media {

struct MuxerOptions {
  std::map<std::string, std::string> codec, format;  // AVOptions of the encoder and the muxer
  int threadNice = 0;                                // EncodeSettings::threadNice
};

// FFmpeg's message for an AVERROR code.
std::string avErrorText(int code);

class Muxer {
 public:
  // Opens "<path>.tmp-<pid>.<host>" (stdout for "-") with the container's muxer and `codec` at
  // width x height in pixel format `format`, frame rate fps, tagged BT.709 (primaries, transfer,
  // matrix) in limited range for YUV; a format with alpha marks the track's alpha_mode. Null with a
  // message on failure.
  static std::unique_ptr<Muxer> open(const std::string& path, const std::string& container,
                                     const std::string& codec, int width, int height,
                                     AVPixelFormat format, double fps, const MuxerOptions& options,
                                     std::string& error);
  ~Muxer();  // frees everything; removes the temporary file unless finished
  Muxer(const Muxer&) = delete;
  Muxer& operator=(const Muxer&) = delete;

  // Encodes frame (pts in frames) and writes the packets that come out.
  bool send(const AVFrame* frame, std::string& error);
  // Drains the encoder, writes the trailer, closes and renames onto path.
  bool finish(const std::string& path, std::string& error);

 private:
  Muxer() = default;
  bool drain(std::string& error);
  bool failed(const std::string& what, int code, std::string& error);

  std::string target_;
  std::unique_ptr<io::TempPath> temp_;  // where FFmpeg writes until finish(); null: stdout
  AVFormatContext* format_ = nullptr;
  AVCodecContext* encoder_ = nullptr;
  AVStream* stream_ = nullptr;
  AVPacket* packet_ = nullptr;
  bool headerWritten_ = false, finished_ = false;
};

// The GIF encoder (video_gif.cpp): palettegen over the whole clip, then paletteuse.
std::unique_ptr<VideoEncoder> openGif(const std::string& path, const EncodeSettings& settings,
                                      std::string& error);

}  // namespace flurry::media
