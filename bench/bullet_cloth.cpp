// Flurry's cloth next to Bullet 3.24's btSoftBody in one run (issue 19): the bench sheet of
// scene::clothSheet(n) (n x n nodes over 2 m x 2 m, 4.096 kg, pinned along the top, gravity) at
// dt = 1/60 s, one step a frame, single thread. Bullet: a btSoftRigidDynamicsWorld, the patch from
// btSoftBodyHelpers::CreatePatch with one diagonal a quad and bending links
// (generateBendingConstraints(2)), 10 position iterations, as the filer measured it.
// Flurry: implicit Euler by local/global iterations (the default count), plain, L-BFGS, and
// plain with a multigrid cycle for the global solve.
// Every benchmark first takes 30 untimed steps (the sheet falls taut), then kTimedSteps timed
// ones, and reports the largest |length / rest - 1| over its springs (links) over every step.
// Flurry's runs also report how far the sheet is after 1 s from the converged implicit Euler
// path (local/global to an update of 1e-12 m a step). main() prints each flurry time per step
// over Bullet's at the same size, with that distance: issue 19's goal, in one run.
//
// The two are not the same model: Bullet projects each link towards its rest length a few times
// a step (position-based, no stiffness), so its strain says how far 10 iterations are from
// inextensible cloth; flurry's strain is that of springs with finite stiffness, solved
// implicitly.
//
//   ./build/bench/bullet_cloth
#include <BulletSoftBody/btSoftBodyHelpers.h>
#include <BulletSoftBody/btSoftBodyRigidBodyCollisionConfiguration.h>
#include <BulletSoftBody/btSoftRigidDynamicsWorld.h>
#include <benchmark/benchmark.h>
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "cloth_steps.h"
#include "ratio_reporter.h"
#include "scene/cloth_sheet.h"
#include "sim/simulation.h"

namespace {

using namespace flurry;

// 2 s of simulated time: enough steps that one slow step on the shared box moves the mean
// little, few enough that the whole binary runs in seconds.
constexpr int kTimedSteps = 120;
// Each benchmark runs this many times from a fresh sheet and reports the median (the ratios use
// it): single 120-step runs of the 128 x 128 multigrid solve spread 4.5-5.8 ms on this box.
constexpr int kRepetitions = 5;
constexpr double kDt = 1.0 / 60;
constexpr double kSheetMass = 4.096;  // kg, scene::clothSheet's
// The goal's measure: after 1 s (60 steps) within 1 mm of the converged path.
constexpr int kErrorStep = 60;
constexpr double kGoalMm = 1.0;
// The converged path: each step's update to this (its error is ~ update rho / (1 - rho), far
// below a nanometre here; `flurry bench cloth`'s Newton reference agrees to ~2e-10 m).
constexpr double kConverged = 1e-12;  // m
constexpr int kConvergedCap = 100000;

// Bullet's world and the sheet in it. Members are built in this order and torn down in the
// reverse one: the world refers to the dispatcher, broadphase, solver and configuration.
struct BulletSheet {
  btSoftBodyRigidBodyCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btSoftRigidDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  std::unique_ptr<btSoftBody> sheet;

  explicit BulletSheet(int n);
  ~BulletSheet() { world.removeSoftBody(sheet.get()); }
};

BulletSheet::BulletSheet(int n) {
  // The world's constructor points its soft-body info at the broadphase and dispatcher and
  // initialises the sparse SDF; its gravity there is -10, flurry's -9.81.
  btSoftBodyWorldInfo& info = world.getWorldInfo();
  info.m_gravity = btVector3(0, -9.81, 0);
  world.setGravity(info.m_gravity);
  // Row 0 of the patch is the top edge (y = 2.5 m), node (ix, iy) at index iy * n + ix. Bullet's
  // `fixeds` flags pin corners only, so no flag here: the whole top row is pinned below.
  sheet.reset(btSoftBodyHelpers::CreatePatch(info, btVector3(-1, 2.5, 0), btVector3(1, 2.5, 0),
                                             btVector3(-1, 0.5, 0), btVector3(1, 0.5, 0), n, n, 0,
                                             true));
  // Every node the same mass as flurry's particles, kSheetMass / n^2, then mass 0 (pinned) on
  // the top row. setTotalMass would spread the mass over the free nodes only.
  for (int i = 0; i < n * n; ++i) sheet->setMass(i, btScalar(kSheetMass / (n * n)));
  for (int i = 0; i < n; ++i) sheet->setMass(i, 0);
  sheet->generateBendingConstraints(2);
  sheet->m_cfg.piterations = 10;
  world.addSoftBody(sheet.get());
}

// The largest |length / rest length - 1| over the sheet's links, bending links included (flurry
// counts its bend springs too).
double maxLinkStrain(const btSoftBody& sheet) {
  double strain = 0;
  for (int i = 0; i < sheet.m_links.size(); ++i) {
    const btSoftBody::Link& link = sheet.m_links[i];
    const double length = (link.m_n[1]->m_x - link.m_n[0]->m_x).length();
    strain = std::max(strain, std::abs(length / link.m_rl - 1));
  }
  return strain;
}

void BulletCloth(benchmark::State& state) {
  auto bullet = std::make_unique<BulletSheet>(int(state.range(0)));
  // maxSubSteps 0: exactly one step of kDt a call, no interpolation between fixed substeps.
  double strain = 0;
  for (int i = 0; i < bench::kClothSettleSteps; ++i) {
    bullet->world.stepSimulation(kDt, 0);
    strain = std::max(strain, maxLinkStrain(*bullet->sheet));
  }
  for (auto _ : state) {
    bullet->world.stepSimulation(kDt, 0);
    state.PauseTiming();
    strain = std::max(strain, maxLinkStrain(*bullet->sheet));
    state.ResumeTiming();
  }
  state.counters["max_strain_%"] = 100 * strain;
  state.counters["links"] = double(bullet->sheet->m_links.size());
}

sim::Model flurrySheet(int n, sim::Model::Acceleration acceleration,
                       sim::Model::GlobalSolve solve = sim::Model::GlobalSolve::Direct) {
  sim::Model m = scene::clothSheet(n);
  m.implicitSolver = sim::Model::ImplicitSolver::LocalGlobal;
  m.localGlobalAcceleration = acceleration;
  m.localGlobalSolve = solve;
  return m;
}

// The sheet's particles after kErrorStep converged steps, computed once for each size.
const std::vector<Eigen::Vector3d>& convergedAtErrorStep(int n) {
  static std::map<int, std::vector<Eigen::Vector3d>> cache;
  auto [it, fresh] = cache.try_emplace(n);
  if (!fresh) return it->second;
  sim::Model m = flurrySheet(n, sim::Model::Acceleration::None);
  m.localGlobalTolerance = kConverged;
  m.localGlobalIterations = kConvergedCap;
  auto sim = sim::Simulation::create(std::move(m));
  for (int i = 0; i < kErrorStep; ++i) sim->step();
  for (std::size_t i = 0; i < sim->particleCount(); ++i) it->second.push_back(sim->position(i));
  return it->second;
}

double mmFrom(const sim::Simulation& sim, const std::vector<Eigen::Vector3d>& reference) {
  double worst = 0;
  for (std::size_t i = 0; i < reference.size(); ++i)
    worst = std::max(worst, (sim.position(i) - reference[i]).norm());
  return 1e3 * worst;
}

// bench/cloth.cpp's ClothLocalGlobal, with the acceleration of the local/global iterations.
void Flurry(benchmark::State& state, sim::Model::Acceleration acceleration,
            sim::Model::GlobalSolve solve = sim::Model::GlobalSolve::Direct) {
  const int n = int(state.range(0));
  const auto& reference = convergedAtErrorStep(n);
  auto sim = sim::Simulation::create(flurrySheet(n, acceleration, solve));
  double mm = -1;
  bench::timeClothSteps(state, *sim, [&] {
    if (sim->stepCount() == kErrorStep) mm = mmFrom(*sim, reference);
  });
  state.counters["mm_from_converged_1s"] = mm;
}

void FlurryCloth(benchmark::State& s) {
  Flurry(s, sim::Model::Acceleration::None);
}
void FlurryClothLbfgs(benchmark::State& s) {
  Flurry(s, sim::Model::Acceleration::LBFGS);
}
void FlurryClothMultigrid(benchmark::State& s) {
  Flurry(s, sim::Model::Acceleration::None, sim::Model::GlobalSolve::Multigrid);
}

BENCHMARK(BulletCloth)
    ->Arg(64)
    ->Arg(128)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(kTimedSteps)
    ->Repetitions(kRepetitions);
BENCHMARK(FlurryCloth)
    ->Arg(64)
    ->Arg(128)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(kTimedSteps)
    ->Repetitions(kRepetitions);
BENCHMARK(FlurryClothLbfgs)
    ->Arg(64)
    ->Arg(128)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(kTimedSteps)
    ->Repetitions(kRepetitions);
BENCHMARK(FlurryClothMultigrid)
    ->Arg(64)
    ->Arg(128)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(kTimedSteps)
    ->Repetitions(kRepetitions);

// "FlurryCloth/64 / BulletCloth/64 = 0.67x time per step" for each flurry run with a Bullet run
// of its size, both strains, flurry's distance from the converged path and the goal's verdict.
void printRatios(const bench::RatioReporter& reporter) {
  std::printf("\nflurry time per step / Bullet's (goal: <= 1x, issue 19):\n");
  for (const char* n : {"64", "128"}) {
    const std::string bulletName = std::string("BulletCloth/") + n;
    const auto* bullet = reporter.find(bulletName);
    if (!bullet) continue;
    for (const char* flurry : {"FlurryCloth/", "FlurryClothLbfgs/", "FlurryClothMultigrid/"}) {
      const std::string name = flurry + std::string(n);
      const auto* ours = reporter.find(name);
      if (!ours) continue;
      const double ratio = ours->realTimeNs / bullet->realTimeNs;
      const double mm = ours->counters.at("mm_from_converged_1s");
      std::printf(
          "  %s / %s = %.2fx time per step (%.3f vs %.3f ms); max strain %.2f%% vs %.1f%%; "
          "%.3g mm from converged after 1 s: goal %s\n",
          name.c_str(), bulletName.c_str(), ratio, ours->realTimeNs / 1e6, bullet->realTimeNs / 1e6,
          ours->counters.at("max_strain_%"), bullet->counters.at("max_strain_%"), mm,
          ratio <= 1 && mm >= 0 && mm <= kGoalMm ? "met" : "not met");
    }
  }
}

// Issue 19's other goal: 128 x 128 at no more than 4.5x the 64 x 64 time (4x the particles).
constexpr double kScalingGoal = 4.5;

void printScaling(const bench::RatioReporter& reporter) {
  std::printf("\n128 x 128 over 64 x 64 (4x the particles; goal for flurry: <= %.1fx):\n",
              kScalingGoal);
  for (const char* name :
       {"BulletCloth", "FlurryCloth", "FlurryClothLbfgs", "FlurryClothMultigrid"}) {
    const auto* small = reporter.find(std::string(name) + "/64");
    const auto* large = reporter.find(std::string(name) + "/128");
    if (small && large) std::printf("  %s: %.2fx\n", name, large->realTimeNs / small->realTimeNs);
  }
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  flurry::bench::RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  printRatios(reporter);
  printScaling(reporter);
  benchmark::Shutdown();
  return 0;
}
