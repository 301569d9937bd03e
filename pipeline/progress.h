// Progress of a long job on stderr: on a terminal one line that updates in place (frame i/N,
// frames per second, ETA); otherwise a plain line every tenth of the job or 10 s, for logs.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace flurry::pipeline {

class Progress {
 public:
  Progress(std::string label, std::int64_t total, bool quiet);
  void update(std::int64_t done);  // call as often as you like; it prints at most 10 times a s
  void end();                      // clears the terminal line
  double seconds() const;          // since construction

 private:
  void print(std::int64_t done, double elapsed);

  std::string label_;
  std::int64_t total_, nextMark_ = 0, lastDone_ = -1;
  bool quiet_, terminal_;
  std::chrono::steady_clock::time_point start_;
  double lastPrint_ = -1;
  // The first frame carries the start-up (scene, GL context, prewarm): the rate and the ETA are
  // measured from it, not from construction, or the first ETA is several times too long.
  std::int64_t firstDone_ = -1;
  double firstAt_ = 0;
};

// "12.3 MB", "840 kB"
std::string humanBytes(std::uintmax_t bytes);

}  // namespace flurry::pipeline
