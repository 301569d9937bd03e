#include "study/accuracy_bench.h"

#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>

#include "json/json.h"
#include "sim/simulation.h"
#include "study/outputs.h"

namespace flurry::study {
namespace {

std::string runsJson(const AccuracyBench& b) {
  std::string json;
  for (const auto& [method, runs] : b.runs)
    for (const Run& r : runs)
      json += std::string(json.empty() ? "" : ",\n") + "    {\"method\": \"" +
              std::string(sim::methodName(method)) + "\", \"dt\": " + json::number(r.dt) +
              ", \"steps\": " + std::to_string(r.steps) +
              ", \"force_evals\": " + std::to_string(r.forceEvals) +
              ", \"work\": " + std::to_string(r.work) +
              ", \"wall_s\": " + json::number(r.wallSeconds) +
              ", \"repetitions\": " + std::to_string(r.repetitions) +
              ", \"error_final\": " + json::number(r.errorFinal) +
              ", \"error_l2\": " + json::number(r.errorL2) +
              ", \"blew_up\": " + (r.blewUp ? "true" : "false") + "}";
  return json;
}

// "methods" and "orders" (each fitted order with the dt range and count of the runs fitted).
std::string ordersJson(const AccuracyBench& b) {
  std::string orders, names;
  for (const auto& [method, fit] : fittedOrders(b)) {
    const std::string name(sim::methodName(method));
    names += std::string(names.empty() ? "" : ", ") + "\"" + name + "\"";
    orders += std::string(orders.empty() ? "" : ", ") + "\"" + name + "\": ";
    orders += fit ? "{\"order\": " + json::number(fit->order) +
                        ", \"dt_min\": " + json::number(fit->dtMin) +
                        ", \"dt_max\": " + json::number(fit->dtMax) +
                        ", \"points\": " + std::to_string(fit->points) + "}"
                  : "null";
  }
  return "  \"methods\": [" + names + "],\n  \"orders\": {" + orders + "},\n";
}

}  // namespace

Result<CrossCheckedReference> crossCheckedReference(const sim::Model& model,
                                                    const std::string& scene) {
  std::vector<double> times;
  for (int k = 1; k <= 8; ++k) times.push_back(model.duration * k / 8);
  CrossCheckedReference r;
  if (Status ok =
          referenceTrajectory(model, times, ReferenceStepper::DormandPrince5, 1e-12, r.trajectory);
      !ok)
    return badInput(ok.error().message, SourceLocation{scene});
  Trajectory check;  // the same scene passed above: the cross-check cannot be refused
  (void)referenceTrajectory(model, times, ReferenceStepper::Fehlberg78, 1e-13, check);
  r.difference = maxDifference(r.trajectory, check);
  return r;
}

std::vector<double> defaultAccuracyDts(double T) {
  std::vector<double> dts;
  for (int j = 0; j < 9; ++j) dts.push_back(T / 8 / std::pow(2.0, j));
  return dts;
}

AccuracyBench runAccuracyBench(const sim::Model& model, const std::string& scene,
                               const std::vector<sim::Method>& methods,
                               const std::vector<double>& dts,
                               const CrossCheckedReference& reference, double minTime) {
  AccuracyBench b{scene, model.duration, minTime, reference.difference, sceneSize(model), {}};
  for (sim::Method method : methods)
    for (double dt : dts)
      b.runs[method].push_back(runAgainst(model, method, dt, reference.trajectory, minTime));
  return b;
}

std::vector<std::pair<sim::Method, std::optional<OrderFit>>> fittedOrders(const AccuracyBench& b) {
  std::vector<std::pair<sim::Method, std::optional<OrderFit>>> out;
  for (const auto& [method, runs] : b.runs)
    out.emplace_back(method, fittedOrder(runs, b.sceneSize));
  return out;
}

std::string accuracyCsv(const AccuracyBench& b) {
  std::string csv =
      "method,dt,steps,force_evals,work,wall_s,repetitions,error_final,error_l2,blew_up\n";
  for (const auto& [method, runs] : b.runs)
    for (const Run& r : runs) {
      char line[512];
      std::snprintf(
          line, sizeof line, "%s,%.17g,%" PRId64 ",%" PRId64 ",%" PRId64 ",%.6g,%d,%.9g,%.9g,%d\n",
          std::string(sim::methodName(method)).c_str(), r.dt, r.steps, r.forceEvals, r.work,
          r.wallSeconds, r.repetitions, r.errorFinal, r.errorL2, r.blewUp ? 1 : 0);
      csv += line;
    }
  return csv;
}

std::string accuracyJson(const AccuracyBench& b) {
  return "{\n  \"scene\": " + json::quote(b.scene) + ",\n  \"until\": " + json::number(b.until) +
         ",\n  \"min_time_s\": " + json::number(b.minTime) +
         ",\n  \"reference\": {\"stepper\": \"runge_kutta_dopri5\", \"tolerance\": 1e-12, "
         "\"cross_check\": {\"stepper\": \"runge_kutta_fehlberg78\", \"tolerance\": 1e-13, "
         "\"max_difference\": " +
         json::number(b.crossCheck) + "}},\n" + ordersJson(b) + "  \"runs\": [\n" + runsJson(b) +
         "\n  ]\n}\n";
}

Status writeAccuracyBench(const AccuracyBench& b, const std::string& dir) {
  if (Status ok = writeStudyFile(dir, "accuracy.csv", accuracyCsv(b)); !ok) return ok;
  return writeStudyFile(dir, "accuracy.json", accuracyJson(b));
}

StabilityBench runStabilityBench(const sim::Model& model, const std::vector<sim::Method>& methods,
                                 double energyDt) {
  StabilityBench b;
  b.omega = maxAngularFrequency(model);
  const double start = b.omega > 0 ? 0.5 / b.omega : model.dt;
  const double ceiling = b.omega > 0 ? 1e4 / b.omega : model.dt * 1e6;
  for (sim::Method method : methods)
    b.rows.push_back(
        {method, maxStableDt(model, method, start, ceiling, kStabilityBisection, 1000)});
  // Energy over time for every method at one common dt: wh = 0.3 where w is known.
  const double common = energyDt > 0 ? energyDt : b.omega > 0 ? 0.3 / b.omega : model.dt;
  b.energyCsv = "method,dt,time,energy\n";
  const std::int64_t steps = std::max<std::int64_t>(200, sim::stepsToReach(model.duration, common));
  for (sim::Method method : methods) {
    sim::Model m = model;
    m.method = method;
    m.dt = common;
    auto s = sim::Simulation::create(m);
    const std::int64_t every = std::max<std::int64_t>(1, steps / 400);
    for (std::int64_t i = 0; i <= steps; ++i) {
      if (i % every == 0) {
        char line[256];
        std::snprintf(line, sizeof line, "%s,%.9g,%.9g,%.9g\n",
                      std::string(sim::methodName(method)).c_str(), common, s->time(), s->energy());
        b.energyCsv += line;
      }
      if (i < steps) s->step();
      if (!std::isfinite(s->energy())) break;
    }
  }
  return b;
}

std::string stabilityCsv(const StabilityBench& b) {
  std::string csv = "method,max_stable_dt,omega,omega_h,theory_omega_h,theory\n";
  for (const StabilityRow& r : b.rows) {
    const std::optional<double> theory = theoreticalLimit(r.method);
    char line[512];
    std::snprintf(
        line, sizeof line, "%s,%s,%.9g,%s,%s,%s\n", std::string(sim::methodName(r.method)).c_str(),
        r.maxStableDt ? json::number(*r.maxStableDt).c_str() : "inf", b.omega,
        r.maxStableDt && b.omega > 0 ? json::number(*r.maxStableDt * b.omega).c_str() : "",
        theory ? json::number(*theory).c_str() : "", theoryText(r.method).c_str());
    csv += line;
  }
  return csv;
}

Status writeStabilityBench(const StabilityBench& b, const std::string& dir) {
  if (Status ok = writeStudyFile(dir, "stability.csv", stabilityCsv(b)); !ok) return ok;
  return writeStudyFile(dir, "energy.csv", b.energyCsv);
}

}  // namespace flurry::study
