// `flurry farm gather OUT`: the sweep's gather job. Each run's accuracy.csv (one method at one
// dt, `flurry bench accuracy`) becomes rows of OUT/sweep.csv, with the scene and the seed in
// front; then tools/plot_bench.py draws OUT/sweep.png from it.
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "cli/exit_code.h"
#include "cli/farm_scripts.h"
#include "cli/farm_status.h"
#include "io/output_file.h"

namespace flurry::cli {
namespace {

namespace fs = std::filesystem;

// A CSV field: quoted when it holds a comma, a quote or a line break.
std::string csvField(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// The run's rows with "scene,seed," in front; its header into `header` (the same for every
// run: one bench wrote them all). False when the run has no results: no accuracy.csv, none of
// its rows, or a header of another bench (a CSV that is not this sweep's).
bool appendRun(const FarmPlan& plan, const SweepTask& t, std::string& header, std::string& rows) {
  const std::string path = (fs::path(farmFile(plan, t.dir)) / "accuracy.csv").string();
  if (!fs::is_regular_file(path)) return false;  // stat() first: a FIFO would hang the read
  Result<std::vector<unsigned char>> bytes = io::readFile(path);
  if (!bytes) return false;
  std::istringstream in(std::string(bytes->begin(), bytes->end()));
  std::string line, own;
  if (!std::getline(in, line) || line.empty()) return false;
  const std::string runHeader = "scene,seed," + line + "\n";
  if (!header.empty() && runHeader != header) return false;
  const std::string prefix =
      csvField(fs::path(t.scene).stem().string()) + "," + std::to_string(t.seed) + ",";
  while (std::getline(in, line))
    if (!line.empty()) own += prefix + line + "\n";
  if (own.empty()) return false;
  header = runHeader, rows += own;
  return true;
}

void plotSweep(const FarmPlan& plan) {
  // Debian's matplotlib lives with /usr/bin/python3; a python3 first in PATH may lack it.
  const char* python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const std::string command = std::string(python) + " " +
                              shellQuote(std::string(FLURRY_TOOLS_DIR) + "/plot_bench.py") +
                              " sweep " + shellQuote(plan.out);
  if (std::system(command.c_str()) != 0)
    std::cerr << "flurry farm gather: the chart was not drawn (" << command
              << " failed; is python3-matplotlib installed?); sweep.csv is complete\n";
}

}  // namespace

int runFarmGather(const std::string& out) {
  Result<FarmPlan> plan = readFarmJson(out);
  if (!plan) return report(plan.error(), "flurry farm gather");
  if (plan->kind != FarmPlan::Kind::Sweep)
    return report(badInput(out + " holds a clip's plan; gather joins a sweep's runs (`flurry "
                                 "farm slurm --sweep`), a clip's encode job makes its clip"),
                  "flurry farm gather");
  std::string header, rows;
  std::vector<int> missing;
  for (const SweepTask& t : plan->tasks)
    if (!appendRun(*plan, t, header, rows)) missing.push_back(t.index);
  if (!missing.empty()) {
    std::cerr << "flurry farm gather: runs " << arrayList(missing)
              << " have no accuracy.csv (or one without results); run them again with:\n"
              << resubmitCommand(*plan, missing) << "\n";
    return 1;
  }
  const std::string csv = header + rows;
  if (Status ok = io::writeFileAtomically(farmFile(*plan, "sweep.csv"),
                                          std::vector<unsigned char>(csv.begin(), csv.end()));
      !ok)
    return report(ok.error(), "flurry farm gather");
  plotSweep(*plan);
  std::cerr << "flurry farm gather: " << plan->tasks.size() << " runs into "
            << farmFile(*plan, "sweep.csv") << "\n";
  return kOk;
}

}  // namespace flurry::cli
