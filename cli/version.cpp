#include "cli/version.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavutil/avutil.h>
}

#include <string_view>

#include "render/context.h"

#ifndef FLURRY_GIT_COMMIT
#define FLURRY_GIT_COMMIT "unknown"
#endif

namespace flurry::cli {
namespace {

std::string dotted(unsigned version) {
  return std::to_string(version >> 16) + "." + std::to_string((version >> 8) & 0xff) + "." +
         std::to_string(version & 0xff);
}

std::string glRenderer() {
  render::ContextResult context = render::createContext(render::Backend::Auto);
  if (!context) return "none (" + context.error().message + ")";
  const GLubyte* renderer = (*context)->gl().GetString(GL_RENDERER);
  const GLubyte* version = (*context)->gl().GetString(GL_VERSION);
  if (!renderer || !version) return "unknown";
  return std::string(reinterpret_cast<const char*>(renderer)) + ", OpenGL " +
         reinterpret_cast<const char*>(version) + " (" + (*context)->backendName() + ")";
}

// The x264 line of the SEI that x264 writes into its first frame ("x264 - core 164 r3095
// baee400 - H.264/MPEG-4 AVC codec ..."): libavcodec links x264 without saying which build,
// and x264.h is not installed (no -dev package is needed to run), so one 16x16 frame is encoded.
std::string parseX264Build(std::string_view data) {
  const std::size_t at = data.find("x264 - core ");
  if (at == std::string_view::npos) return {};
  const std::size_t end = data.find(" - H.264", at);
  return std::string(data.substr(at + 7, end == std::string_view::npos ? 24 : end - at - 7));
}

std::string encodeOneFrame(AVCodecContext* c, AVFrame* frame, AVPacket* packet) {
  std::string found;
  for (AVFrame* f : {frame, static_cast<AVFrame*>(nullptr)}) {
    if (avcodec_send_frame(c, f) < 0) break;
    while (found.empty() && avcodec_receive_packet(c, packet) == 0) {
      found = parseX264Build({reinterpret_cast<const char*>(packet->data), size_t(packet->size)});
      av_packet_unref(packet);
    }
  }
  return found;
}

std::string x264Build() {
  const AVCodec* codec = avcodec_find_encoder_by_name("libx264");
  if (!codec) return "not in this libavcodec";
  AVCodecContext* c = avcodec_alloc_context3(codec);
  AVFrame* frame = av_frame_alloc();
  AVPacket* packet = av_packet_alloc();
  std::string found;
  c->width = c->height = 16;
  c->pix_fmt = AV_PIX_FMT_YUV420P;
  c->time_base = {1, 30};
  frame->width = frame->height = 16;
  frame->format = AV_PIX_FMT_YUV420P;
  av_log_set_level(AV_LOG_ERROR);  // x264's "using cpu capabilities" lines are not the answer
  if (avcodec_open2(c, codec, nullptr) == 0 && av_frame_get_buffer(frame, 0) == 0) {
    for (int plane = 0; plane < 3; ++plane)
      for (int y = 0; y < (plane ? 8 : 16); ++y)
        std::fill_n(frame->data[plane] + y * frame->linesize[plane], plane ? 8 : 16, 128);
    found = encodeOneFrame(c, frame, packet);
  }
  av_packet_free(&packet);
  av_frame_free(&frame);
  avcodec_free_context(&c);
  return found.empty() ? "libx264 (build not reported)" : found;
}

}  // namespace

std::string versionText() {
  return "flurry " FLURRY_VERSION " (git " FLURRY_GIT_COMMIT
         ")\n"
         "GL: " +
         glRenderer() +
         "\n"
         "FFmpeg " +
         av_version_info() + ", libavcodec " + dotted(avcodec_version()) +
         "\n"
         "x264: " +
         x264Build();
}

}  // namespace flurry::cli
