// The charts of a study's files: tools/plot_bench.py, run with python3 on the CSV and JSON a
// bench (or a sweep's gather) wrote. The files are the result; a chart that cannot be drawn (no
// matplotlib) leaves them complete, so drawing one is reported, never an error.
#pragma once

#include <string>
#include <string_view>

namespace flurry::study {

struct ChartRun {
  std::string command;  // the command line run, for the message when it failed
  bool drawn = false;
};

// `python3 tools/plot_bench.py KIND FOLDER`: kind "accuracy", "stability", "cloth" or "sweep".
ChartRun drawCharts(std::string_view kind, const std::string& folder);

}  // namespace flurry::study
