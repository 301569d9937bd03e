// flurry's RK4 against Boost.Odeint's generic runge_kutta4, both on flurry's force code, same
// problem, same dt, same number of steps (so the same error, checked at start-up):
//  - local forces only (gravity, drag, wind), 1e4 and 1e6 particles: flurry's fused
//    structure-of-arrays RK4 against odeint's stage-by-stage vector algebra. Goal: >= 5x.
//  - a 32 x 32 cloth (structural, shear, bend springs): flurry's generic RK4. Goal: no slower.
//
//   ./build/bench/integrators
#include <benchmark/benchmark.h>

#include <boost/numeric/odeint.hpp>
#include <cstdio>
#include <memory>

#include "scene/scene_loader.h"
#include "ratio_reporter.h"
#include "sim/simulation.h"
#include "sim/system.h"

namespace {

using namespace flurry;
using Phase = std::vector<double>;
constexpr double kDt = 1e-3;

sim::Model localForces(std::size_t n) {
  sim::Model m;
  m.dimension = 3;
  m.dt = kDt;
  m.method = sim::Method::RK4;
  for (std::size_t i = 0; i < n; ++i) {
    m.positions.emplace_back(double(i % 1000), double(i / 1000), 0.0);
    m.velocities.emplace_back(0.1 * double(i % 7), 0, 0);
    m.masses.push_back(1e-4 * (1 + double(i % 5)));
  }
  m.forces = {sim::Gravity{sim::Vec3(0, -9.81, 0)}, sim::LinearDrag{1e-4},
              sim::WindDrag{sim::Vec3(1.5, 0, 0.3), 2e-4}};
  return m;
}

sim::Model cloth32() {
  auto r = scene::loadSceneString(R"(dimension = 3
dt = 0.001
method = "rk4"
[[grid]]
origin = [-0.5, 0, 0]
spacing = [0.03225806, 0.03225806, 0]
counts = [32, 32, 1]
mass = 0.001
structural = 50.0
shear = 10.0
bend = 2.0
spring_damping = 0.01
pin = "top_corners"
[[force]]
type = "gravity"
)",
                                  "cloth32");
  if (!r) std::fprintf(stderr, "%s\n", r.error().text().c_str());
  return r->model;
}

sim::Model modelFor(int which) {
  return which == 0 ? cloth32() : localForces(std::size_t(which));
}

void Flurry(benchmark::State& state) {
  auto sim = sim::Simulation::create(modelFor(int(state.range(0))));
  sim->step();  // as for odeint: first-touch of every buffer outside the timing
  for (auto _ : state) sim->step();
  state.SetItemsProcessed(state.iterations() * std::int64_t(sim->particleCount()));
}

// odeint on the same force code: X' = [v; a(t, x, v)], pins held by the constraint stage.
struct OdeintRun {
  explicit OdeintRun(const sim::Model& m)
      : model(m), system(model), state(system.initialState(model)), X(state.phase) {}
  void step() {
    const std::size_t dofs = state.dofs();
    stepper.do_step(
        [&](const Phase& x, Phase& dx, double t) {
          std::copy(x.begin() + dofs, x.end(), dx.begin());
          system.accelerations(state, t, x.data(), x.data() + dofs, dx.data() + dofs);
        },
        X, t, kDt);
    t += kDt;
  }
  sim::Model model;
  sim::System<double> system;
  sim::State<double> state;
  Phase X;
  double t = 0;
  boost::numeric::odeint::runge_kutta4<Phase> stepper;
};

void Odeint(benchmark::State& state) {
  OdeintRun run(modelFor(int(state.range(0))));
  run.step();  // odeint sizes its stage buffers on the first step: keep that out of the timing
  for (auto _ : state) run.step();
  state.SetItemsProcessed(state.iterations() * std::int64_t(run.state.count));
}

// Same problem, same answer: 100 steps of each, largest position difference.
double agreement(int which) {
  sim::Model m = modelFor(which);
  auto sim = sim::Simulation::create(m);
  OdeintRun run(m);
  for (int i = 0; i < 100; ++i) {
    sim->step();
    run.step();
  }
  double worst = 0;
  const std::size_t n = sim->particleCount();
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k)
      if (!run.system.isPinned(i))
        worst = std::max(worst, std::abs(sim->position(i)[k] - run.X[k * n + i]));
  return worst;
}

BENCHMARK(Odeint)
    ->Arg(10000)
    ->Arg(1000000)
    ->Arg(0)
    ->Unit(benchmark::kMicrosecond)
    ->MinWarmUpTime(0.5);
BENCHMARK(Flurry)
    ->Arg(10000)
    ->Arg(1000000)
    ->Arg(0)
    ->Unit(benchmark::kMicrosecond)
    ->MinWarmUpTime(0.5);

}  // namespace

int main(int argc, char** argv) {
  for (int which : {10000, 0})
    std::printf("flurry vs odeint after 100 RK4 steps (%s): max position difference %.3g m\n",
                which ? "1e4 local" : "32x32 cloth", agreement(which));
  benchmark::Initialize(&argc, argv);
  flurry::bench::RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  std::printf(
      "\nodeint runge_kutta4 time / flurry rk4 time per step (goal: >= 5 local, >= 1 cloth):\n");
  for (auto [arg, name] :
       {std::pair{"10000", "local forces, 1e4"}, std::pair{"1000000", "local forces, 1e6"},
        std::pair{"0", "cloth 32x32"}}) {
    auto* ours = reporter.find(std::string("Flurry/") + arg);
    auto* theirs = reporter.find(std::string("Odeint/") + arg);
    if (ours && theirs)
      std::printf("  %-18s %10.1f us vs %10.1f us: %.2fx\n", name, ours->realTimeNs / 1e3,
                  theirs->realTimeNs / 1e3, theirs->realTimeNs / ours->realTimeNs);
  }
  benchmark::Shutdown();
  return 0;
}
