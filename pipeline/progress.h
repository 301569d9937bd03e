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
  // A phase before the first frame ("preparing frame", "prewarm"): `done` of `total` in `unit`
  // ("" for a count, "s" for simulated seconds). On a terminal in place at most 10 times a s;
  // in a log a line when the phase starts and every 10 s.
  void phase(const std::string& what, double done, double total, const char* unit);
  void end();              // clears the terminal line
  double seconds() const;  // since construction

 private:
  void print(std::int64_t done, double elapsed);

  std::string label_;
  std::int64_t total_, nextMark_ = 0, lastDone_ = -1;
  bool quiet_, terminal_;
  std::chrono::steady_clock::time_point start_;
  double lastPrint_ = -1;
  std::string phase_;  // the phase last printed
  // The first frame carries the start-up (scene, GL context, prewarm): the rate and the ETA are
  // measured from it, not from construction, or the first ETA is several times too long.
  std::int64_t firstDone_ = -1;
  double firstAt_ = 0;
};

// "12.3 MB", "840 kB"
std::string humanBytes(std::uintmax_t bytes);

}  // namespace flurry::pipeline
