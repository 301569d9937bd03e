// H.264 and VP9 (in MP4, WebM, Matroska): RGBA -> sws_scale (BT.709 matrix, limited range) ->
// yuv420p16 (yuva420p16 with alpha) -> dither -> yuv420p (yuva420p) -> avcodec_send_frame /
// avcodec_receive_packet -> muxer. ProRes (MOV): RGBA -> sws_scale -> yuv444p10le (yuva444p10le)
// -> the same.
// GIF lives in video_gif.cpp.
#include "media/video.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "media/yuv_dither.h"
#include "video_muxer.h"  // this library's own header

extern "C" {
#include <libavutil/imgutils.h>
#include <libavutil/log.h>
#include <libswscale/swscale.h>
}

namespace flurry::media {
namespace {

namespace fs = std::filesystem;

const char* const kX264Presets[] = {"ultrafast", "superfast", "veryfast", "faster",  "fast",
                                    "medium",    "slow",      "slower",   "veryslow"};
const char* const kVpxDeadlines[] = {"realtime", "good", "best"};

bool isVpx(const std::string& codec) {
  return codec.rfind("libvpx", 0) == 0;
}

bool keepsAlpha(const std::string& codec) {
  return std::find(kAlphaCodecs.begin(), kAlphaCodecs.end(), codec) != kAlphaCodecs.end();
}

// The container's first codec; with alpha its first that keeps alpha (.mkv: libvpx-vp9), or
// the first if none does (checkSettings then says so).
std::string defaultCodec(const std::string& container, bool alpha) {
  const std::vector<std::string> codecs = codecsFor(container);
  if (alpha)
    for (const std::string& c : codecs)
      if (keepsAlpha(c)) return c;
  return codecs.front();
}

template <std::size_t N>
std::string join(const char* const (&names)[N]) {
  std::string out;
  for (const char* name : names) out += (out.empty() ? "" : ", ") + std::string(name);
  return out;
}

template <std::size_t N>
bool contains(const char* const (&names)[N], const std::string& name) {
  return std::find(std::begin(names), std::end(names), name) != std::end(names);
}

class YuvEncoder final : public VideoEncoder {
 public:
  YuvEncoder(const EncodeSettings& settings, std::unique_ptr<Muxer> muxer)
      : VideoEncoder(settings), muxer_(std::move(muxer)) {}
  ~YuvEncoder() override {
    sws_freeContext(sws_);
    av_frame_free(&yuv_);
    av_frame_free(&wide_);
  }

  // What the encoder takes: yuv420p (yuva420p with alpha) for H.264 and VP9, yuv444p10le
  // (yuva444p10le) for ProRes 4444.
  static AVPixelFormat outputFormat(const EncodeSettings& s) {
    if (s.codec == "prores_ks") return s.alpha ? AV_PIX_FMT_YUVA444P10LE : AV_PIX_FMT_YUV444P10LE;
    return s.alpha ? AV_PIX_FMT_YUVA420P : AV_PIX_FMT_YUV420P;
  }

  bool init(std::string& error) {
    const EncodeSettings& s = settings_;
    yuv_ = allocFrame(outputFormat(s), s);
    // The 8-bit formats go through 16 bits and the dither; ProRes' 10 bits take swscale's output
    // as it is (a dither would add nothing at 10 bits).
    const bool dithered = s.codec != "prores_ks";
    if (dithered) wide_ = allocFrame(s.alpha ? AV_PIX_FMT_YUVA420P16 : AV_PIX_FMT_YUV420P16, s);
    if (!yuv_ || (dithered && !wide_)) return fail("out of memory", error);
    // Area averaging when draft halves the size; bilinear otherwise (only the chroma is
    // resampled then). The source is full-range RGB; the destination gets the BT.709 matrix in
    // limited (MPEG) range, the tags written by the muxer. swscale writes 16 bits a sample so
    // that the averaging and the matrix keep their fractions for the dither to round.
    const int flags = s.width < s.inputWidth ? SWS_AREA : SWS_BILINEAR;
    sws_ = sws_getContext(s.inputWidth, s.inputHeight, AV_PIX_FMT_RGBA, s.width, s.height,
                          AVPixelFormat(scaled()->format), flags, nullptr, nullptr, nullptr);
    if (!sws_)
      return fail("swscale cannot convert RGBA to the encoder's format at this size", error);
    const int* bt709 = sws_getCoefficients(SWS_CS_ITU709);
    sws_setColorspaceDetails(sws_, bt709, 1, bt709, 0, 0, 1 << 16, 1 << 16);
    const double amplitude = yuvDitherAmplitude(s.quality);
    for (int plane = 0; dithered && plane < 3; ++plane)
      dither_.emplace_back(plane, plane ? s.width / 2 : s.width, plane ? s.height / 2 : s.height,
                           amplitude);
    return true;
  }

  bool encodeFrame(const Image& frame, std::string& error) override {
    if (av_frame_make_writable(yuv_) < 0) return fail("out of memory", error);
    const std::uint8_t* src[1] = {frame.rgba.data()};
    const int srcStride[1] = {4 * frame.width};
    sws_scale(sws_, src, srcStride, 0, frame.height, scaled()->data, scaled()->linesize);
    for (std::size_t plane = 0; plane < dither_.size(); ++plane)
      dither_[plane].apply(reinterpret_cast<const std::uint16_t*>(wide_->data[plane]),
                           wide_->linesize[plane] / 2, yuv_->data[plane], yuv_->linesize[plane]);
    if (wide_ && settings_.alpha) roundAlpha();
    yuv_->pts = frames_;
    if (!muxer_->send(yuv_, error)) return false;
    ++frames_;
    return true;
  }

  bool close(const std::string& path, std::string& error) override {
    return muxer_->finish(path, error);
  }

 private:
  static bool fail(const std::string& message, std::string& error) {
    error = message;
    return false;
  }
  AVFrame* scaled() const { return wide_ ? wide_ : yuv_; }  // what swscale writes
  // The alpha plane is rounded, not dithered: a transparent background must stay exactly 0 (and
  // an opaque particle 255), which noise of +-2 steps would not leave it.
  void roundAlpha() {
    for (int y = 0; y < settings_.height; ++y) {
      const auto* src = reinterpret_cast<const std::uint16_t*>(
          wide_->data[3] + std::ptrdiff_t(y) * wide_->linesize[3]);
      std::uint8_t* dst = yuv_->data[3] + std::ptrdiff_t(y) * yuv_->linesize[3];
      for (int x = 0; x < settings_.width; ++x)
        dst[x] = std::uint8_t((src[x] * 255u + 32767u) / 65535u);
    }
  }
  static AVFrame* allocFrame(AVPixelFormat format, const EncodeSettings& s) {
    AVFrame* frame = av_frame_alloc();
    if (!frame) return nullptr;
    frame->format = format;
    frame->width = s.width;
    frame->height = s.height;
    if (av_frame_get_buffer(frame, 0) < 0) av_frame_free(&frame);
    return frame;
  }
  std::unique_ptr<Muxer> muxer_;
  SwsContext* sws_ = nullptr;
  AVFrame* yuv_ = nullptr;
  AVFrame* wide_ = nullptr;  // null: no dither (ProRes)
  std::vector<PlaneDither> dither_;
};

// Codec options by quality: x264 veryfast/CRF 23 (draft) and slow/CRF 19 tuned for SSIM
// (final); VP9 realtime/CRF 36 and good/CRF 30 in constant-quality mode. The final x264 setting
// is the lowest bit rate measured that keeps SSIM >= 0.98 against the frames for snow (11.6
// Mbit/s, 0.983) and fireworks (2.1 Mbit/s, 0.995); CRF 20 gives snow 0.9794
// (docs/performance.md, 2026-12-21). `tune ssim` (psy-rd off, auto-variance AQ) takes 3%
// fewer bits than plain slow for about the same SSIM; every other option tried (AQ mode and
// strength, deblock, mb-tree, qcomp, chroma QP offset, DCT decimation) lay on the same curve of
// SSIM against bit rate, and preset slower saved ~3% for twice the encode time. The tune is for
// libx264 only: libx265 was not measured. --crf and --preset replace the CRF and the preset and
// keep the tune.
MuxerOptions codecOptions(const EncodeSettings& s) {
  const bool draft = s.quality == Quality::Draft;
  // ProRes 4444 (with or without alpha) at the encoder's own quantiser; "apl0" is the vendor
  // tag QuickTime and Final Cut expect of a ProRes file.
  if (s.codec == "prores_ks") return {{{"profile", "4444"}, {"vendor", "apl0"}}, {}};
  if (!isVpx(s.codec)) {
    MuxerOptions o;
    o.codec["preset"] = s.preset.empty() ? std::string(draft ? "veryfast" : "slow") : s.preset;
    o.codec["crf"] = std::to_string(s.crf >= 0 ? s.crf : draft ? 23 : 19);
    if (!draft && s.codec == "libx264") o.codec["tune"] = "ssim";
    // Draft: no dead zone, so that x264 keeps the small coefficients of faint flakes and of the
    // dither instead of rounding them to zero (docs/performance.md, 2026-12-22).
    if (draft && s.codec == "libx264") o.codec["x264-params"] = "deadzone-inter=0:deadzone-intra=0";
    return o;
  }
  // Constant quality: CRF with no bit-rate cap (b = 0).
  return {{{"deadline", s.preset.empty() ? std::string(draft ? "realtime" : "good") : s.preset},
           {"cpu-used", draft ? "8" : "4"},
           {"crf", std::to_string(s.crf >= 0 ? s.crf
                                  : draft    ? 36
                                             : 30)},
           {"row-mt", "1"},
           {"b", "0"}},
          {}};
}

// A problem with the settings, with the valid choices; empty if they are fine.
std::string checkSettings(const std::string& path, const std::string& container,
                          const EncodeSettings& s) {
  if (container.empty())
    return path + ": unknown video extension; use one of " + videoExtensionList() +
           " (or --frames DIR for PNG frames)";
  const std::vector<std::string> codecs = codecsFor(container);
  if (std::find(codecs.begin(), codecs.end(), s.codec) == codecs.end()) {
    std::string list;
    for (const std::string& c : codecs) list += (list.empty() ? "" : ", ") + c;
    return "--codec '" + s.codec + "' cannot go into ." + container + "; use one of " + list;
  }
  if (!avcodec_find_encoder_by_name(s.codec.c_str()))
    return "--codec '" + s.codec + "': this FFmpeg has no such encoder";
  if (s.alpha)
    if (std::string problem = alphaProblem(path, s.codec); !problem.empty()) return problem;
  if (s.codec == "prores_ks" && (s.crf >= 0 || !s.preset.empty()))
    return "--crf and --preset do not apply to ProRes (.mov): profile 4444 at its own quantiser";
  if (container == "gif") {
    if (s.crf >= 0 || !s.preset.empty())
      return "--crf and --preset do not apply to .gif (a palette of 256 colours, lossless)";
    return "";
  }
  if (!s.preset.empty()) {
    if (isVpx(s.codec) && !contains(kVpxDeadlines, s.preset))
      return "--preset '" + s.preset + "' is not a VP8/VP9 deadline; use one of " +
             join(kVpxDeadlines);
    if (!isVpx(s.codec) && !contains(kX264Presets, s.preset))
      return "--preset '" + s.preset + "' is not an x264/x265 preset; use one of " +
             join(kX264Presets);
  }
  const int maxCrf = isVpx(s.codec) ? 63 : 51;
  if (s.crf > maxCrf)
    return "--crf " + std::to_string(s.crf) + " is out of range for " + s.codec + "; use 0.." +
           std::to_string(maxCrf) + " (lower is better)";
  return "";
}

}  // namespace

// x264 flattens a dither of one step (the renderer's) into bands again: at CRF 19 a residual of
// +-1 rounds to no coefficient at all. A stronger dither survives; 2 steps was the least that
// did at final (the fireworks sky's longest flat run 160 -> 26 rows, 1.6x the bytes), draft's
// CRF 23 at half size needed 4 (104 -> 30 rows). The alternatives measured: x264 aq-mode 3 and
// tune grain (still 98 and 149 rows), and 10-bit H.264 (smooth in its own bits, but browsers
// and QuickTime do not play High 10, and an 8-bit display bands it again unless the player
// dithers).
double yuvDitherAmplitude(Quality quality) {
  return quality == Quality::Draft ? 4.0 : 2.0;
}

Status VideoEncoder::write(const Image& frame) {
  std::string error;
  if (!checkSize(frame, error)) return badInput(error);
  if (!encodeFrame(frame, error)) return ioError(error);
  return {};
}

Status VideoEncoder::finish(const std::string& path) {
  std::string error;
  if (!close(path, error)) return ioError(error);
  return {};
}

bool VideoEncoder::checkSize(const Image& frame, std::string& error) const {
  if (frame.width == settings_.inputWidth && frame.height == settings_.inputHeight) return true;
  error = "frame " + std::to_string(frames_) + " is " + std::to_string(frame.width) + "x" +
          std::to_string(frame.height) + ", the video's frames are " +
          std::to_string(settings_.inputWidth) + "x" + std::to_string(settings_.inputHeight);
  return false;
}

namespace {

// ".mp4". (append, not "." + string: GCC 12 inlines that into a false -Wrestrict.)
std::string dotted(const VideoContainer& c) {
  return std::string(".").append(c.name);
}

// "a, b, c" with `last` before the last item.
template <typename Item>
std::string joinContainers(std::string_view last, Item item) {
  std::string out;
  for (std::size_t k = 0; k < kVideoContainers.size(); ++k) {
    if (k > 0) out += k + 1 == kVideoContainers.size() ? last : ", ";
    out += item(kVideoContainers[k]);
  }
  return out;
}

}  // namespace

std::string containerFor(const std::string& path) {
  if (path == kStdoutPath) return "mkv";
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  for (const VideoContainer& c : kVideoContainers)
    if (ext == dotted(c)) return std::string(c.name);
  return "";
}

std::string videoExtensionList(std::string_view last) {
  return joinContainers(last, [](const VideoContainer& c) {
    std::string out = dotted(c);
    if (!c.stream.empty()) out += " (" + std::string(c.stream) + ")";
    return out;
  });
}

std::string videoExtensions(std::string_view last) {
  return joinContainers(last, dotted);
}

std::string videoCodecList() {
  return joinContainers(", ", [](const VideoContainer& c) {
    std::string out;
    for (std::string_view codec : c.codecs)
      if (!codec.empty()) out += (out.empty() ? "" : " or ") + std::string(codec);
    return out + " (" + dotted(c) + ")";
  });
}

std::string alphaOutputList() {
  return ".webm (VP9), .mov (ProRes 4444), .mkv or -o - (VP9), or PNG (a still, "
         "--frames)";
}

std::string alphaProblem(const std::string& path, const std::string& codec) {
  const std::string container = containerFor(path);
  if (container.empty()) return "";
  const std::string chosen = codec.empty() ? defaultCodec(container, true) : codec;
  if (keepsAlpha(chosen)) return "";
  return (path == kStdoutPath ? std::string("-o - (Matroska)") : path) + ": " + chosen +
         " has no alpha; --transparent needs " + alphaOutputList();
}

std::vector<std::string> codecsFor(const std::string& container) {
  std::vector<std::string> out;
  for (const VideoContainer& c : kVideoContainers)
    if (c.name == container)
      for (std::string_view codec : c.codecs)
        if (!codec.empty()) out.emplace_back(codec);
  return out;
}

std::unique_ptr<VideoEncoder> VideoEncoder::open(const std::string& path,
                                                 const EncodeSettings& requested,
                                                 std::string& error) {
  av_log_set_level(AV_LOG_ERROR);  // x264's statistics and the muxer's notes are not for users
  EncodeSettings s = requested;
  const std::string container = containerFor(path);
  if (s.codec.empty() && !container.empty()) s.codec = defaultCodec(container, s.alpha);
  error = checkSettings(path, container, s);
  if (!error.empty()) return nullptr;
  if (s.width <= 0) s.width = s.inputWidth;
  if (s.height <= 0) s.height = s.inputHeight;
  if (container == "gif") return openGif(path, s, error);
  // 4:2:0 halves the chroma planes: H.264 and VP9 want even sizes.
  s.width = std::max(2, s.width & ~1);
  s.height = std::max(2, s.height & ~1);

  MuxerOptions options = codecOptions(s);
  options.threadNice = s.threadNice;
  if (container == "mp4") options.format["movflags"] = "+faststart";  // index first: streams
  auto muxer = Muxer::open(path, container, s.codec, s.width, s.height, YuvEncoder::outputFormat(s),
                           s.fps, options, error);
  if (!muxer) return nullptr;
  auto encoder = std::make_unique<YuvEncoder>(s, std::move(muxer));
  if (!encoder->init(error)) return nullptr;
  return encoder;
}

}  // namespace flurry::media
