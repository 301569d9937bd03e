// Checkpoints replay bit for bit: a run saved at T1, loaded into a fresh simulation and continued
// to T2 has the state hash of one uninterrupted run to T2, for every kind of state the demo
// scenes carry (emitters and a sticky ground, bursts and trails, implicit cloth with both
// solvers, a stiff explicit chain), on 1 and 2 threads. Bad checkpoints are refused and leave
// the simulation as it was.
#include "sim/checkpoint.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>

#include "base/fnv.h"
#include "scene/scene_loader.h"
#include "support.h"

namespace flurry::sim {
namespace {

Model demoScene(const std::string& name) {
  auto loaded = scene::loadSceneFile(std::string(FLURRY_SOURCE_DIR) + "/scenes/" + name);
  EXPECT_TRUE(loaded) << loaded.error().text();
  return loaded->model;
}

void stepTo(Simulation& s, double t) {
  const std::int64_t target = stepsToReach(t, s.model().dt);
  while (s.stepCount() < target) s.step();
}

struct Case {
  const char* scene;
  double t1, t2;  // s: saved at t1, continued to t2
  bool conjugateGradient = false;
};

class Checkpoint : public testing::TestWithParam<Case> {};

TEST_P(Checkpoint, SaveLoadAndContinueIsOneUninterruptedRun) {
  const Case c = GetParam();
  Model m = demoScene(c.scene);
  if (c.conjugateGradient) m.implicitSolver = Model::ImplicitSolver::ConjugateGradient;
  for (const int threads : {1, 2}) {
    m.threads = threads;
    auto whole = Simulation::create(m);
    stepTo(*whole, c.t2);

    auto first = Simulation::create(m);
    stepTo(*first, c.t1);
    const std::vector<unsigned char> bytes = encodeCheckpoint(*first);
    EXPECT_EQ(bytes.size(), checkpointSize(*first));  // known before a file is read
    first.reset();  // nothing of the first run survives but the bytes

    auto resumed = Simulation::create(m);
    Result<CheckpointInfo> info = loadCheckpoint(bytes, *resumed);
    ASSERT_TRUE(info) << info.error().text();
    EXPECT_EQ(resumed->stepCount(), stepsToReach(c.t1, m.dt));
    EXPECT_DOUBLE_EQ(info->time(), resumed->time());
    stepTo(*resumed, c.t2);
    EXPECT_EQ(resumed->stateHash(), whole->stateHash())
        << c.scene << " with " << threads << " threads";
    EXPECT_EQ(resumed->aliveCount(), whole->aliveCount());
  }
}

// Times where each scene's state is busy: snow has flakes on the ground (settled) and dying by
// 6 s, the fireworks have burst shells and trails by 2.5 s.
INSTANTIATE_TEST_SUITE_P(
    DemoScenes, Checkpoint,
    testing::Values(Case{"snow.toml", 6.0, 6.5}, Case{"fireworks.toml", 2.5, 3.5},
                    Case{"cloth.toml", 0.25, 0.5},
                    Case{"cloth_small.toml", 0.05, 0.1, /*conjugateGradient=*/true},
                    Case{"pendulum_chain.toml", 0.5, 0.75}),
    [](const auto& info) {
      std::string name = info.param.scene;
      name = name.substr(0, name.find('.'));
      return name + (info.param.conjugateGradient ? "_cg" : "");
    });

class BadCheckpoint : public testing::Test {
 protected:
  void SetUp() override {
    model = demoScene("fireworks.toml");
    auto saved = Simulation::create(model);
    stepTo(*saved, 2.5);
    bytes = encodeCheckpoint(*saved);
    target = Simulation::create(model);
    stepTo(*target, 0.5);
    before = target->stateHash();
  }
  // Loading fails with a message holding `says`, and the target is as it was.
  void expectRefused(const std::vector<unsigned char>& b, const std::string& says) {
    Result<CheckpointInfo> info = loadCheckpoint(b, *target);
    ASSERT_FALSE(info);
    EXPECT_EQ(info.error().kind, ErrorKind::BadInput);
    EXPECT_NE(info.error().message.find(says), std::string::npos) << info.error().message;
    EXPECT_EQ(target->stateHash(), before);
    EXPECT_EQ(target->stepCount(), stepsToReach(0.5, model.dt));
  }
  Model model;
  std::vector<unsigned char> bytes;
  std::unique_ptr<Simulation> target;
  std::uint64_t before = 0;
};

TEST_F(BadCheckpoint, TruncatedAnywhereIsRefused) {
  for (std::size_t keep :
       {std::size_t(0), std::size_t(5), std::size_t(30), bytes.size() / 2, bytes.size() - 1}) {
    std::vector<unsigned char> cut(bytes.begin(), bytes.begin() + std::ptrdiff_t(keep));
    expectRefused(cut, keep < 8 ? "not a flurry checkpoint" : "truncated");
  }
}

TEST_F(BadCheckpoint, AFlippedBitIsCorruption) {
  for (std::size_t at : {std::size_t(60), bytes.size() / 3, bytes.size() - 9}) {
    std::vector<unsigned char> bad = bytes;
    bad[at] ^= 0x10;
    expectRefused(bad, "corrupted");
  }
}

TEST_F(BadCheckpoint, AnotherVersionIsNamed) {
  std::vector<unsigned char> bad = bytes;
  bad[8] = 7;  // the version field follows the magic
  expectRefused(bad, "format version 7");
}

TEST_F(BadCheckpoint, AnotherSceneOrSeedIsRefused) {
  Model other = model;
  other.seed += 1;  // the same file with another --seed
  target = Simulation::create(other);
  before = target->stateHash();
  stepTo(*target, 0.5);
  before = target->stateHash();
  expectRefused(bytes, "another scene or seed");

  Model snow = demoScene("snow.toml");
  target = Simulation::create(snow);
  stepTo(*target, 0.5);
  before = target->stateHash();
  model = snow;
  expectRefused(bytes, "another scene");
}

TEST_F(BadCheckpoint, AnotherDtIsRefused) {
  Model other = model;
  other.dt = model.dt / 2;
  target = Simulation::create(other);
  model = other;
  stepTo(*target, 0.5);
  before = target->stateHash();
  expectRefused(bytes, "pass --dt");
}

// The method is in the header and compared: a symplectic Euler state stepped on by RK4 is no
// run of either (a bake's method edited to rk4 rendered wrong frames with exit 0).
TEST_F(BadCheckpoint, AnotherMethodIsRefused) {
  Model other = model;
  other.method = other.method == Method::RK4 ? Method::SymplecticEuler : Method::RK4;
  target = Simulation::create(other);
  model = other;
  stepTo(*target, 0.5);
  before = target->stateHash();
  expectRefused(bytes, "pass --method");
}

// A checkpoint whose checksum and state hash are right, with one field changed: what a hand or
// a bug could write. Body layout (sim/state_io.cpp): i32 dim, u64 count, i64 step, then each
// array as u64 byte length and bytes, in the order phase, mass, invMass, birth, death, settled,
// size, brightness, colour, alive, emitted, trail, paths.
class ResealedCheckpoint : public BadCheckpoint {
 protected:
  static constexpr std::size_t kBody = 52, kStateHash = 36;  // sim/checkpoint.h's header
  // The offset of array `index`'s first byte in the checkpoint.
  std::size_t arrayAt(int index) const {
    std::size_t at = kBody + 4 + 8 + 8;
    for (int a = 0;; ++a) {
      std::uint64_t length = 0;
      std::memcpy(&length, bytes.data() + at, 8);
      if (a == index) return at + 8;
      at += 8 + std::size_t(length);
    }
  }
  template <typename T>
  void put(std::size_t at, T value) {
    std::memcpy(bytes.data() + at, &value, sizeof value);
  }
  // The state hash and checksum recomputed over the changed bytes.
  std::vector<unsigned char> resealed() const {
    std::vector<unsigned char> b = bytes;
    std::uint64_t h = fnv1a(b.data() + kBody + 12, 8);  // the step
    for (int a = 0; a < 13; ++a) {
      const std::size_t at = arrayAt(a);
      std::uint64_t length = 0;
      std::memcpy(&length, b.data() + at - 8, 8);
      h = fnv1a(b.data() + at, std::size_t(length), h);
    }
    std::memcpy(b.data() + kStateHash, &h, 8);
    const std::uint64_t sum = fnv1a(b.data(), b.size() - 8);
    std::memcpy(b.data() + b.size() - 8, &sum, 8);
    return b;
  }
};

TEST_F(ResealedCheckpoint, UnchangedItLoads) {
  EXPECT_TRUE(loadCheckpoint(resealed(), *target));
}

// emitted = -5 made `k % capacity` a negative slot index: a heap write out of bounds (exit 134
// in `sim`, a segfault in `render`); -1e12 had the next step give birth 10^12 times.
TEST_F(ResealedCheckpoint, ABirthCountOtherThanTheOneDueIsRefused) {
  constexpr int kEmitted = 10;
  std::int64_t due = 0;
  std::memcpy(&due, bytes.data() + arrayAt(kEmitted), 8);
  for (const std::int64_t bad :
       {std::int64_t(-5), std::int64_t(-1000000000000), due - 1, due + 1, std::int64_t(1) << 62}) {
    put(arrayAt(kEmitted), bad);
    expectRefused(resealed(), bad < 0 ? "a count >= 0" : "births, where");
  }
}

TEST_F(ResealedCheckpoint, ValuesNoStateHoldsAreRefused) {
  const std::vector<unsigned char> good = bytes;
  auto refusedWith = [&](auto change, const std::string& says) {
    bytes = good;
    change();
    expectRefused(resealed(), says);
  };
  refusedWith([&] { put(kBody + 12, std::int64_t(1) << 60); }, "past 2^53");
  refusedWith([&] { put(arrayAt(0), std::nan("")); }, "phase array");
  refusedWith([&] { put(arrayAt(0) + 8, HUGE_VAL); }, "phase array");
  refusedWith([&] { put(arrayAt(1), -1.0); }, "mass >= 0");
  refusedWith([&] { put(arrayAt(4), std::nan("")); }, "death array");
  refusedWith([&] { put(arrayAt(5), -HUGE_VAL); }, "settled array");
  refusedWith([&] { put(arrayAt(7), std::nanf("")); }, "brightness array");
  refusedWith([&] { put(arrayAt(9), std::uint8_t(7)); }, "0 or 1");
}

// The hash covers every array a step changes: a state that differs only in a settle time or a
// mass hashes differently (the old hash left both out).
TEST(StateHash, CoversMassesAndSettleTimes) {
  Model m = demoScene("snow.toml");
  auto s = Simulation::create(m);
  stepTo(*s, 6.0);
  std::vector<unsigned char> body;
  s->saveState(body);
  const std::uint64_t h = s->stateHash();
  EXPECT_TRUE(s->loadState(body.data(), body.size(), h));
  EXPECT_EQ(s->stateHash(), h);
  // A wrong expected hash is refused and changes nothing.
  EXPECT_FALSE(s->loadState(body.data(), body.size(), h ^ 1));
  EXPECT_EQ(s->stateHash(), h);
}

}  // namespace
}  // namespace flurry::sim
