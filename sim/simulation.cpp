#include "sim/simulation.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>

#include "sim/integrators.h"
#include "sim/lifecycle.h"
#include "sim/random.h"
#include "sim/state_io.h"
#include "sim/trails.h"
#include "sim/validate.h"

namespace flurry::sim {
namespace {

template <typename Real>
class SimulationImpl final : public Simulation {
 public:
  explicit SimulationImpl(const Model& model)
      : Simulation(model),
        system_(model_),
        state_(system_.initialState(model_)),
        integrator_(system_, model_.method, model_.implicitSolver, localGlobalSettings(model_)) {
    if (!model_.emitters.empty()) {
      lifecycle_ = std::make_unique<const Lifecycle<Real>>(model_);
      lifecycle_->start(state_);
    }
    if (!model_.trails.empty()) {
      trails_ = std::make_unique<const Trails<Real>>(model_);
      trails_->start(state_);
    }
  }

  std::int64_t stepCount() const override { return state_.step; }

  void step() override {
    const double t = time();
    integrator_.advance(state_, t, Real(model_.dt));  // accumulate forces, derivatives, integrate
    system_.applyConstraints(state_);                 // pins, then ground contact
    ++state_.step;
    solverIterations_ += integrator_.lastSolverIterations();
    if (lifecycle_) lifecycle_->ageAndEmit(state_, time());  // age and emit
    if (trails_) trails_->sample(state_);                    // the trails' samples
  }

  std::size_t particleCount() const override { return state_.count; }
  bool isAlive(std::size_t i) const override { return state_.alive.empty() || state_.alive[i]; }
  std::size_t aliveCount() const override {
    if (state_.alive.empty()) return state_.count;
    std::size_t n = 0;
    for (auto a : state_.alive) n += a;
    return n;
  }
  std::int64_t emittedCount() const override {
    std::int64_t n = 0;
    for (auto e : state_.emitted) n += e;
    return n;
  }

  void appendPoints(DrawList& out) const override {
    if (lifecycle_) return lifecycle_->appendPoints(state_, time(), out);
    const Look& look = model_.look;
    auto vertex = [](const Vec3& x, double size, const Eigen::Vector4d& c) {
      return PointVertex{float(x.x()),    float(x.y()),    float(x.z()),    float(size),
                         colorByte(c[0]), colorByte(c[1]), colorByte(c[2]), colorByte(c[3])};
    };
    for (std::size_t i = 0; i < state_.count; ++i) {
      const bool pinned = state_.invMass[i] == 0;  // an anchor: drawn in its own look
      out.points.push_back(pinned ? vertex(position(i), look.pinnedSize, look.pinnedColor)
                                  : vertex(position(i), look.pointSize, look.pointColor));
    }
  }
  void appendTrails(DrawList& out) const override {
    if (trails_) trails_->appendLines(state_, out);
  }
  Vec3 position(std::size_t i) const override { return component(state_.x(), i); }
  Vec3 velocity(std::size_t i) const override { return component(state_.v(), i); }

  void positionsXyz(float* out) const override {
    const std::size_t n = state_.count;
    const Real* x = state_.x();
    for (std::size_t i = 0; i < n; ++i) {
      out[3 * i + 0] = float(x[i]);
      out[3 * i + 1] = float(x[n + i]);
      out[3 * i + 2] = state_.dim == 3 ? float(x[2 * n + i]) : 0.0f;
    }
  }

  std::optional<BlowUp> findBlowUp() const override {
    // Any NaN or inf makes the sum non-finite; so does overflow of huge finite values, which is
    // a blow-up too. Only then look for the culprit. Sixteen interleaved partial sums, not one:
    // a single chain of dependent additions cannot vectorise (without -ffast-math the order is
    // kept) and cost ~1 ms a step on the snow scene's 10^6 values.
    constexpr std::size_t kLanes = 16;
    Real partial[kLanes] = {};
    const Real* phase = state_.phase.data();
    const std::size_t size = state_.phase.size(), whole = size - size % kLanes;
    for (std::size_t d = 0; d < whole; d += kLanes)
      for (std::size_t j = 0; j < kLanes; ++j) partial[j] += phase[d + j];
    for (std::size_t d = whole; d < size; ++d) partial[0] += phase[d];
    Real sum = 0;
    for (Real value : partial) sum += value;
    if (std::isfinite(sum)) return std::nullopt;
    BlowUp b{state_.step, time(), 0, "position"};
    const std::size_t n = state_.count, dofs = state_.dofs();
    for (std::size_t d = 0; d < state_.phase.size(); ++d)
      if (!std::isfinite(state_.phase[d])) {
        b.particle = d % n;
        b.quantity = d < dofs ? "position" : "velocity";
        return b;
      }
    // Overflowed sum of finite values: name the largest component.
    std::size_t worst = 0;
    for (std::size_t d = 1; d < state_.phase.size(); ++d)
      if (std::abs(state_.phase[d]) > std::abs(state_.phase[worst])) worst = d;
    b.particle = worst % n;
    b.quantity = worst < dofs ? "position" : "velocity";
    return b;
  }

  std::uint64_t stateHash() const override { return sim::stateHash(state_); }
  void saveState(std::vector<unsigned char>& out) const override { writeState(state_, out); }
  std::size_t savedStateBytes() const override { return stateBytes(state_); }
  Status loadState(const unsigned char* data, std::size_t size,
                   std::uint64_t expectedHash) override {
    State<Real> loaded = system_.initialState(model_);
    if (lifecycle_) lifecycle_->start(loaded);  // the arrays' sizes this model expects
    if (trails_) trails_->start(loaded);
    if (Status read = readState(data, size, loaded); !read) return read;
    if (Status values = checkStateValues(loaded); !values) return values;
    const double t = double(loaded.step) * model_.dt;
    if (lifecycle_)
      if (Status births = lifecycle_->checkState(loaded, t); !births) return births;
    if (const std::uint64_t got = sim::stateHash(loaded); got != expectedHash) {
      char text[96];
      std::snprintf(text, sizeof text, "corrupted: its state hashes to %016llx, not %016llx",
                    static_cast<unsigned long long>(got),
                    static_cast<unsigned long long>(expectedHash));
      return badInput(text);
    }
    state_ = std::move(loaded);
    return {};
  }

  double energy() const override { return system_.energy(state_); }
  double kineticEnergy() const override { return system_.kineticEnergy(state_); }
  std::int64_t forceEvaluations() const override { return system_.forceEvaluations(); }
  std::int64_t solverIterations() const override { return solverIterations_; }

 private:
  Vec3 component(const Real* a, std::size_t i) const {
    Vec3 out = Vec3::Zero();
    for (int k = 0; k < state_.dim; ++k) out[k] = double(a[k * state_.count + i]);
    return out;
  }

  const System<Real> system_;
  State<Real> state_;
  Integrator<Real> integrator_;  // scratch only (sim/integrators.h)
  std::int64_t solverIterations_ = 0;
  std::unique_ptr<const Lifecycle<Real>> lifecycle_;  // only with emitters
  std::unique_ptr<const Trails<Real>> trails_;        // only with [[trail]]s
};

}  // namespace

std::unique_ptr<Simulation> Simulation::create(const Model& model) {
#ifndef NDEBUG
  // The loader refuses what breaks an invariant with the key's place; a model made any other way
  // (a test, a benchmark, a checkpoint's scene) is held to them here, in the builds with
  // assertions (the sanitizer lane).
  if (const Status valid = validate(model); !valid) {
    std::fprintf(stderr, "Simulation::create: %s\n", valid.error().message.c_str());
    assert(false && "the model breaks an invariant of sim/validate.h");
  }
#endif
  if (model.precision == Precision::Float) return std::make_unique<SimulationImpl<float>>(model);
  return std::make_unique<SimulationImpl<double>>(model);
}

Status Simulation::advanceTo(std::int64_t target, const StopToken& stop) {
  while (stepCount() < target) {
    if (stop && stop()) return Error{ErrorKind::Interrupted, "interrupted", {}};
    step();
    if (std::optional<BlowUp> blowUp = findBlowUp())
      return Error{ErrorKind::BlowUp, describeBlowUp(*blowUp, model_), {}};
  }
  return {};
}

std::int64_t stepsToReach(double t, double dt) {
  double steps = t / dt;
  double nearest = std::round(steps);
  if (std::abs(steps - nearest) <= 1e-9 * std::max(1.0, nearest)) return std::int64_t(nearest);
  return std::int64_t(std::ceil(steps));
}

Status checkStepCount(const char* what, double t, double dt) {
  const double steps = t / dt;
  if (steps <= kMaxSteps) return {};
  std::ostringstream out;
  out << what << " / dt = " << t << " s / " << dt << " s = " << steps
      << " steps, more than one run takes (" << kMaxSteps << "); give a larger dt or a shorter "
      << what;
  return badInput(out.str());
}

double maxSpringStrain(const Simulation& sim) {
  double worst = 0;
  for (const Spring& sp : sim.model().springs)
    if (sp.rest > 0)
      worst = std::max(
          worst,
          std::abs((sim.position(std::size_t(sp.a)) - sim.position(std::size_t(sp.b))).norm() -
                   sp.rest) /
              sp.rest);
  return worst;
}

double maxDistance(const Simulation& a, const Simulation& b) {
  double d = 0;
  for (std::size_t i = 0; i < std::min(a.particleCount(), b.particleCount()); ++i)
    d = std::max(d, (a.position(i) - b.position(i)).norm());
  return d;
}

std::int64_t stepAtOrBefore(double t, double dt) {
  // The small allowance keeps t = k dt on step k when t / dt rounds just below k.
  return std::int64_t(std::floor(t / dt + 1e-9));
}

std::string describeBlowUp(const BlowUp& b, const Model& model) {
  std::ostringstream out;
  out << "numerical blow-up at step " << b.step << " (t = " << b.time << " s): particle "
      << b.particle << " has a non-finite " << b.quantity << " with " << methodName(model.method)
      << " at dt = " << model.dt << " s; try a smaller dt than " << model.dt << " s";
  if (model.method != Method::ImplicitEuler) out << " or a more stable method (implicit_euler)";
  return out.str();
}

}  // namespace flurry::sim
