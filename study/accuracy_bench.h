// `flurry bench accuracy` and `flurry bench stability` as studies: the runs of a scene with each
// method (and dt) and the files they leave (accuracy.csv and .json; stability.csv and
// energy.csv, docs/accuracy.md). The command loads the scene, checks its options and prints.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "base/error.h"
#include "sim/model.h"
#include "study/accuracy.h"

namespace flurry::study {

// The reference every accuracy run is measured against: dopri5 at 1e-12 sampled at T/8
// multiples, and how far fehlberg78 at 1e-13 is from it (m).
struct CrossCheckedReference {
  Trajectory trajectory;
  double difference = 0;
};
// BadInput at the scene file for a scene the reference cannot follow (colliders, emitters).
Result<CrossCheckedReference> crossCheckedReference(const sim::Model& model,
                                                    const std::string& scene);

// The default dts over a span T: T/8 ... T/2048, each a divisor of the samples' spacing.
std::vector<double> defaultAccuracyDts(double T);

struct AccuracyBench {
  std::string scene;  // the file, as given
  double until = 0;   // s: the span every run steps (the model's duration)
  double minTime = 0, crossCheck = 0, sceneSize = 0;
  std::map<sim::Method, std::vector<Run>> runs;  // by method, in the dts' order
};

// Every method at every dt against the reference, each run repeated to minTime seconds.
AccuracyBench runAccuracyBench(const sim::Model& model, const std::string& scene,
                               const std::vector<sim::Method>& methods,
                               const std::vector<double>& dts,
                               const CrossCheckedReference& reference, double minTime);

// Each method's fitted order (fittedOrder over its runs), in the methods' order.
std::vector<std::pair<sim::Method, std::optional<OrderFit>>> fittedOrders(const AccuracyBench& b);

std::string accuracyCsv(const AccuracyBench& bench);
std::string accuracyJson(const AccuracyBench& bench);
// DIR/accuracy.csv, then DIR/accuracy.json.
Status writeAccuracyBench(const AccuracyBench& bench, const std::string& dir);

// How finely `bench stability` bisects each largest stable dt: to 0.1% of it (the help says so
// from this constant; it said 1% while the code did 0.1%).
inline constexpr double kStabilityBisection = 0.001;

// One method's largest stable dt (bisected to kStabilityBisection), nullopt when unbounded.
struct StabilityRow {
  sim::Method method;
  std::optional<double> maxStableDt;
};

struct StabilityBench {
  double omega = 0;  // rad/s: the largest angular frequency of the linearised springs
  std::vector<StabilityRow> rows;
  std::string energyCsv;  // every method's energy over time at one common dt
};

// energyDt 0: the common dt of the energy chart at w h = 0.3 (the scene's dt without a w).
StabilityBench runStabilityBench(const sim::Model& model, const std::vector<sim::Method>& methods,
                                 double energyDt);

std::string stabilityCsv(const StabilityBench& bench);
// DIR/stability.csv, then DIR/energy.csv.
Status writeStabilityBench(const StabilityBench& bench, const std::string& dir);

}  // namespace flurry::study
