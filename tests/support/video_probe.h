// Decodes a video file back with libavformat/libavcodec, to check what flurry wrote: container,
// codec, pixel format, size, frame count, duration, frame rate, colour tags, and (on request)
// every frame as RGBA for PSNR against what went in.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "media/image.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/pixdesc.h>
#include <libswscale/swscale.h>
}

namespace flurry::test {

struct VideoInfo {
  bool opened = false;
  std::string error, container, codec, pixelFormat;
  // The first decoded frame's pixel format: for VP9 with alpha "yuva420p" where the stream's
  // parameters say "yuv420p" (the alpha is not in the VP9 stream itself).
  std::string decodedFormat;
  int width = 0, height = 0;
  std::int64_t frames = 0;     // decoded
  double streamDuration = 0;   // s, from the stream (or the container when the stream has none)
  AVRational frameRate{0, 1};  // avg_frame_rate
  AVColorPrimaries primaries = AVCOL_PRI_UNSPECIFIED;
  AVColorTransferCharacteristic transfer = AVCOL_TRC_UNSPECIFIED;
  AVColorSpace matrix = AVCOL_SPC_UNSPECIFIED;
  AVColorRange range = AVCOL_RANGE_UNSPECIFIED;
};

// One decoded 8-bit plane: width x height samples, row-major (the luma of a yuv420p frame).
struct Plane {
  int width = 0, height = 0;
  std::vector<std::uint8_t> samples;
  int at(int x, int y) const { return samples[std::size_t(y) * width + x]; }
};

// onFrame, if given, receives each decoded frame converted to RGBA (BT.709 matrix, the range the
// stream is tagged with); onLuma its Y plane as decoded, before any conversion.
inline VideoInfo probeVideo(const std::string& path,
                            const std::function<void(const media::Image&)>& onFrame = {},
                            const std::function<void(const Plane&)>& onLuma = {}) {
  VideoInfo info;
  AVFormatContext* format = nullptr;
  if (avformat_open_input(&format, path.c_str(), nullptr, nullptr) < 0) {
    info.error = "cannot open " + path;
    return info;
  }
  avformat_find_stream_info(format, nullptr);
  const int index = av_find_best_stream(format, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  if (index < 0) {
    info.error = "no video stream";
    avformat_close_input(&format);
    return info;
  }
  AVStream* stream = format->streams[index];
  const AVCodecParameters* par = stream->codecpar;
  info.opened = true;
  info.container = format->iformat->name;
  info.codec = avcodec_get_name(par->codec_id);
  const char* pix = av_get_pix_fmt_name(AVPixelFormat(par->format));
  info.pixelFormat = pix ? pix : "";
  info.width = par->width;
  info.height = par->height;
  info.frameRate = stream->avg_frame_rate;
  info.primaries = par->color_primaries;
  info.transfer = par->color_trc;
  info.matrix = par->color_space;
  info.range = par->color_range;
  info.streamDuration = stream->duration != AV_NOPTS_VALUE
                            ? double(stream->duration) * av_q2d(stream->time_base)
                            : double(format->duration) / AV_TIME_BASE;

  // VP9's alpha rides beside each frame (Matroska's BlockAdditional, the track's AlphaMode):
  // FFmpeg's own vp9 decoder drops it, libvpx's decodes it (as `ffmpeg -c:v libvpx-vp9 -i`).
  const AVDictionaryEntry* alphaMode = av_dict_get(stream->metadata, "alpha_mode", nullptr, 0);
  const AVCodec* decoder = nullptr;
  if (par->codec_id == AV_CODEC_ID_VP9 && alphaMode && std::string(alphaMode->value) == "1")
    decoder = avcodec_find_decoder_by_name("libvpx-vp9");
  if (!decoder) decoder = avcodec_find_decoder(par->codec_id);
  AVCodecContext* ctx = avcodec_alloc_context3(decoder);
  avcodec_parameters_to_context(ctx, par);
  avcodec_open2(ctx, decoder, nullptr);
  AVPacket* packet = av_packet_alloc();
  AVFrame* frame = av_frame_alloc();
  SwsContext* sws = nullptr;
  media::Image rgba(par->width, par->height);
  auto receive = [&] {
    while (avcodec_receive_frame(ctx, frame) >= 0) {
      if (info.frames++ == 0) {
        const char* decoded = av_get_pix_fmt_name(AVPixelFormat(frame->format));
        info.decodedFormat = decoded ? decoded : "";
      }
      if (onLuma) {
        Plane y{frame->width, frame->height, {}};
        for (int row = 0; row < y.height; ++row)
          y.samples.insert(y.samples.end(), frame->data[0] + row * frame->linesize[0],
                           frame->data[0] + row * frame->linesize[0] + y.width);
        onLuma(y);
      }
      if (onFrame) {
        sws = sws_getCachedContext(sws, frame->width, frame->height, AVPixelFormat(frame->format),
                                   rgba.width, rgba.height, AV_PIX_FMT_RGBA,
                                   SWS_BILINEAR | SWS_ACCURATE_RND, nullptr, nullptr, nullptr);
        const int* bt709 = sws_getCoefficients(SWS_CS_ITU709);
        sws_setColorspaceDetails(sws, bt709, frame->color_range == AVCOL_RANGE_JPEG, bt709, 1, 0,
                                 1 << 16, 1 << 16);
        std::uint8_t* dst[1] = {rgba.rgba.data()};
        const int dstStride[1] = {4 * rgba.width};
        sws_scale(sws, frame->data, frame->linesize, 0, frame->height, dst, dstStride);
        onFrame(rgba);
      }
      av_frame_unref(frame);
    }
  };
  while (av_read_frame(format, packet) >= 0) {
    if (packet->stream_index == index) {
      avcodec_send_packet(ctx, packet);
      receive();
    }
    av_packet_unref(packet);
  }
  avcodec_send_packet(ctx, nullptr);
  receive();
  sws_freeContext(sws);
  av_frame_free(&frame);
  av_packet_free(&packet);
  avcodec_free_context(&ctx);
  avformat_close_input(&format);
  return info;
}

// PSNR in dB of b against a over the RGB channels (alpha ignored); infinity if identical.
inline double psnrRgb(const media::Image& a, const media::Image& b) {
  double sum = 0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < a.rgba.size(); ++i) {
    if (i % 4 == 3) continue;
    const double d = double(a.rgba[i]) - double(b.rgba[i]);
    sum += d * d;
    ++count;
  }
  if (sum == 0) return INFINITY;
  return 10 * std::log10(255.0 * 255.0 / (sum / double(count)));
}

}  // namespace flurry::test
