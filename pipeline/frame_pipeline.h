// Frames flow draw -> encode one at a time: the caller draws frame n+1 into a free image while a
// writer thread encodes frame n (video, PNG or both). A fixed pool of images bounds the queue,
// so memory stays flat however long the clip is.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "base/error.h"
#include "media/image.h"
#include "media/video.h"

namespace flurry::pipeline {

class FramePipeline {
 public:
  // `video` may be null (PNG frames only); `framesDir` may be empty (video only). `depth` frames
  // may wait for the writer while the caller draws another. The writer thread runs `writerNice`
  // nicer than the caller (media::makeThreadNicer): the drawing is the critical path.
  FramePipeline(std::unique_ptr<media::VideoEncoder> video, std::string framesDir, int width,
                int height, int depth = 2, int writerNice = 0);
  ~FramePipeline();  // stops the writer; an unfinished video is abandoned (temporary removed)
  FramePipeline(const FramePipeline&) = delete;
  FramePipeline& operator=(const FramePipeline&) = delete;

  // A free image to draw into (blocks while the writer is behind). Null once the writer failed.
  media::Image* acquire();
  // Queues the acquired image as frame `index` (the number in frame_%05d.png).
  void submit(media::Image* image, std::int64_t index);
  // Waits until every queued frame is written; the writer's Error if one failed (Io for a full
  // disk).
  Status drain();
  // Drains, then finishes the video under `path` (its target, or NAME.partial.EXT).
  Status finish(const std::string& path);

  std::int64_t written() const;  // frames the writer has finished
  bool failed() const;

 private:
  void writerLoop();

  std::unique_ptr<media::VideoEncoder> video_;
  std::string framesDir_;
  std::vector<media::Image> pool_;
  std::vector<media::Image*> free_;
  std::vector<std::pair<media::Image*, std::int64_t>> queue_;  // FIFO, front at index 0
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  bool stop_ = false, failed_ = false, writing_ = false;
  std::int64_t written_ = 0;
  Error error_;
  std::thread writer_;
};

}  // namespace flurry::pipeline
