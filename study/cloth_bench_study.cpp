// The study of `flurry bench cloth` over the settings of cloth_bench.cpp: the references of each
// case, the runs, and cloth.csv and cloth.json.
#include <cstdio>

#include "json/json.h"
#include "study/accuracy.h"
#include "study/cloth_bench.h"
#include "study/outputs.h"

namespace flurry::study {

ClothReferences clothReferences(const sim::Model& model, double until) {
  ClothReferences r;
  r.converged = positionsAfter(convergedSetting(model, kConvergedTolerance), until, nullptr,
                               &r.convergedIterations);
  r.convergedCheck = maxDistance(
      r.converged, positionsAfter(convergedSetting(model, kConvergedTolerance / 10), until));
  sim::Model m = model;
  m.method = sim::Method::Verlet;
  m.precision = sim::Precision::Double;
  m.dt = model.dt / kSmallDtDivisor;
  r.smallDt = positionsAfter(m, until);
  m.dt /= 2;
  r.smallDtCheck = maxDistance(r.smallDt, positionsAfter(m, until));
  return r;
}

Result<ClothCase> clothCase(const std::string& scene, const sim::Model& model) {
  if (!model.colliders.empty())
    return badInput(
        "the converged reference (Newton) cannot follow contact, which local/global "
        "holds inside its solve: remove the [[collider]] tables for bench cloth",
        SourceLocation{scene});
  return ClothCase{scene, model, {}, {}};
}

std::string cheapestWithin(const ClothCase& c, double goal) {
  const ClothRun* best = nullptr;
  for (const auto& r : c.runs)
    if (r.errorConverged <= goal && (!best || r.msPerStep < best->msPerStep)) best = &r;
  return best ? best->setting : "";
}

void runClothBench(std::vector<ClothCase>& cases, double until, double minSeconds,
                   const ClothProgress& progress) {
  for (ClothCase& c : cases) {
    if (progress.starting) progress.starting(c);
    c.refs = clothReferences(c.model, until);
    if (progress.referenced) progress.referenced(c);
    for (const auto& setting : clothSettings()) {
      c.runs.push_back(
          runCloth(c.model, setting, until, c.refs.converged, c.refs.smallDt, minSeconds));
      if (progress.ran) progress.ran(c, c.runs.back());
    }
  }
}

std::string clothCsv(const std::vector<ClothCase>& cases) {
  std::string csv =
      "case,particles,setting,ms_per_step,time_vs_local_global_2,repetitions,iterations_per_step,"
      "error_converged_m,error_small_dt_m,max_strain\n";
  for (const ClothCase& c : cases) {
    double baseline = 0;
    for (const auto& r : c.runs)
      if (r.setting == "local_global_2") baseline = r.msPerStep;
    for (const auto& r : c.runs) {
      char line[512];
      std::snprintf(line, sizeof line, "%s,%zu,%s,%.6g,%.4g,%d,%.4g,%.6g,%.6g,%.6g\n",
                    c.name.c_str(), c.model.particleCount(), r.setting.c_str(), r.msPerStep,
                    baseline > 0 ? r.msPerStep / baseline : 0.0, r.repetitions, r.iterationsPerStep,
                    r.errorConverged, r.errorSmallDt, r.maxStrain);
      csv += line;
    }
  }
  return csv;
}

namespace {

std::string runsJson(const ClothCase& c) {
  std::string json;
  for (std::size_t i = 0; i < c.runs.size(); ++i) {
    const auto& r = c.runs[i];
    json += std::string(i ? "," : "") + "\n       {\"setting\": \"" + r.setting +
            "\", \"ms_per_step\": " + json::number(r.msPerStep) +
            ", \"repetitions\": " + std::to_string(r.repetitions) +
            ", \"iterations_per_step\": " + json::number(r.iterationsPerStep) +
            ", \"error_converged_m\": " + json::number(r.errorConverged) +
            ", \"error_small_dt_m\": " + json::number(r.errorSmallDt) +
            ", \"max_strain\": " + json::number(r.maxStrain) + "}";
  }
  return json;
}

}  // namespace

std::string clothJson(const std::vector<ClothCase>& cases, double until, double minSeconds) {
  std::string json = "{\n  \"until\": " + json::number(until) +
                     ",\n  \"min_time_s\": " + json::number(minSeconds) + ",\n  \"cases\": [";
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const ClothCase& c = cases[k];
    json += std::string(k ? "," : "") + "\n    {\"case\": \"" + c.name +
            "\", \"particles\": " + std::to_string(c.model.particleCount()) +
            ", \"dt\": " + json::number(c.model.dt) + ",\n     \"cheapest_within_1mm\": \"" +
            cheapestWithin(c, kClothGoal) + "\"" +
            ",\n     \"converged\": {\"solver\": \"newton\", \"tolerance_m\": " +
            json::number(kConvergedTolerance) +
            ", \"iterations_per_step\": " + json::number(c.refs.convergedIterations) +
            ", \"change_at_tolerance_over_10_m\": " + json::number(c.refs.convergedCheck) +
            "},\n     \"small_dt\": {\"method\": \"verlet\", \"dt\": " +
            json::number(c.model.dt / kSmallDtDivisor) +
            ", \"change_at_half_dt_m\": " + json::number(c.refs.smallDtCheck) +
            "},\n     \"runs\": [" + runsJson(c) + "]}";
  }
  return json + "\n  ]\n}\n";
}

Status writeClothBench(const std::vector<ClothCase>& cases, double until, double minSeconds,
                       const std::string& dir) {
  if (Status ok = writeStudyFile(dir, "cloth.csv", clothCsv(cases)); !ok) return ok;
  return writeStudyFile(dir, "cloth.json", clothJson(cases, until, minSeconds));
}

}  // namespace flurry::study
