// A study's outputs: the CSV and JSON files `flurry bench` (and a sweep's gather) writes, and
// their charts, tools/plot_bench.py run with python3 on them. The files are the result; a chart
// that cannot be drawn (no matplotlib) leaves them complete, so drawing one is reported, never
// an error.
#pragma once

#include <string>
#include <string_view>

#include "base/error.h"

namespace flurry::study {

// DIR/name through a temporary (io::OutputFile), so a file present is a file complete.
Status writeStudyFile(const std::string& dir, const std::string& name, const std::string& text);

struct ChartRun {
  std::string command;  // the command line run, for the message when it failed
  bool drawn = false;
};

// `python3 tools/plot_bench.py KIND FOLDER`: kind "accuracy", "stability", "cloth" or "sweep".
ChartRun drawCharts(std::string_view kind, const std::string& folder);

}  // namespace flurry::study
