// The timed loop of the cloth benchmarks (bench/cloth.cpp, bench/bullet_cloth.cpp): untimed
// steps while the sheet falls taut, then one timed step a benchmark iteration, with the largest
// spring strain over every step, solver iterations a step and the spring count as counters.
#pragma once

#include <benchmark/benchmark.h>

#include <algorithm>
#include <functional>

#include "sim/simulation.h"

namespace flurry::bench {

constexpr int kClothSettleSteps = 30;  // half a second at 1/60 s: the sheet falls taut

// `afterStep` runs untimed after each timed step (a check against a reference, say).
inline void timeClothSteps(benchmark::State& state, sim::Simulation& sim,
                           const std::function<void()>& afterStep = {}) {
  double strain = 0;
  for (int i = 0; i < kClothSettleSteps; ++i) {
    sim.step();
    strain = std::max(strain, sim::maxSpringStrain(sim));
  }
  const auto iterations0 = sim.solverIterations();
  for (auto _ : state) {
    sim.step();
    state.PauseTiming();
    strain = std::max(strain, sim::maxSpringStrain(sim));
    if (afterStep) afterStep();
    state.ResumeTiming();
  }
  state.counters["iterations_per_step"] =
      double(sim.solverIterations() - iterations0) / double(state.iterations());
  state.counters["max_strain_%"] = 100 * strain;
  state.counters["springs"] = double(sim.model().springs.size());
}

}  // namespace flurry::bench
