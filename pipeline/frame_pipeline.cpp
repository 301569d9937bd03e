#include "pipeline/frame_pipeline.h"

#include <cinttypes>
#include <cstdio>
#include <filesystem>
#include <new>

#include "bake/chunk_record.h"
#include "media/video.h"

namespace flurry::pipeline {

FramePipeline::FramePipeline(std::unique_ptr<media::VideoEncoder> video, std::string framesDir,
                             int width, int height, int depth, int writerNice)
    : video_(std::move(video)), framesDir_(std::move(framesDir)) {
  // depth waiting + one being written + one being drawn.
  pool_.reserve(std::size_t(depth) + 2);
  for (int k = 0; k < depth + 2; ++k) pool_.emplace_back(width, height);
  for (media::Image& image : pool_) free_.push_back(&image);
  writer_ = std::thread([this, writerNice] {
    media::makeThreadNicer(writerNice);
    writerLoop();
  });
}

FramePipeline::~FramePipeline() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
  writer_.join();
}

media::Image* FramePipeline::acquire() {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return failed_ || !free_.empty(); });
  if (failed_) return nullptr;
  media::Image* image = free_.back();
  free_.pop_back();
  return image;
}

void FramePipeline::submit(media::Image* image, std::int64_t index) {
  {
    std::lock_guard lock(mutex_);
    queue_.emplace_back(image, index);
  }
  changed_.notify_all();
}

void FramePipeline::writerLoop() {
  std::unique_lock lock(mutex_);
  for (;;) {
    changed_.wait(lock, [&] { return stop_ || !queue_.empty(); });
    if (queue_.empty()) return;  // stopped with nothing left
    auto [image, index] = queue_.front();
    queue_.erase(queue_.begin());
    writing_ = true;
    const bool skip = failed_;
    lock.unlock();
    Status ok;
    try {  // an exception must not leave the thread: it would abort the process
      if (!skip && video_) ok = video_->write(*image);
      if (!skip && ok && !framesDir_.empty())
        ok = media::writePng(*image, bake::framePath(framesDir_, index));
    } catch (const std::bad_alloc&) {
      ok = badInput("out of memory while writing frame " + std::to_string(index));
    }
    lock.lock();
    if (!skip && !ok) {
      failed_ = true;
      error_ = ok.error();
    }
    if (!skip && ok) ++written_;
    free_.push_back(image);
    writing_ = false;
    changed_.notify_all();
  }
}

Status FramePipeline::drain() {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return queue_.empty() && !writing_; });
  if (failed_) return error_;
  return {};
}

Status FramePipeline::finish(const std::string& path) {
  if (Status drained = drain(); !drained) return drained;
  return video_ ? video_->finish(path) : Status();
}

std::int64_t FramePipeline::written() const {
  std::lock_guard lock(mutex_);
  return written_;
}

bool FramePipeline::failed() const {
  std::lock_guard lock(mutex_);
  return failed_;
}

}  // namespace flurry::pipeline
