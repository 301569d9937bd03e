// Cloth at the frame step: the scenes/cloth.toml sheet (structural, shear and bend springs,
// pinned along the top, gravity and drag) at N x N, implicit Euler at dt = 1/60 s, single
// thread, solved by Liu et al.'s local/global iterations (the default count, factored once) and
// by Baraff-Witkin's Newton step with Jacobi-preconditioned CG. Reports ms per step, solver
// iterations per step and the largest spring strain over every step run (the first half second,
// when the sheet falls taut, then the timed ones). Bullet's btSoftBody on the same sheet, in the
// same run as flurry's local/global: bench/bullet_cloth.cpp.
//
//   ./build/bench/cloth
#include <benchmark/benchmark.h>

#include "cloth_steps.h"
#include "scene/cloth_sheet.h"
#include "sim/simulation.h"

namespace {

using namespace flurry;

sim::Model cloth(int n, bool localGlobal) {
  sim::Model m = scene::clothSheet(n);
  if (localGlobal) m.implicitSolver = sim::Model::ImplicitSolver::LocalGlobal;
  return m;
}

void Cloth(benchmark::State& state, bool localGlobal) {
  auto sim = sim::Simulation::create(cloth(int(state.range(0)), localGlobal));
  bench::timeClothSteps(state, *sim);
}

void ClothCG(benchmark::State& s) {
  Cloth(s, false);
}
void ClothLocalGlobal(benchmark::State& s) {
  Cloth(s, true);
}

BENCHMARK(ClothLocalGlobal)
    ->Arg(32)
    ->Arg(64)
    ->Arg(128)
    ->Arg(256)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(30);
BENCHMARK(ClothCG)->Arg(32)->Arg(64)->Arg(128)->Unit(benchmark::kMillisecond)->Iterations(10);

}  // namespace

BENCHMARK_MAIN();
