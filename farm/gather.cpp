// `flurry farm gather OUT`: the sweep's gather job. Each run's accuracy.csv (one method at one
// dt, `flurry bench accuracy`) becomes rows of OUT/sweep.csv, with the scene and the seed in
// front; the command then has tools/plot_bench.py draw OUT/sweep.png from it.
#include <filesystem>
#include <sstream>

#include "farm/status.h"
#include "io/output_file.h"

namespace flurry::farm {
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

}  // namespace

Result<Gathered> gatherSweep(const std::string& out) {
  Result<FarmPlan> plan = readFarmJson(out);
  if (!plan) return plan.error();
  if (plan->kind != FarmPlan::Kind::Sweep)
    return badInput(out +
                    " holds a clip's plan; gather joins a sweep's runs (`flurry farm slurm "
                    "--sweep`), a clip's encode job makes its clip");
  Gathered g{*plan, {}, farmFile(*plan, "sweep.csv")};
  std::string header, rows;
  for (const SweepTask& t : plan->tasks)
    if (!appendRun(*plan, t, header, rows)) g.missing.push_back(t.index);
  if (!g.missing.empty()) return g;
  const std::string csv = header + rows;
  if (Status ok =
          io::writeFileAtomically(g.csv, std::vector<unsigned char>(csv.begin(), csv.end()));
      !ok)
    return ok.error();
  return g;
}

}  // namespace flurry::farm
