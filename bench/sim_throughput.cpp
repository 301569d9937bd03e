// Particle-steps per second of the real step (gravity + linear drag + wind drag, symplectic
// Euler, 3D) next to a minimal structure-of-arrays kernel measured in the same run: the
// roofline, x += v dt; v += a dt over float arrays. Goal: the real step reaches at least half
// the roofline's rate at 1e4 and 1e6 particles. The ratios are printed after the table.
//
// Also the snow scene's full step (turbulence, quadratic drag, wind, sticky ground) at 1e5 and
// 1e6 flakes against the same roofline: it is far from it, the curl-noise field costs 12
// cosines per flake per step (in float, a vectorised polynomial: sim/cosine.h), and the ratio
// says how far.
//
//   ./build/bench/sim_throughput                 (add --benchmark_repetitions=5 on noisy hosts)
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "ratio_reporter.h"
#include "scene/scene_loader.h"
#include "sim/simulation.h"

namespace {

using flurry::sim::Vec3;

void Roofline(benchmark::State& state) {
  const std::size_t n = std::size_t(state.range(0)) * 3;  // 3 components per particle
  std::vector<float> x(n, 0.0f), v(n, 1.0f), a(n, -9.81f);
  const float dt = 1e-3f;
  for (auto _ : state) {
    float* __restrict px = x.data();
    float* __restrict pv = v.data();
    const float* __restrict pa = a.data();
    for (std::size_t i = 0; i < n; ++i) {
      px[i] += pv[i] * dt;
      pv[i] += pa[i] * dt;
    }
    benchmark::DoNotOptimize(x.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

flurry::sim::Model snowLike(std::size_t n, flurry::sim::Precision precision) {
  flurry::sim::Model m;
  m.dimension = 3;
  m.dt = 1e-3;
  m.method = flurry::sim::Method::SymplecticEuler;
  m.precision = precision;
  m.positions.resize(n);
  m.velocities.assign(n, Vec3::Zero());
  m.masses.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    m.positions[i] = Vec3(double(i % 1000), double(i / 1000), 0.0);
    m.masses[i] = 1e-4 * (1 + double(i % 7));
  }
  m.forces = {flurry::sim::Gravity{Vec3(0, -9.81, 0)}, flurry::sim::LinearDrag{1e-4},
              flurry::sim::WindDrag{Vec3(1.5, 0, 0.3), 2e-4}};
  return m;
}

void RealStep(benchmark::State& state, flurry::sim::Precision precision) {
  auto sim = flurry::sim::Simulation::create(snowLike(std::size_t(state.range(0)), precision));
  for (auto _ : state) sim->step();
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

void RealStepFloat(benchmark::State& s) {
  RealStep(s, flurry::sim::Precision::Float);
}
void RealStepDouble(benchmark::State& s) {
  RealStep(s, flurry::sim::Precision::Double);
}

// The snow scene's own forces (gravity, quadratic drag, wind, 12-mode turbulence) and sticky
// ground on N flakes already in the air: the steady state of scenes/snow.toml at N flakes. The
// ground is moved 1 km down so that all N stay in the air however many iterations the benchmark
// runs: settled flakes are skipped by the forces, and landing would make later iterations cheap.
flurry::sim::Model snowScene(std::size_t n) {
  auto loaded = flurry::scene::loadSceneFile(std::string(FLURRY_SOURCE_DIR) + "/scenes/snow.toml");
  if (!loaded) {
    std::fprintf(stderr, "%s\n", loaded.error().text().c_str());
    std::exit(1);
  }
  flurry::sim::Model m = loaded->model;
  m.emitters.clear();
  for (flurry::sim::ColliderSpec& c : m.colliders)
    if (auto* ground = std::get_if<flurry::sim::PlaneCollider>(&c)) ground->point.y() = -1000;
  for (std::size_t i = 0; i < n; ++i) {
    const double u = double(i) / double(n);
    m.positions.emplace_back(18 * u - 9, 0.5 + 5 * std::fmod(u * 977, 1.0),
                             17 * std::fmod(u * 131, 1.0) - 14);
    m.velocities.emplace_back(0, -1, 0);
    m.masses.push_back(2e-6 + 3e-6 * std::fmod(u * 37, 1.0));
  }
  return m;
}

void Snow(benchmark::State& state) {
  auto sim = flurry::sim::Simulation::create(snowScene(std::size_t(state.range(0))));
  for (auto _ : state) sim->step();
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

BENCHMARK(Roofline)->Arg(10000)->Arg(100000)->Arg(1000000);
BENCHMARK(Snow)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);
BENCHMARK(RealStepFloat)->Arg(10000)->Arg(1000000);
BENCHMARK(RealStepDouble)->Arg(10000)->Arg(1000000);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  flurry::bench::RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  std::printf("\nratio to the roofline (goal >= 0.5):\n");
  for (const char* size : {"10000", "100000", "1000000"}) {
    auto* roof = reporter.find(std::string("Roofline/") + size);
    if (!roof) continue;
    for (const char* name : {"RealStepFloat", "RealStepDouble", "Snow"}) {
      auto* real = reporter.find(std::string(name) + "/" + size);
      if (!real) continue;
      std::printf("  %-15s n=%-8s %.3g vs %.3g particle-steps/s: %.2f\n", name, size,
                  real->itemsPerSecond, roof->itemsPerSecond,
                  real->itemsPerSecond / roof->itemsPerSecond);
    }
  }
  benchmark::Shutdown();
  return 0;
}
