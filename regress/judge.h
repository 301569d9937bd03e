// Judging `flurry regress`'s frames against their goldens: each drawn frame compared with its
// golden (media/compare.h, SSIM), its state hash with the golden's sidecar's, a verdict with its
// reason (regress/verdict.h), or the golden written (--update); the report's copies of the new,
// golden and diff images; and the report folder, locked for one run. Plain CPU code on images.
#pragma once

#include <cstdint>
#include <string>

#include "base/error.h"
#include "media/image.h"
#include "regress/report.h"
#include "regress/suite.h"
#include "regress/verdict.h"

namespace flurry::regress {

// A frame of a case as drawn, with the state hash of the simulation it shows.
struct DrawnFrame {
  std::int64_t frame = 0;
  double time = 0;  // s into the clip
  std::uint64_t stateHash = 0;
  media::Image image;
};

// What every frame is judged with: the goldens' folder, the report's, this machine's GL (its
// renderer's slug picks a golden of its own if there is one) and --update (none, missing, all).
struct JudgeContext {
  std::string goldens, report, slug, update = "none";
  RunInfo info;
};

// The golden's name of frame k of case c: the case's name, or name-fK for a case of several.
std::string frameName(const Case& c, std::size_t frames, std::int64_t k);

// The one `flurry render` command that draws case c's frame at `time` s into the clip as
// `flurry regress` draws it (its scene, size and overrides), into `output`; pasteable in a shell.
std::string reproduceCommand(const Case& c, double time, const std::string& output);

// The one `flurry regress` command that rewrites the goldens of the case named `caseName`.
std::string updateCommand(const RunInfo& run, const std::string& caseName);

// Frame d of case c, named `name`, against its golden (or written as it, with --update); its
// images copied into the report folder. A failure to read or write is the verdict CouldNotRun
// with the reason.
FrameResult judgeFrame(const JudgeContext& run, const Case& c, const DrawnFrame& d,
                       const std::string& name);

// A case that could not run, with the reason.
FrameResult caseCouldNotRun(const Case& c, const Error& e);

// The report folder exists, takes a file and is this run's: locked (flock, released when the
// process ends however it ends) and the old run's report files cleared, before anything runs.
// BadInput naming the folder; another run holding it is refused, not waited for.
Status prepareReport(const std::string& folder);

}  // namespace flurry::regress
