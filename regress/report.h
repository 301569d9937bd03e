// A suite run's three reports, in one folder that holds everything they show (the images are
// written beside them, so the folder can be archived or served as it is):
//  - report.html: one row per frame, failures first; golden, new and diff heat map side by side
//    (hovering over the golden shows the new image in its place, a click pins it); the metrics;
//    the verdict and why.
//  - results.json: the same figures for scripts (Filament's compare_results.json).
//  - junit.xml: one testcase per frame, for CI systems.
// Each file is written to a temporary name and renamed when complete.
#pragma once

#include <string>
#include <vector>

#include "base/error.h"
#include "regress/verdict.h"

namespace flurry::regress {

struct RunInfo {
  std::string suite, flurryVersion, glRenderer, glVersion;
  double seconds = 0;
  int exitCode = 0;
};

// Failures first (could not run, physics, drawing, missing), then warnings, updates and passes
// (Verdict's order); the suite's order within each.
std::vector<FrameResult> failuresFirst(std::vector<FrameResult> results);

// `text` with <, >, & and " as entities: for XML attributes and HTML alike.
std::string escapeMarkup(const std::string& text);

std::string resultsJson(const RunInfo& run, const std::vector<FrameResult>& sorted);
std::string junitXml(const RunInfo& run, const std::vector<FrameResult>& sorted);
std::string reportHtml(const RunInfo& run, const std::vector<FrameResult>& sorted);

// The three files into `folder` (created if need be). BadInput naming the file on failure.
Status writeReports(const std::string& folder, const RunInfo& run,
                    const std::vector<FrameResult>& results);

}  // namespace flurry::regress
