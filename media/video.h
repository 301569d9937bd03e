// Video files from RGBA frames, encoded in-process with FFmpeg's libraries: H.264 in MP4, VP9 in
// WebM, ProRes 4444 in MOV, any of the first two in Matroska (also to stdout, "-"), and GIF with
// one palette built from the whole clip. With EncodeSettings::alpha the frames' alpha goes into
// the video (VP9's yuva420p, ProRes' yuva444p10le). Frames go in one at a time and the
// clip is never held in memory (the GIF's second pass reads a spool file beside the output).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "media/image.h"

namespace flurry::media {

enum class Quality { Draft, Final };

struct EncodeSettings {
  int inputWidth = 0, inputHeight = 0;  // of the frames given to write()
  int width = 0, height = 0;            // of the video; 0 = the input's (H.264/VP9 round to even)
  double fps = 30;
  Quality quality = Quality::Final;
  std::string codec;   // empty: the container's default (libx264, libvpx-vp9, gif)
  std::string preset;  // empty: by quality. x264/x265: veryfast..slow; VP9: realtime|good|best
  int crf = -1;        // -1: by quality (x264 23 draft / 19 final; VP9 36 / 30)
  // The encoder's own threads (x264's frame threads and lookahead, libvpx's) run this much nicer
  // than the thread that opens it (0: as nice). `flurry render` draws on its calling thread,
  // the pipeline's critical path, while the encoder has frames queued and can wait.
  int threadNice = 0;
  // Keep the frames' alpha (straight, not premultiplied: `flurry render --transparent`). Only
  // the codecs of kAlphaCodecs carry it; open refuses the others with the list.
  bool alpha = false;
};

// The encoders that keep alpha, each with its pixel format: libvpx-vp9 (yuva420p, in .webm and
// .mkv) and prores_ks (ProRes 4444, yuva444p10le, in .mov).
inline constexpr std::array<std::string_view, 2> kAlphaCodecs = {"libvpx-vp9", "prores_ks"};
// "-": the video goes to stdout, as Matroska, for a pipe (`flurry render -o - | ffplay -`).
inline constexpr std::string_view kStdoutPath = "-";
// What carries alpha, for messages and the help: ".webm (VP9), .mov (ProRes 4444), .mkv or
// -o - (VP9), or PNG (a still, --frames)".
std::string alphaOutputList();
// Why `path` (with `codec`, empty: the container's default) cannot keep alpha; empty if it can,
// or if the path is no video at all (checked when it is opened).
std::string alphaProblem(const std::string& path, const std::string& codec);

// The amplitude, in 8-bit steps, of the triangular dither that rounds the 16-bit YUV to the 8
// bits H.264 and VP9 are given (media/yuv_dither.h): 2 at final, 4 at draft, the least that kept
// a dark gradient free of bands after x264 (docs/performance.md, 2026-12-22).
double yuvDitherAmplitude(Quality quality);

// The containers a video may be written in: the one list that the extension check, the
// encoder, the help texts and their messages read (docs/commands.md names each, tested).
struct VideoContainer {
  std::string_view name;    // the extension without its dot
  std::string_view muxer;   // FFmpeg's muxer
  std::string_view stream;  // what the help says it holds ("H.264"); empty: nothing to say
  // The encoders it takes, its default first; an empty entry is none.
  std::array<std::string_view, 4> codecs;
};

// Matroska takes what MP4 and WebM take, H.264 first as in .mp4 (with alpha: VP9, the first of
// its codecs that keeps it).
inline constexpr std::array kVideoContainers = {
    VideoContainer{"mp4", "mp4", "H.264", {"libx264", "libx265", "", ""}},
    VideoContainer{"webm", "webm", "VP9", {"libvpx-vp9", "libvpx", "", ""}},
    VideoContainer{"mov", "mov", "ProRes 4444", {"prores_ks", "", "", ""}},
    VideoContainer{
        "mkv", "matroska", "H.264 or VP9", {"libx264", "libx265", "libvpx-vp9", "libvpx"}},
    VideoContainer{"gif", "gif", "", {"gif", "", "", ""}},
};

// The container a path's extension names (in any case): "mp4", "webm", "mov", "mkv", "gif"
// ("mkv" for "-", stdout), or empty if none of kVideoContainers.
std::string containerFor(const std::string& path);
// What a user may ask for, for messages and --help, `last` before the last item:
// ".mp4 (H.264), .webm (VP9), .gif" ...
std::string videoExtensionList(std::string_view last = ", ");
// ... ".mp4, .webm, .gif" ...
std::string videoExtensions(std::string_view last = ", ");
// ... and "libx264 or libx265 (.mp4), libvpx-vp9 or libvpx (.webm), gif (.gif)".
std::string videoCodecList();
std::vector<std::string> codecsFor(const std::string& container);

// Raises the calling thread's nice value by `more` (> 0; lowering needs privileges). Threads it
// creates afterwards inherit the new value. A failure leaves it as it was: only speed is at stake.
void makeThreadNicer(int more);

class VideoEncoder {
 public:
  // Checks the settings and opens "<path>.tmp-<pid>.<host>" (in path's folder) for writing, or
  // stdout for "-". Null with a message that lists the valid choices on a bad extension, codec
  // or preset, alpha asked of a codec without it, or if the folder cannot be written.
  static std::unique_ptr<VideoEncoder> open(const std::string& path, const EncodeSettings& settings,
                                            std::string& error);
  virtual ~VideoEncoder() = default;  // an unfinished encoder removes its temporary file
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  // Encodes one frame of inputWidth x inputHeight (BadInput for another size). An Io error when
  // encoding or writing failed (a full disk, say): the encoder is then unusable and its
  // temporary file goes with it.
  Status write(const Image& frame);
  // Flushes the encoder, writes the trailer and renames the temporary file onto `path` (the
  // target given to open, or another name such as "NAME.partial.mp4"). Io on failure.
  Status finish(const std::string& path);

  std::int64_t frames() const { return frames_; }
  const EncodeSettings& settings() const { return settings_; }

 protected:
  explicit VideoEncoder(const EncodeSettings& settings) : settings_(settings) {}
  // The encoders' own steps behind write and finish: false with a message. Once open has
  // checked the settings, what fails is the encoder or the file system, never the input.
  virtual bool encodeFrame(const Image& frame, std::string& error) = 0;
  virtual bool close(const std::string& path, std::string& error) = 0;
  // False with a message when `frame` is not inputWidth x inputHeight.
  bool checkSize(const Image& frame, std::string& error) const;
  EncodeSettings settings_;
  std::int64_t frames_ = 0;
};

}  // namespace flurry::media
