// sim::Simulation: a model, its state and its integrator behind one precision-independent
// interface, for the command line, tests and benchmarks. The step reads like its stages.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "base/error.h"
#include "sim/draw_list.h"
#include "sim/model.h"

namespace flurry::sim {

// A numerical blow-up: the first particle whose state is not finite.
struct BlowUp {
  std::int64_t step = 0;  // the step that produced it
  double time = 0;
  std::size_t particle = 0;
  std::string quantity;  // "position" or "velocity"
};

// Asked between steps whether to stop; an empty token never stops.
using StopToken = std::function<bool()>;

class Simulation {
 public:
  // The model is copied; it is not changed afterwards.
  static std::unique_ptr<Simulation> create(const Model& model);
  virtual ~Simulation() = default;

  const Model& model() const { return model_; }
  virtual std::int64_t stepCount() const = 0;
  double time() const { return double(stepCount()) * model_.dt; }

  // One step of model().dt: integrate, then apply constraints.
  virtual void step() = 0;
  // Steps until stepCount() reaches `target` (nothing when it already has), checking after each
  // step that the state is finite, and before each whether `stop` asks to stop (Ctrl-C, a
  // feed's shutdown: anything that polls cheaply). The one stepping loop of every caller, so a
  // blow-up is never stepped past and a stop is seen within one step. An Error of kind BlowUp
  // (describeBlowUp's text; stepCount() is the step that blew up) or Interrupted ("interrupted")
  // when it ends early.
  Status advanceTo(std::int64_t target, const StopToken& stop = {});
  // Slots: the initial particles, then every emitter's ring of slots (alive or not).
  virtual std::size_t particleCount() const = 0;
  virtual bool isAlive(std::size_t i) const = 0;
  virtual std::size_t aliveCount() const = 0;
  virtual std::int64_t emittedCount() const = 0;  // births so far, all emitters
  // The living particles as points: per-particle size and brightness where an emitter drew
  // them, the look's otherwise; alpha fading over an emitted particle's last `fade` seconds.
  virtual void appendPoints(DrawList& out) const = 0;
  // The [[trail]] particles' paths as segments (sim/trails.h); nothing in a scene without them.
  virtual void appendTrails(DrawList& out) const = 0;
  virtual Vec3 position(std::size_t i) const = 0;
  virtual Vec3 velocity(std::size_t i) const = 0;
  // All positions as interleaved float xyz (z = 0 in 2D), 3 * particleCount() values.
  virtual void positionsXyz(float* out) const = 0;
  // Scans the state for NaN/inf; cheap when everything is finite (one reduction).
  virtual std::optional<BlowUp> findBlowUp() const = 0;
  // FNV-1a over the raw bytes of every array of the state (sim/state_io.h): the determinism
  // fingerprint.
  virtual std::uint64_t stateHash() const = 0;
  // The whole state as bytes (sim/state_io.h), and back: loadState replaces the state with one
  // saved from a simulation of the same model whose stateHash() was expectedHash, or returns
  // what is wrong and changes nothing. Stepping on from a loaded state gives the bits an
  // uninterrupted run gives. Checkpoint files: sim/checkpoint.h.
  virtual void saveState(std::vector<unsigned char>& out) const = 0;
  // How many bytes saveState appends (the state's arrays have this model's sizes whatever the
  // step, so a checkpoint's length is known before one is read).
  virtual std::size_t savedStateBytes() const = 0;
  virtual Status loadState(const unsigned char* data, std::size_t size,
                           std::uint64_t expectedHash) = 0;
  virtual double energy() const = 0;  // kinetic + gravitational + elastic, J
  virtual double kineticEnergy() const = 0;
  virtual std::int64_t forceEvaluations() const = 0;
  // Conjugate-gradient iterations summed over all implicit steps (0 for explicit methods).
  virtual std::int64_t solverIterations() const = 0;

 protected:
  explicit Simulation(const Model& model) : model_(model) {}
  const Model model_;
};

// Number of steps of size dt that reach time t (t a multiple of dt up to rounding rounds to it).
// Only for a span within kMaxSteps (checkStepCount): beyond, the count would not fit.
std::int64_t stepsToReach(double t, double dt);

// The most steps one run may take. A step count past it is a mistake in the scene or options
// (dt = 1e-300 s would overflow a 64-bit count; 1e9 steps is hours for a single particle).
inline constexpr double kMaxSteps = 1e9;

// Refuses a span `what` (e.g. "duration") of t seconds that takes more than kMaxSteps steps of dt:
// "duration / dt = 1e+300 steps, more than one run takes (1e+09); give a larger dt or a shorter
// duration". Computed in double, so any finite t and dt > 0 are safe to ask about.
Status checkStepCount(const char* what, double t, double dt);

// The largest relative stretch |(|x_a - x_b| - r) / r| over the springs (0 without springs):
// how far a cloth is from its rest shape.
double maxSpringStrain(const Simulation& sim);

// The largest distance of a particle from itself in another run of the same scene (over the
// particles both have), m: how far two methods, steps or solvers have drifted apart.
double maxDistance(const Simulation& a, const Simulation& b);

// The last step at or before time t (frame times against the simulation step).
std::int64_t stepAtOrBefore(double t, double dt);

// "numerical blow-up at step 6 (t = 0.6 s): particle 1 has a non-finite position with euler at
// dt = 0.1 s; try a smaller dt than 0.1 s or a more stable method (implicit_euler)".
std::string describeBlowUp(const BlowUp& blowUp, const Model& model);

}  // namespace flurry::sim
