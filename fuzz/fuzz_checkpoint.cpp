// The checkpoint reader (sim::readCheckpointInfo, then sim::loadCheckpoint into a Simulation of
// fuzz/checkpoint_scene.toml, then a few steps of what it loaded) on arbitrary bytes. Any bytes
// give a checkpoint that steps like a run, or an error; never a crash or a sanitizer report.
//
// A checkpoint carries two hashes no mutation keeps: the checksum of its bytes and the hash of
// the state it holds. Both are integrity checks (tests/cli check them); so that the fuzzer gets
// past them into the state's own fields, the harness rewrites the checksum, and when the state
// is refused only for its hash, writes the hash it was told into the header and loads again.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "base/fnv.h"
#include "scene/scene_loader.h"
#include "sim/checkpoint.h"
#include "sim/draw_list.h"
#include "sim/simulation.h"

namespace {

constexpr std::size_t kStateHashAt = 36, kHeaderBytes = 52, kChecksumBytes = 8;

const flurry::sim::Model& model() {
  static const flurry::sim::Model m = [] {
    auto scene = flurry::scene::loadSceneFile(FLURRY_FUZZ_SCENE);
    if (!scene) {
      std::fprintf(stderr, "fuzz_checkpoint: %s\n", scene.error().text().c_str());
      std::abort();
    }
    return scene->model;
  }();
  return m;
}

void writeChecksum(std::vector<unsigned char>& bytes) {
  const std::size_t end = bytes.size() - kChecksumBytes;
  const std::uint64_t sum = flurry::fnv1a(bytes.data(), end);
  std::memcpy(bytes.data() + end, &sum, sizeof sum);
}

// "... its state hashes to 0123456789abcdef, not ...": the hash the state has.
bool toldStateHash(const std::string& message, std::uint64_t& hash) {
  const std::string mark = "its state hashes to ";
  const std::size_t at = message.find(mark);
  return at != std::string::npos &&
         std::sscanf(message.c_str() + at + mark.size(), "%16llx",
                     reinterpret_cast<unsigned long long*>(&hash)) == 1;
}

// A loaded state must step, draw and hash like any run's (a blow-up is a result, not a bug).
void stepOn(flurry::sim::Simulation& s) {
  for (int k = 0; k < 6; ++k) s.step();
  flurry::sim::DrawList points;
  s.appendPoints(points);
  s.appendTrails(points);
  (void)s.stateHash(), (void)s.findBlowUp(), (void)s.energy(), (void)s.aliveCount();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<unsigned char> bytes(data, data + size);
  (void)flurry::sim::readCheckpointInfo(bytes);  // the header as given
  if (bytes.size() < kHeaderBytes + kChecksumBytes) return 0;
  writeChecksum(bytes);
  for (int attempt = 0; attempt < 2; ++attempt) {
    auto s = flurry::sim::Simulation::create(model());
    auto loaded = flurry::sim::loadCheckpoint(bytes, *s);
    if (loaded) {
      stepOn(*s);
      return 0;
    }
    if (loaded.error().message.empty()) std::abort();  // an error must say what is wrong
    std::uint64_t hash = 0;
    if (!toldStateHash(loaded.error().message, hash)) return 0;
    std::memcpy(bytes.data() + kStateHashAt, &hash, sizeof hash);
    writeChecksum(bytes);
  }
  return 0;
}
