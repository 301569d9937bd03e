// What one frame of a case came to, and the suite's exit code from all of them. Only flurry
// knows the state behind a frame: a state hash that differs from the golden's means the physics
// changed (whatever the pixels say); the same hash with pixels over the thresholds means the
// drawing did.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "regress/suite.h"
#include "media/compare.h"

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

// One frame of a case, as the report shows it.
struct FrameResult {
  std::string caseName, name;  // name: the golden's, name or name-fK
  std::int64_t frame = 0;
  double time = 0;  // s into the clip
  Verdict verdict = Verdict::Pass;
  std::string why;  // one sentence: which figure crossed which threshold, or the error
  std::uint64_t stateHash = 0, goldenHash = 0;
  bool compared = false;  // the metrics below were measured
  media::CompareResult metrics;
  double ssim = 1;
  Thresholds thresholds;
  std::string golden;                       // the golden's path (empty: none)
  std::string goldenImage, newImage, diff;  // in the report folder, relative to it
  double seconds = 0;                       // simulating and drawing this frame's case share
};

// The verdict and why for a frame compared with its golden (same size), given the hashes.
Verdict judge(std::uint64_t goldenHash, std::uint64_t newHash, const media::CompareResult& r,
              double ssim, const Thresholds& t, std::string& why);

// compare's codes: 0 all pass (or updated), 1 warnings, 2 failures, 4 a case could not run.
int suiteExitCode(const std::vector<FrameResult>& results);

}  // namespace flurry::regress
