// Speed against accuracy: runs of the scene with each method and dt against an independent
// reference (Boost.Odeint's Dormand–Prince 5(4), controlled, on flurry's own force code), and
// stability limits by bisection. Used by `flurry bench accuracy|stability` and method = "auto".
#pragma once

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "base/error.h"
#include "sim/model.h"
#include "sim/simulation.h"

namespace flurry::study {

// Positions of every particle at given times: positions[k][i] at times[k].
struct Trajectory {
  std::vector<double> times;
  std::vector<std::vector<sim::Vec3>> positions;
};

enum class ReferenceStepper { DormandPrince5, Fehlberg78 };

// Integrates the model's forces (double precision, pins held) from its initial state with an
// error-controlled odeint stepper at abs = rel = tolerance, reporting at `times` (ascending).
// Contact constraints (colliders) are not smooth and are refused (BadInput), as are emitters.
Status referenceTrajectory(const sim::Model& model, const std::vector<double>& times,
                           ReferenceStepper stepper, double tolerance, Trajectory& out);

// Largest position difference between two trajectories at their common times.
double maxDifference(const Trajectory& a, const Trajectory& b);

// Largest distance between the same particle's positions in a and b (over their common ones), m.
double maxDistance(const std::vector<sim::Vec3>& a, const std::vector<sim::Vec3>& b);

// A run's wall time, repeated until the repetitions add up to minSeconds (as Google Benchmark
// repeats to a minimum time): one sample of a 1 ms run is mostly the machine's noise. `first`
// is the first run's time, `rerun` runs it again and returns its time.
struct RepeatedTime {
  double median = 0;  // s
  int repetitions = 1;
};
RepeatedTime repeatToMinimum(double first, double minSeconds, const std::function<double()>& rerun);

struct Run {
  sim::Method method;
  double dt = 0;
  std::int64_t steps = 0;
  std::int64_t forceEvals = 0;
  std::int64_t work = 0;   // force evaluations, plus CG iterations for implicit Euler
  double wallSeconds = 0;  // the median over the repetitions
  int repetitions = 1;     // runs timed (each the whole run)
  double errorFinal = 0;   // max over particles of |x - x_ref| at the last sample time
  double errorL2 = 0;      // sqrt(mean over sample times of that max error squared)
  bool blewUp = false;     // NaN/inf, or a position error above 1000 x the scene's size
};

// Runs model with method at dt to the reference's last time, comparing at its times (each must
// be a multiple of dt up to rounding; others compare the last step before them). The run is
// repeated until the repetitions' wall times add up to minSeconds, and wallSeconds is their
// median (as Google Benchmark repeats to a minimum time): one sample of a 1 ms run is mostly
// the machine's noise. The runs are deterministic: every repetition has the same errors.
Run runAgainst(const sim::Model& model, sim::Method method, double dt, const Trajectory& ref,
               double minSeconds = 0);

// A convergence order and the runs it was fitted over.
struct OrderFit {
  double order = 0;             // slope of log(error_final) against log(dt)
  double dtMin = 0, dtMax = 0;  // s: the fitted runs' range of dt
  int points = 0;               // how many runs were fitted
};

// The order over the asymptotic range: of the runs that did not blow up, with an error above
// rounding (1e-11) and below 0.1 of the scene's size, sorted by dt, the window of at least 3
// neighbours nearest the smallest dt whose local slopes all lie within 0.2 + 0.1 |order| of the
// window's fitted order, grown as far as it stays so; with no such window, the two smallest dts.
// Pre-asymptotic runs (implicit Euler's error saturating at large dt, where it damps the motion
// away) fall outside it, as does a floor at the smallest dts.
std::optional<OrderFit> fittedOrder(const std::vector<Run>& runs, double sceneSize);

// The largest natural frequency of the linearised springs (and walls) at the initial state,
// sqrt(lambda_max(M^-1/2 K M^-1/2)) in rad/s; 0 when the scene has no stiffness.
double maxAngularFrequency(const sim::Model& model);

// Blown up: NaN/inf; a particle more than 100x the scene's size from its initial centre; or the
// mean |energy| over the last tenth of the run above 10x its initial value and the mean over
// the first tenth (window means, so that the bounded energy oscillation of a symplectic method
// near its limit, which peaks at 1/(1 - wh/2) times the start, is not mistaken for growth).
// The energy test is skipped when the initial energy is ~0, where "10x" means nothing.
bool blowsUp(const sim::Model& model, sim::Method method, double dt, std::int64_t steps);

// Largest dt that stays stable for max(duration / dt, minSteps) steps, bisected to `relative`;
// nullopt when no limit is found below `ceiling` (unconditionally stable).
std::optional<double> maxStableDt(const sim::Model& model, sim::Method method, double start,
                                  double ceiling, double relative, std::int64_t minSteps);

// Theoretical critical wh on x'' = -w^2 x, or nullopt (none, or unbounded).
std::optional<double> theoreticalLimit(sim::Method method);
std::string theoryText(sim::Method method);

// The scene's extent (bounding-box diagonal of the initial positions, at least 1 m).
double sceneSize(const sim::Model& model);

}  // namespace flurry::study

namespace flurry::study {

struct Choice {
  sim::Method method = sim::Method::SymplecticEuler;
  double dt = 0;
  double estimatedError = 0;  // m, over the whole duration
  std::int64_t work = 0;      // force evaluations (+ CG iterations) over the whole duration
  std::string reason;         // one line for the user
};

// method = "auto": picks the method and dt with the least work whose error against the odeint
// reference stays within model.tolerance and that is stable. A pilot over the first
// min(duration, 2 s) measures each candidate's error, extrapolated linearly to the duration
// (global error of a stable method grows about linearly in time, as phase error does); a method
// with a known stability limit must also keep w dt below 0.9 of it. Errors: scenes with colliders.
// `stop` is asked before each candidate's run (Interrupted).
Status chooseMethod(const sim::Model& model, Choice& out, const sim::StopToken& stop = {});

}  // namespace flurry::study
