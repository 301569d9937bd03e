// Cloth solvers side by side (`flurry bench cloth`): for each implicit Euler solver and setting,
// the time a step takes and how far the sheet is after a span from the converged implicit Euler
// solution at the same dt and from a small-dt reference.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "base/error.h"
#include "sim/model.h"

namespace flurry::study {

// One way of solving the implicit Euler step.
struct ClothSetting {
  std::string name;  // e.g. "local_global_5", "chebyshev_tol_1e-05", "newton_cg"
  sim::Model::ImplicitSolver solver = sim::Model::ImplicitSolver::LocalGlobal;
  sim::Model::Acceleration acceleration = sim::Model::Acceleration::None;
  int iterations = 2;    // the count, or the cap with a tolerance
  double tolerance = 0;  // m (sim::Model::localGlobalTolerance)
  sim::Model::GlobalSolve solve = sim::Model::GlobalSolve::Direct;
};

// Local/global and Chebyshev at 1, 2, 5, 10, 20 iterations, both with tolerances, L-BFGS at 5,
// 10, 20 and with tolerances, local/global with a multigrid cycle for its solve at 1, 2, 5, 10,
// 20 and with tolerances, Newton-CG (one linearised step) and Newton to 1e-6 m.
std::vector<ClothSetting> clothSettings();
sim::Model withSetting(const sim::Model& model, const ClothSetting& setting);

// The converged implicit Euler solution at the model's dt: Newton's method (sim/newton_springs.h)
// until its step is below `tolerance` (capped at kReferenceCap iterations a step).
constexpr int kReferenceCap = 100;
sim::Model convergedSetting(const sim::Model& model, double tolerance);

struct ClothRun {
  std::string setting;
  double msPerStep = 0;  // median over the repetitions of the whole run
  int repetitions = 1;
  double iterationsPerStep = 0;  // local/global or CG iterations
  double errorConverged = 0;     // m: max |x - x_converged| at the end
  double errorSmallDt = 0;       // m: max |x - x_small_dt| at the end
  double maxStrain = 0;          // largest spring strain at the end
};

// Positions after `seconds` of the model at its own dt, and the steps' wall time.
std::vector<sim::Vec3> positionsAfter(const sim::Model& model, double seconds,
                                      double* wallSeconds = nullptr,
                                      double* iterationsPerStep = nullptr,
                                      double* maxStrain = nullptr);

// Runs the setting to `seconds`, repeated until the runs add up to minSeconds (median kept).
ClothRun runCloth(const sim::Model& model, const ClothSetting& setting, double seconds,
                  const std::vector<sim::Vec3>& converged, const std::vector<sim::Vec3>& smallDt,
                  double minSeconds);

// The references of `flurry bench cloth`: the converged implicit Euler solution (Newton to a
// step of 1e-11 m, checked against 1e-12 m) and a small-dt reference (velocity Verlet at
// dt/256, checked against dt/512: the motion the implicit Euler step approximates).
constexpr double kConvergedTolerance = 1e-11;  // m
constexpr int kSmallDtDivisor = 256;

struct ClothReferences {
  std::vector<sim::Vec3> converged, smallDt;
  double convergedCheck = 0, smallDtCheck = 0;  // m: against the tighter solve, the half dt
  double convergedIterations = 0;               // a step
};

ClothReferences clothReferences(const sim::Model& model, double until);

struct ClothCase {
  std::string name;  // "64x64", or the scene file
  sim::Model model;
  ClothReferences refs;
  std::vector<ClothRun> runs;
};

// A scene's case; BadInput at the scene for one with colliders: Newton, the converged
// reference, takes contact as a projection after the step, while plain and Chebyshev
// local/global hold it inside theirs, so their steps would not be the same step.
Result<ClothCase> clothCase(const std::string& scene, const sim::Model& model);

// Issue 19's goal: within 1 mm of the converged solution after the run.
constexpr double kClothGoal = 1e-3;  // m

// The setting with the fewest ms a step among those within `goal` of the converged solution
// ("" if none): what a scene asking for that accuracy should use.
std::string cheapestWithin(const ClothCase& c, double goal);

// Told as the study goes: a case's references are computed, a setting's run is done.
struct ClothProgress {
  std::function<void(const ClothCase&)> starting;  // before its references
  std::function<void(const ClothCase&)> referenced;
  std::function<void(const ClothCase&, const ClothRun&)> ran;
};

// Each case's references, then every setting of clothSettings() run to `until`.
void runClothBench(std::vector<ClothCase>& cases, double until, double minSeconds,
                   const ClothProgress& progress);

std::string clothCsv(const std::vector<ClothCase>& cases);
std::string clothJson(const std::vector<ClothCase>& cases, double until, double minSeconds);
// DIR/cloth.csv, then DIR/cloth.json.
Status writeClothBench(const std::vector<ClothCase>& cases, double until, double minSeconds,
                       const std::string& dir);

}  // namespace flurry::study
