// What one frame of a case came to, and the suite's exit code from all of them. Only flurry
// knows the state behind a frame: a state hash that differs from the golden's means the physics
// changed (whatever the pixels say); the same hash with pixels over the thresholds means the
// drawing did.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "media/compare.h"
#include "regress/suite.h"

namespace flurry::regress {

// In the report's order, worst first (failuresFirst sorts by it).
enum class Verdict {
  CouldNotRun,     // the scene, the golden or the frame could not be read or made
  PhysicsChanged,  // the state hash differs from the golden's
  DrawingChanged,  // the same state, pixels over the thresholds (or another size)
  MissingGolden,
  Warning,  // compare's warning level: some pixels above `warn`
  Updated,  // --update wrote the golden
  Pass,
};

const char* verdictName(Verdict v);  // "pass", "physics changed", ...
bool isFailure(Verdict v);           // physics or drawing changed, missing golden

// One frame of a case, as the report shows it. What is not known is unset, never 0: a case that
// could not run has no frame, time or state; a golden not read has no hash (results.json: null).
struct FrameResult {
  std::string caseName, name;  // name: the golden's, name or name-fK
  std::string scene;           // the case's scene file, as the suite resolved it
  std::string reproduce;       // the one `flurry render` command that draws this frame again
  std::optional<std::int64_t> frame;
  std::optional<double> time;  // s into the clip
  Verdict verdict = Verdict::Pass;
  std::string why;  // one sentence: which figure crossed which threshold, or the error
  std::optional<std::uint64_t> stateHash, goldenHash;
  bool compared = false;  // the metrics below were measured
  media::CompareResult metrics;
  double ssim = 1;
  Thresholds thresholds;
  std::string golden;                       // the golden's path (empty: none)
  std::string goldenImage, newImage, diff;  // in the report folder, relative to it
  int width = 0, height = 0, goldenWidth = 0, goldenHeight = 0;  // of the new frame, the golden
  double seconds = 0;  // simulating and drawing this frame's case share
};

// The verdict and why for a frame compared with its golden (same size), given the hashes.
Verdict judge(std::uint64_t goldenHash, std::uint64_t newHash, const media::CompareResult& r,
              double ssim, const Thresholds& t, std::string& why);

// The suite's exit codes (docs/commands.md, "Exit codes"). A bad suite or option is every
// command's bad input, 2 (cli/exit_code.h), and a regression has a code of its own, so that a
// script tells a typo in the suite from a changed frame (both were 2). 1 and 4 are compare's
// warning and unreadable input; 5 is free in every command's table.
inline constexpr int kSuitePassed = 0;       // every frame passed or was updated; or warnings
inline constexpr int kSuiteWarnings = 1;     // warnings and nothing worse, with --strict
inline constexpr int kSuiteCouldNotRun = 4;  // a case could not run (the others still ran)
inline constexpr int kSuiteRegressed = 5;    // physics or drawing changed, a golden missing

// Whether a frame of verdict v fails the suite: a failure, or a warning under --strict.
bool failsSuite(Verdict v, bool strict);

// The worst code of the results: could not run, then regressions, then warnings (--strict).
int suiteExitCode(const std::vector<FrameResult>& results, bool strict);

}  // namespace flurry::regress
