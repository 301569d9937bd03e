#include "study/outputs.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "io/output_file.h"

namespace flurry::study {
namespace {

// `text` as one shell word: 'text', with each ' written '\'' (as farm/scripts.h's shellQuote,
// which study/ cannot see: the farm links the studies, not the other way round).
std::string shellWord(std::string_view text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace

Status writeStudyFile(const std::string& dir, const std::string& name, const std::string& text) {
  io::OutputFile f((std::filesystem::path(dir) / name).string());
  if (f.ok()) std::fputs(text.c_str(), f.file());
  return f.commit();
}

ChartRun drawCharts(std::string_view kind, const std::string& folder) {
  // Debian's matplotlib lives with /usr/bin/python3; a python3 first in PATH may lack it.
  const char* python = std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  ChartRun run;
  run.command = std::string(python) + " " + shellWord(FLURRY_TOOLS_DIR "/plot_bench.py") + " " +
                std::string(kind) + " " + shellWord(folder);
  run.drawn = std::system(run.command.c_str()) == 0;
  return run;
}

}  // namespace flurry::study
