// A regression suite (TOML): cases, each a scene drawn at some frames, compared against goldens
// with per-case thresholds. Every key is checked as the scene loader checks a scene: an unknown
// key, a wrong type or a value out of range is "suite.toml:line:col: what is wrong and what
// would be right". Keys: docs/commands.md, `flurry regress`.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "base/error.h"
#include "media/compare.h"

namespace flurry::regress {

// When a frame fails, on top of compare's per-pixel thresholds: a mean error above `maxMean` or
// an SSIM below `minSsim` (either unset: not checked). `reason` says why the values are what
// they are; it is shown beside them in the report.
struct Thresholds {
  media::CompareThresholds compare;
  std::optional<double> maxMean, minSsim;
  std::string reason;
};

struct Case {
  std::string name;           // a file-name slug: the golden is name.png (name-fK.png for several)
  std::string scene;          // path, resolved against the suite's folder
  std::vector<double> times;  // s into the clip, as `flurry render --at`
  std::vector<std::int64_t> frames;  // or frame indices of the clip
  int width = 0, height = 0;         // 0: the scene's
  std::optional<std::uint64_t> seed;
  std::string method;  // empty: the scene's
  double dt = 0;       // 0: the scene's
  Thresholds thresholds;
  SourceLocation where;  // the [[case]] table, for errors found when it runs
  // Where each of `times` and `frames`, and `dt`, is written: checked against the scene's clip
  // when the case runs (render's checks: cli/validators.h), an error points at the value.
  std::vector<SourceLocation> timesAt, framesAt;
  SourceLocation dtAt;
};

struct Suite {
  std::string file;
  std::string goldens;  // folder, resolved against the suite's folder
  std::vector<Case> cases;
};

Result<Suite> loadSuite(const std::string& path);
// `name` stands for the file in messages; relative paths resolve against `folder`.
Result<Suite> parseSuite(const std::string& text, const std::string& name,
                         const std::string& folder);

// Whether `name` matches the shell glob `pattern` (*, ?, [...]): --filter.
bool matchesFilter(const std::string& name, const std::string& pattern);

}  // namespace flurry::regress
