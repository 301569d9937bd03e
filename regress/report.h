// A suite run's three reports, in one folder that holds everything they show (the images are
// written beside them, so the folder can be archived or served as it is):
//  - report.html: one row per frame, failures first; golden, new and diff heat map side by side
//    (hovering over the golden shows the new image in its place, a click pins it); the metrics;
//    the verdict and why.
//  - results.json: the same figures for scripts (Filament's compare_results.json); null where a
//    figure is unknown; each frame's scene and the commands that redraw it and update its golden;
//    the time per case.
//  - junit.xml: one testsuite per case, one testcase per frame, for CI systems (valid against
//    windyroad's JUnit.xsd: tests/regress/JUnit.xsd).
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
  std::string goldens;    // --goldens as given (empty: the suite's), for the update commands
  std::string folder;     // the report folder, absolute: junit.xml's attachment lines
  std::string timestamp;  // when the run began, UTC, "2026-12-22T14:33:10" (JUnit's form)
  std::string hostname = "localhost";
  bool strict = false;  // --strict: warnings fail the suite (and junit.xml says so)
};

// Failures first (could not run, physics, drawing, missing), then warnings, updates and passes
// (Verdict's order); the suite's order within each.
std::vector<FrameResult> failuresFirst(std::vector<FrameResult> results);

// `text` with <, >, &, " and ' as entities, for XML and HTML alike, and well-formed XML 1.0
// whatever it holds: a control character or a byte that is no UTF-8 becomes a visible \xNN;
// with `attribute`, tab and line breaks become references (an attribute's would be read as
// spaces).
std::string escapeMarkup(const std::string& text, bool attribute = false);

// A compared frame's figures in two lines: mean and max error, PSNR, SSIM, pixels over warn
// and fail, both state hashes and the thresholds with their reason.
std::string metricsText(const FrameResult& r);

std::string resultsJson(const RunInfo& run, const std::vector<FrameResult>& sorted);
std::string junitXml(const RunInfo& run, const std::vector<FrameResult>& sorted);
std::string reportHtml(const RunInfo& run, const std::vector<FrameResult>& sorted);

// The three files into `folder` (created if need be). BadInput naming the file on failure.
Status writeReports(const std::string& folder, const RunInfo& run,
                    const std::vector<FrameResult>& results);

}  // namespace flurry::regress
