#include "video_muxer.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <thread>

extern "C" {
#include <libavutil/opt.h>
#include <libavutil/pixdesc.h>
}

namespace flurry::media {

void makeThreadNicer(int more) {
  if (more <= 0) return;
  // On Linux the nice value belongs to each thread: PRIO_PROCESS with the thread's id.
  const id_t self = id_t(gettid());
  errno = 0;
  const int now = getpriority(PRIO_PROCESS, self);
  if (errno == 0) setpriority(PRIO_PROCESS, self, std::min(19, now + more));
}

// The muxer of a kVideoContainers name ("mkv" -> "matroska").
std::string muxerName(const std::string& container) {
  for (const VideoContainer& c : kVideoContainers)
    if (c.name == container) return std::string(c.muxer);
  return container;
}

// YUV, not RGB nor a palette (GIF's): tagged BT.709 limited range, as swscale converted it.
bool isYuv(AVPixelFormat format) {
  const AVPixFmtDescriptor* d = av_pix_fmt_desc_get(format);
  return d && !(d->flags & (AV_PIX_FMT_FLAG_RGB | AV_PIX_FMT_FLAG_PAL)) && d->nb_components >= 3;
}

std::string avErrorText(int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {0};
  av_strerror(code, text, sizeof text);
  return text;
}

std::unique_ptr<Muxer> Muxer::open(const std::string& path, const std::string& container,
                                   const std::string& codec, int width, int height,
                                   AVPixelFormat pixelFormat, double fps,
                                   const MuxerOptions& options, std::string& error) {
  std::unique_ptr<Muxer> m(new Muxer());
  m->target_ = path;
  // stdout is written as it comes, with no temporary to rename: a reader of the pipe sees the
  // frames at once, and Matroska (unlike MP4's index at the end) needs no seek back.
  const bool toStdout = path == kStdoutPath;
  if (!toStdout) m->temp_ = std::make_unique<io::TempPath>(path);
  // The temporary name is the muxer's URL: MP4's faststart reopens it to move the index.
  const std::string url = toStdout ? std::string("pipe:1") : m->temp_->path();
  int rc = avformat_alloc_output_context2(&m->format_, nullptr, muxerName(container).c_str(),
                                          url.c_str());
  if (rc < 0) {
    m->failed("no muxer for ." + container, rc, error);
    return nullptr;
  }
  const AVCodec* found = avcodec_find_encoder_by_name(codec.c_str());
  m->encoder_ = avcodec_alloc_context3(found);
  m->packet_ = av_packet_alloc();
  m->stream_ = avformat_new_stream(m->format_, nullptr);
  if (!m->encoder_ || !m->packet_ || !m->stream_) {
    error = "out of memory";
    return nullptr;
  }
  AVCodecContext* e = m->encoder_;
  const AVRational rate = av_d2q(fps, 1000000);
  e->width = width;
  e->height = height;
  e->pix_fmt = pixelFormat;
  e->framerate = rate;
  e->time_base = av_inv_q(rate);  // pts counts frames
  e->sample_aspect_ratio = AVRational{1, 1};
  if (isYuv(pixelFormat)) {
    e->color_primaries = AVCOL_PRI_BT709;
    e->color_trc = AVCOL_TRC_BT709;
    e->colorspace = AVCOL_SPC_BT709;
    e->color_range = AVCOL_RANGE_MPEG;
  }
  if (m->format_->oformat->flags & AVFMT_GLOBALHEADER) e->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  AVDictionary* codecOptions = nullptr;
  for (const auto& [key, value] : options.codec)
    av_dict_set(&codecOptions, key.c_str(), value.c_str(), 0);
  // The encoder starts its threads when opened: open it on a helper thread made nicer, so that
  // they inherit its nice value and not the caller's.
  if (options.threadNice > 0) {
    std::thread opener([&] {
      makeThreadNicer(options.threadNice);
      rc = avcodec_open2(e, found, &codecOptions);
    });
    opener.join();
  } else {
    rc = avcodec_open2(e, found, &codecOptions);
  }
  av_dict_free(&codecOptions);
  if (rc < 0) {
    m->failed("cannot open the " + codec + " encoder", rc, error);
    return nullptr;
  }
  rc = avcodec_parameters_from_context(m->stream_->codecpar, e);
  if (rc < 0) {
    m->failed("codec parameters", rc, error);
    return nullptr;
  }
  // VP9 carries alpha beside the colour (Matroska's BlockAdditional); the track's AlphaMode says
  // a decoder should look for it (libavformat writes it from this tag).
  if (av_pix_fmt_desc_get(pixelFormat)->flags & AV_PIX_FMT_FLAG_ALPHA)
    av_dict_set(&m->stream_->metadata, "alpha_mode", "1", 0);
  m->stream_->time_base = e->time_base;
  m->stream_->avg_frame_rate = rate;
  m->stream_->r_frame_rate = rate;

  rc = avio_open(&m->format_->pb, url.c_str(), AVIO_FLAG_WRITE);
  if (rc < 0) {
    error = path + ": cannot write (" + avErrorText(rc) + "); choose a writable folder";
    return nullptr;
  }
  AVDictionary* formatOptions = nullptr;
  for (const auto& [key, value] : options.format)
    av_dict_set(&formatOptions, key.c_str(), value.c_str(), 0);
  rc = avformat_write_header(m->format_, &formatOptions);
  av_dict_free(&formatOptions);
  if (rc < 0) {
    m->failed("writing the header", rc, error);
    return nullptr;
  }
  m->headerWritten_ = true;
  return m;
}

Muxer::~Muxer() {
  if (format_ && format_->pb) avio_closep(&format_->pb);
  avformat_free_context(format_);
  avcodec_free_context(&encoder_);
  av_packet_free(&packet_);
  // temp_ removes the temporary unless finish() renamed it
}

bool Muxer::failed(const std::string& what, int code, std::string& error) {
  error = target_ + ": " + what + " failed (" + avErrorText(code) + ")";
  if (code == AVERROR(ENOSPC) || code == AVERROR(EFBIG) || code == AVERROR(EDQUOT))
    error += "; the disk or the file size limit is full, nothing was written under this name";
  return false;
}

bool Muxer::send(const AVFrame* frame, std::string& error) {
  const int rc = avcodec_send_frame(encoder_, frame);
  if (rc < 0) return failed("encoding", rc, error);
  return drain(error);
}

// Every packet the encoder has ready goes to the muxer; each lasts one frame.
bool Muxer::drain(std::string& error) {
  for (;;) {
    int rc = avcodec_receive_packet(encoder_, packet_);
    if (rc == AVERROR(EAGAIN) || rc == AVERROR_EOF) return true;
    if (rc < 0) return failed("encoding", rc, error);
    if (packet_->duration == 0) packet_->duration = 1;
    av_packet_rescale_ts(packet_, encoder_->time_base, stream_->time_base);
    packet_->stream_index = stream_->index;
    rc = av_interleaved_write_frame(format_, packet_);  // takes the packet's data
    if (rc >= 0 && format_->pb->error < 0) rc = format_->pb->error;
    if (rc < 0) return failed("writing", rc, error);
  }
}

bool Muxer::finish(const std::string& path, std::string& error) {
  int rc = avcodec_send_frame(encoder_, nullptr);  // flush
  if (rc < 0) return failed("encoding", rc, error);
  if (!drain(error)) return false;
  rc = av_write_trailer(format_);
  if (rc >= 0 && format_->pb->error < 0) rc = format_->pb->error;
  if (rc < 0) return failed("writing the trailer", rc, error);
  rc = avio_closep(&format_->pb);
  if (rc < 0) return failed("closing", rc, error);
  if (!temp_) {  // stdout: written as it went
    finished_ = true;
    return true;
  }
  if (Status renamed = temp_->commitAs(path); !renamed) {
    error = renamed.error().message;
    return false;
  }
  finished_ = true;
  return true;
}

}  // namespace flurry::media
