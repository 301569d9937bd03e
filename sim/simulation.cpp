#include "sim/simulation.h"

#include <cmath>
#include <cstring>
#include <sstream>

#include "sim/integrators.h"

namespace flurry::sim {
namespace {

template <typename Real>
class SimulationImpl final : public Simulation {
 public:
  explicit SimulationImpl(const Model& model)
      : Simulation(model),
        system_(model_),
        state_(system_.initialState(model_)),
        integrator_(system_, model_.method) {}

  void step() override {
    const double t = time();
    integrator_.advance(state_, t, Real(model_.dt));  // accumulate forces, derivatives, integrate
    system_.applyConstraints(state_);                 // pins, then ground contact
    state_.step = ++steps_;
    solverIterations_ += integrator_.lastSolverIterations();
  }

  std::size_t particleCount() const override { return state_.count; }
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
    // a blow-up too. Only then look for the culprit.
    Real sum = 0;
    for (Real value : state_.phase) sum += value;
    if (std::isfinite(sum)) return std::nullopt;
    BlowUp b{steps_, time(), 0, "position"};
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

  std::uint64_t stateHash() const override {
    std::uint64_t h = 0xcbf29ce484222325ULL;
    const auto* bytes = reinterpret_cast<const unsigned char*>(state_.phase.data());
    for (std::size_t i = 0; i < state_.phase.size() * sizeof(Real); ++i) {
      h ^= bytes[i];
      h *= 0x100000001b3ULL;
    }
    return h;
  }

  double energy() const override { return system_.energy(state_); }
  std::int64_t forceEvaluations() const override { return system_.forceEvaluations(); }
  std::int64_t solverIterations() const override { return solverIterations_; }

 private:
  Vec3 component(const Real* a, std::size_t i) const {
    Vec3 out = Vec3::Zero();
    for (int k = 0; k < state_.dim; ++k) out[k] = double(a[k * state_.count + i]);
    return out;
  }

  System<Real> system_;
  State<Real> state_;
  Integrator<Real> integrator_;
  std::int64_t solverIterations_ = 0;
};

}  // namespace

std::unique_ptr<Simulation> Simulation::create(const Model& model) {
  if (model.precision == Precision::Float) return std::make_unique<SimulationImpl<float>>(model);
  return std::make_unique<SimulationImpl<double>>(model);
}

std::int64_t stepsToReach(double t, double dt) {
  double steps = t / dt;
  double nearest = std::round(steps);
  if (std::abs(steps - nearest) <= 1e-9 * std::max(1.0, nearest)) return std::int64_t(nearest);
  return std::int64_t(std::ceil(steps));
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
