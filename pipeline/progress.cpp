#include "pipeline/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>

namespace flurry::pipeline {

Progress::Progress(std::string label, std::int64_t total, bool quiet)
    : label_(std::move(label)),
      total_(std::max<std::int64_t>(1, total)),
      quiet_(quiet),
      terminal_(isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()) {}

double Progress::seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

// Less than this since the first frame printed gives no rate yet: "--:--".
constexpr double kRateSpan = 0.5;  // s

void Progress::update(std::int64_t done) {
  if (quiet_ || done == lastDone_ || (!terminal_ && done == 0)) return;
  const double elapsed = seconds();
  if (terminal_) {
    if (elapsed - lastPrint_ < 0.1 && done < total_) return;
  } else {
    // Plain lines at every tenth of the job, or every 10 s when a tenth takes longer.
    if (done < nextMark_ && elapsed - lastPrint_ < 10 && done < total_) return;
    nextMark_ = (done / std::max<std::int64_t>(1, total_ / 10) + 1) *
                std::max<std::int64_t>(1, total_ / 10);
  }
  lastDone_ = done;
  lastPrint_ = elapsed;
  print(done, elapsed);
}

void Progress::phase(const std::string& what, double done, double total, const char* unit) {
  if (quiet_) return;
  const double elapsed = seconds();
  const bool fresh = what != phase_;
  if (!fresh && elapsed - lastPrint_ < (terminal_ ? 0.1 : 10)) return;
  phase_ = what;
  lastPrint_ = elapsed;
  const bool seconds = unit[0] != 0;
  std::fprintf(stderr, seconds ? "%s%s: %s %.1f/%.1f %s%s" : "%s%s: %s %.0f/%.0f%s%s",
               terminal_ ? "\r\033[K" : "", label_.c_str(), what.c_str(), done, total, unit,
               terminal_ ? "" : "\n");
  std::fflush(stderr);
}

void Progress::print(std::int64_t done, double elapsed) {
  if (firstDone_ < 0) {
    firstDone_ = done;
    firstAt_ = elapsed;
  }
  const double span = elapsed - firstAt_;
  const double rate = span >= kRateSpan ? double(done - firstDone_) / span : 0;
  char eta[32] = "--:--";
  if (rate > 0) {
    const long s = std::lround(double(total_ - done) / rate);
    std::snprintf(eta, sizeof eta, "%ld:%02ld", s / 60, s % 60);
  }
  char speed[32] = "--";
  if (rate > 0) std::snprintf(speed, sizeof speed, "%.1f", rate);
  std::fprintf(stderr, "%s%s: frame %" PRId64 "/%" PRId64 "  %s frames/s  ETA %s%s",
               terminal_ ? "\r\033[K" : "", label_.c_str(), done, total_, speed, eta,
               terminal_ ? "" : "\n");
  std::fflush(stderr);
}

void Progress::end() {
  if (!quiet_ && terminal_ && (lastDone_ >= 0 || !phase_.empty())) std::fputs("\r\033[K", stderr);
}

std::string humanBytes(std::uintmax_t bytes) {
  char text[32];
  if (bytes >= 1000000)
    std::snprintf(text, sizeof text, "%.1f MB", double(bytes) / 1e6);
  else
    std::snprintf(text, sizeof text, "%.0f kB", double(bytes) / 1e3);
  return text;
}

}  // namespace flurry::pipeline
