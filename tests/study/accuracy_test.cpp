// Speed against accuracy: the odeint reference, measured orders, stability limits, method auto.
#include "study/accuracy.h"

#include <gtest/gtest.h>

#include <cmath>

#include "scene/scene_loader.h"

namespace flurry::study {
namespace {

sim::Model scene(const char* name) {
  auto r = scene::loadSceneFile(std::string(FLURRY_SOURCE_DIR) + "/scenes/" + name);
  EXPECT_TRUE(r) << r.error().text();
  return r->model;
}

std::vector<double> eighths(double T) {
  std::vector<double> t;
  for (int k = 1; k <= 8; ++k) t.push_back(T * k / 8);
  return t;
}

// Two independent error-controlled steppers at 1e-12 and 1e-13 must agree far below the
// 1e-9 the issue asks: both are ~1e-12 accurate over the spring pair's 10 s.
TEST(Reference, DormandPrinceAgreesWithFehlberg78) {
  const sim::Model m = scene("seed_spring_pair.toml");
  Trajectory a, b;
  ASSERT_TRUE(
      referenceTrajectory(m, eighths(m.duration), ReferenceStepper::DormandPrince5, 1e-12, a));
  ASSERT_TRUE(referenceTrajectory(m, eighths(m.duration), ReferenceStepper::Fehlberg78, 1e-13, b));
  ASSERT_EQ(a.times.size(), 8u);
  EXPECT_NEAR(a.times.back(), m.duration, 1e-12);
  EXPECT_LT(maxDifference(a, b), 1e-9);
}

TEST(Reference, RefusesContactConstraints) {
  sim::Model m = scene("seed_projectile.toml");
  m.colliders.push_back(sim::PlaneCollider{});
  Trajectory t;
  EXPECT_FALSE(referenceTrajectory(m, {0.5, 1.0}, ReferenceStepper::DormandPrince5, 1e-12, t));
}

// Every (method, dt) is run; the fitted slope of log error against log dt is each method's
// order within +-0.2 on the spinning spring pair (dt = T/8 ... T/2048).
TEST(Accuracy, SpringPairErrorsFallAtEachMethodsOrder) {
  const sim::Model m = scene("seed_spring_pair.toml");
  Trajectory ref;
  ASSERT_TRUE(
      referenceTrajectory(m, eighths(m.duration), ReferenceStepper::DormandPrince5, 1e-12, ref));
  const std::pair<sim::Method, double> expected[] = {
      {sim::Method::Euler, 1}, {sim::Method::SymplecticEuler, 1}, {sim::Method::Midpoint, 2},
      {sim::Method::RK4, 4},   {sim::Method::Verlet, 2},          {sim::Method::ImplicitEuler, 1}};
  for (auto [method, order] : expected) {
    std::vector<study::Run> runs;
    for (int j = 0; j < 9; ++j)
      runs.push_back(runAgainst(m, method, m.duration / 8 / std::pow(2.0, j), ref));
    ASSERT_EQ(runs.size(), 9u);
    for (std::size_t j = 1; j < runs.size(); ++j) EXPECT_GT(runs[j].steps, runs[j - 1].steps);
    auto fitted = fittedOrder(runs, sceneSize(m));
    ASSERT_TRUE(fitted) << sim::methodName(method);
    EXPECT_NEAR(fitted->order, order, 0.2) << sim::methodName(method);
    EXPECT_GE(fitted->points, 3) << sim::methodName(method);
  }
}

// Synthetic runs: error = dt^2 below dt = 0.1, saturating at 0.02 above it (a damped motion's
// error stops growing with dt), and a rounding floor of 2e-11 at the smallest dts. The fit takes
// the straight part nearest the smallest dt, and says which runs: fitted over every usable run,
// the slope was 1.2; the longest straight window is the saturated one (slope ~0.1).
constexpr double kSyntheticOrderTolerance = 1e-9;

TEST(Accuracy, TheOrderIsFittedOverTheAsymptoticRunsOnly) {
  std::vector<study::Run> runs;
  for (double dt : {1e-6, 3e-6, 1e-5, 1e-4, 1e-3, 1e-2, 0.1, 0.3, 1.0, 3.0, 10.0, 30.0, 100.0}) {
    study::Run r{sim::Method::Midpoint, dt};
    r.errorFinal = dt < 1e-5   ? 2e-11 * (1 + dt)
                   : dt <= 0.1 ? dt * dt
                               : 0.01 * std::pow(dt / 0.1, 0.1);
    runs.push_back(r);
  }
  auto fit = fittedOrder(runs, 1.0);
  ASSERT_TRUE(fit);
  EXPECT_NEAR(fit->order, 2.0, kSyntheticOrderTolerance);
  EXPECT_EQ(fit->points, 5);  // 1e-5 ... 0.1
  EXPECT_DOUBLE_EQ(fit->dtMin, 1e-5);
  EXPECT_DOUBLE_EQ(fit->dtMax, 0.1);
  runs.resize(2);  // only the floor: two points make a line, however flat
  fit = fittedOrder(runs, 1.0);
  ASSERT_TRUE(fit);
  EXPECT_EQ(fit->points, 2);
  runs.resize(1);
  EXPECT_FALSE(fittedOrder(runs, 1.0));
}

// Each point's wall time is the median of repetitions adding up to the minimum time; the
// repetitions change no error (the runs are deterministic).
TEST(Accuracy, AShortRunIsRepeatedToTheMinimumTime) {
  const sim::Model m = scene("seed_spring_pair.toml");
  Trajectory ref;
  ASSERT_TRUE(
      referenceTrajectory(m, eighths(m.duration), ReferenceStepper::DormandPrince5, 1e-12, ref));
  const study::Run once = runAgainst(m, sim::Method::RK4, m.duration / 8, ref);
  const study::Run repeated = runAgainst(m, sim::Method::RK4, m.duration / 8, ref, 0.05);
  EXPECT_EQ(once.repetitions, 1);
  EXPECT_GT(repeated.repetitions, 1);  // 80 steps of 2 particles: microseconds a run
  EXPECT_EQ(repeated.errorFinal, once.errorFinal);
  EXPECT_EQ(repeated.work, once.work);
  EXPECT_LT(repeated.wallSeconds, 0.05);  // a run's time, not the repetitions' sum
}

// The command's criterion (energy window means, 1000 steps at least) against theory, 1%.
TEST(Stability, OscillatorLimitsMatchTheoryWithinOnePercent) {
  const sim::Model m = scene("oscillator.toml");
  const double omega = maxAngularFrequency(m);
  EXPECT_NEAR(omega, 1.0, 1e-9);
  for (sim::Method method : {sim::Method::SymplecticEuler, sim::Method::Verlet, sim::Method::RK4}) {
    auto dt = maxStableDt(m, method, 0.5, 1e4, 0.001, 1000);
    ASSERT_TRUE(dt) << sim::methodName(method);
    EXPECT_NEAR(*dt * omega, *theoreticalLimit(method), 0.01 * *theoreticalLimit(method))
        << sim::methodName(method);
  }
  EXPECT_FALSE(maxStableDt(m, sim::Method::ImplicitEuler, 0.5, 1e4, 0.001, 1000));  // unbounded
}

// The spring pair's stiffest mode: relative motion with reduced mass 1/2, w = sqrt(2k/m) = sqrt 2
// (the spin changes the state, not the linearised stiffness along the spring).
TEST(Stability, AngularFrequencyOfTheSpringPair) {
  sim::Model m = scene("seed_spring_pair.toml");
  m.velocities = {sim::Vec3::Zero(), sim::Vec3::Zero()};
  EXPECT_NEAR(maxAngularFrequency(m), std::sqrt(2.0), 1e-9);
}

// A loose tolerance gets a cheaper choice than a tight one, and each choice, run over the whole
// duration, meets its tolerance against the reference.
TEST(AutoMethod, LooseToleranceIsCheaperAndBothMeetTheirTolerance) {
  sim::Model m = scene("seed_spring_pair.toml");
  m.autoMethod = true;
  Trajectory ref;
  ASSERT_TRUE(
      referenceTrajectory(m, eighths(m.duration), ReferenceStepper::DormandPrince5, 1e-12, ref));
  Choice loose, tight;
  m.tolerance = 1e-2;
  ASSERT_TRUE(chooseMethod(m, loose));
  m.tolerance = 1e-8;
  ASSERT_TRUE(chooseMethod(m, tight));
  EXPECT_LT(loose.work, tight.work) << loose.reason << "\n" << tight.reason;
  for (auto [choice, tolerance] : {std::pair{loose, 1e-2}, std::pair{tight, 1e-8}}) {
    study::Run r = runAgainst(m, choice.method, choice.dt, ref);
    EXPECT_FALSE(r.blewUp);
    EXPECT_LE(std::max(r.errorFinal, r.errorL2), tolerance) << choice.reason;
  }
}

}  // namespace
}  // namespace flurry::study
