// GIF with one palette for the whole clip, in two passes over the frames without holding them:
// pass 1 feeds each frame to libavfilter's palettegen (a colour histogram, constant memory) and
// appends it to a spool file beside the output; finish() takes the palette and sends the
// spooled frames through paletteuse (Sierra dithering) into the GIF encoder. A palette per
// frame (palettegen stats_mode=single) would stream in one pass but flickers: rejected.

#include <algorithm>
#include <cstdio>
#include <vector>

#include "io/output_file.h"
#include "video_muxer.h"  // this library's own header

extern "C" {
#include <libavfilter/avfilter.h>
#include <libavfilter/buffersink.h>
#include <libavfilter/buffersrc.h>
#include <libavutil/opt.h>
}

namespace flurry::media {
namespace {

// A filter graph with named buffer sources and one buffer sink "out".
class FilterGraph {
 public:
  ~FilterGraph() { avfilter_graph_free(&graph_); }

  // `sources` are "name=buffer arguments"; description links them to [out].
  bool build(const std::vector<std::pair<std::string, std::string>>& sources,
             const std::string& description, std::string& error) {
    graph_ = avfilter_graph_alloc();
    if (!graph_) return fail("out of memory", error);
    AVFilterInOut* outputs = nullptr;
    for (const auto& [name, args] : sources) {
      AVFilterContext* src = nullptr;
      int rc = avfilter_graph_create_filter(&src, avfilter_get_by_name("buffer"), name.c_str(),
                                            args.c_str(), nullptr, graph_);
      if (rc < 0) return fail("buffer source: " + avErrorText(rc), error);
      sources_.push_back(src);
      AVFilterInOut* io = avfilter_inout_alloc();
      io->name = av_strdup(name.c_str());
      io->filter_ctx = src;
      io->pad_idx = 0;
      io->next = outputs;
      outputs = io;
    }
    int rc = avfilter_graph_create_filter(&sink_, avfilter_get_by_name("buffersink"), "out",
                                          nullptr, nullptr, graph_);
    if (rc < 0) return fail("buffer sink: " + avErrorText(rc), error);
    AVFilterInOut* inputs = avfilter_inout_alloc();
    inputs->name = av_strdup("out");
    inputs->filter_ctx = sink_;
    inputs->pad_idx = 0;
    inputs->next = nullptr;
    rc = avfilter_graph_parse_ptr(graph_, description.c_str(), &inputs, &outputs, nullptr);
    avfilter_inout_free(&inputs);
    avfilter_inout_free(&outputs);
    if (rc < 0) return fail("filter graph '" + description + "': " + avErrorText(rc), error);
    rc = avfilter_graph_config(graph_, nullptr);
    if (rc < 0) return fail("filter graph '" + description + "': " + avErrorText(rc), error);
    return true;
  }

  // Pushes frame (null: end of stream) into source k and runs the graph on it at once, so
  // nothing queues up inside.
  bool push(int k, AVFrame* frame, std::string& error) {
    int rc = av_buffersrc_add_frame_flags(sources_[k], frame, AV_BUFFERSRC_FLAG_PUSH);
    return rc >= 0 || fail("filtering: " + avErrorText(rc), error);
  }
  // 1 with a frame, 0 when none is ready yet or the stream ended, -1 on error.
  int pull(AVFrame* frame, std::string& error) {
    int rc = av_buffersink_get_frame(sink_, frame);
    if (rc == AVERROR(EAGAIN) || rc == AVERROR_EOF) return 0;
    if (rc >= 0) return 1;
    fail("filtering: " + avErrorText(rc), error);
    return -1;
  }

 private:
  static bool fail(const std::string& message, std::string& error) {
    error = message;
    return false;
  }
  AVFilterGraph* graph_ = nullptr;
  std::vector<AVFilterContext*> sources_;
  AVFilterContext* sink_ = nullptr;
};

std::string bufferArgs(int width, int height, AVPixelFormat format, double fps) {
  const AVRational rate = av_d2q(fps, 1000000);
  return "video_size=" + std::to_string(width) + "x" + std::to_string(height) +
         ":pix_fmt=" + std::to_string(int(format)) + ":time_base=" + std::to_string(rate.den) +
         "/" + std::to_string(rate.num) + ":pixel_aspect=1/1";
}

class GifEncoder final : public VideoEncoder {
 public:
  GifEncoder(const EncodeSettings& settings, std::unique_ptr<Muxer> muxer, std::string spoolPath)
      : VideoEncoder(settings), muxer_(std::move(muxer)), spoolPath_(std::move(spoolPath)) {}
  ~GifEncoder() override {
    if (spool_) std::fclose(spool_);
    std::remove(spoolPath_.c_str());
    av_frame_free(&frame_);
  }

  bool init(std::string& error) {
    spool_ = std::fopen(spoolPath_.c_str(), "w+b");
    if (!spool_) {
      error = spoolPath_ + ": cannot write the GIF's spool file here";
      return false;
    }
    frame_ = av_frame_alloc();
    if (!frame_) {
      error = "out of memory";
      return false;
    }
    return stats_.build({{"in", inputArgs()}}, "[in]" + scale() + ",palettegen=stats_mode=full",
                        error);
  }

  bool encodeFrame(const Image& image, std::string& error) override {
    if (std::fwrite(image.rgba.data(), 1, image.rgba.size(), spool_) != image.rgba.size()) {
      error = spoolPath_ + ": writing the GIF's spool file failed (disk full?)";
      return false;
    }
    if (!fillFrame(image.rgba.data(), frames_, error) || !stats_.push(0, frame_, error))
      return false;
    ++frames_;
    return true;
  }

  bool close(const std::string& path, std::string& error) override {
    if (frames_ == 0) {
      error = "no frames to make a GIF of";
      return false;
    }
    FilterGraph dither;
    AVFrame* palette = av_frame_alloc();
    bool ok = palette && stats_.push(0, nullptr, error) && stats_.pull(palette, error) == 1;
    ok = ok &&
         dither.build({{"in", inputArgs()},
                       {"palette", bufferArgs(palette->width, palette->height,
                                              AVPixelFormat(palette->format), settings_.fps)}},
                      "[in]" + scale() + "[x];[x][palette]paletteuse=dither=sierra2_4a", error);
    ok = ok && dither.push(1, palette, error) && dither.push(1, nullptr, error);
    av_frame_free(&palette);
    if (!ok) {
      if (error.empty()) error = "palettegen gave no palette";
      return false;
    }
    std::rewind(spool_);
    std::vector<std::uint8_t> rgba(std::size_t(settings_.inputWidth) * settings_.inputHeight * 4);
    AVFrame* out = av_frame_alloc();
    for (std::int64_t i = 0; ok && i < frames_; ++i) {
      ok = std::fread(rgba.data(), 1, rgba.size(), spool_) == rgba.size();
      if (!ok) error = spoolPath_ + ": reading the GIF's spool file back failed";
      ok = ok && fillFrame(rgba.data(), i, error) && dither.push(0, frame_, error) &&
           sendReady(dither, out, error);
    }
    ok = ok && dither.push(0, nullptr, error) && sendReady(dither, out, error);
    av_frame_free(&out);
    return ok && muxer_->finish(path, error);
  }

 private:
  std::string inputArgs() const {
    return bufferArgs(settings_.inputWidth, settings_.inputHeight, AV_PIX_FMT_RGBA, settings_.fps);
  }
  // Area averaging to the GIF's size, if it differs from the frames'.
  std::string scale() const {
    const EncodeSettings& s = settings_;
    if (s.width == s.inputWidth && s.height == s.inputHeight) return "null";
    return "scale=" + std::to_string(s.width) + ":" + std::to_string(s.height) + ":flags=area";
  }

  bool fillFrame(const std::uint8_t* rgba, std::int64_t pts, std::string& error) {
    av_frame_unref(frame_);
    frame_->format = AV_PIX_FMT_RGBA;
    frame_->width = settings_.inputWidth;
    frame_->height = settings_.inputHeight;
    if (av_frame_get_buffer(frame_, 0) < 0) {
      error = "out of memory";
      return false;
    }
    const int row = 4 * settings_.inputWidth;
    for (int y = 0; y < settings_.inputHeight; ++y)
      std::copy_n(rgba + std::size_t(y) * row, row, frame_->data[0] + y * frame_->linesize[0]);
    frame_->pts = pts;
    return true;
  }

  // Encodes every paletted frame the graph has ready.
  bool sendReady(FilterGraph& graph, AVFrame* out, std::string& error) {
    for (;;) {
      const int got = graph.pull(out, error);
      if (got <= 0) return got == 0;
      const bool ok = muxer_->send(out, error);
      av_frame_unref(out);
      if (!ok) return false;
    }
  }

  std::unique_ptr<Muxer> muxer_;
  std::string spoolPath_;
  std::FILE* spool_ = nullptr;
  AVFrame* frame_ = nullptr;
  FilterGraph stats_;
};

}  // namespace

std::unique_ptr<VideoEncoder> openGif(const std::string& path, const EncodeSettings& settings,
                                      std::string& error) {
  auto muxer = Muxer::open(path, "gif", "gif", settings.width, settings.height, AV_PIX_FMT_PAL8,
                           settings.fps, MuxerOptions{{}, {{"loop", "0"}}}, error);
  if (!muxer) return nullptr;
  auto encoder =
      std::make_unique<GifEncoder>(settings, std::move(muxer), io::temporaryName(path, ".spool-"));
  if (!encoder->init(error)) return nullptr;
  return encoder;
}

}  // namespace flurry::media
