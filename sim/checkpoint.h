// Checkpoints: a simulation's whole state in a versioned binary format, so that a run can stop
// at T1 and go on later to T2 with the bits of one uninterrupted run. Bytes only; writing them
// to a file (atomically) is io/'s job.
//
// Layout, native byte order (little-endian on every machine flurry builds for):
//   "FLURRYCK"            8 bytes, the magic number
//   u32 format version    kCheckpointVersion
//   u32 precision         0 double, 1 float
//   u64 scene hash        checkpointSceneHash(model): the scene file's bytes and the seed
//   u32 method            sim::Method of the run that saved it
//   f64 dt                s
//   u64 state hash        sim::stateHash of the state below
//   u64 body bytes        then the body: sim::writeState's bytes
//   u64 checksum          FNV-1a of every byte before it
#pragma once

#include <cstdint>
#include <vector>

#include "base/error.h"
#include "sim/simulation.h"

namespace flurry::sim {

// 2: the state gained its `paths` array ([[trail]] samples); a version 1 body lacks its length.
inline constexpr std::uint32_t kCheckpointVersion = 2;

// What identifies the scene a checkpoint belongs to: the file's bytes (Model::sourceHash) and
// the seed (which --seed may replace). The method, dt and thread count are not in it.
std::uint64_t checkpointSceneHash(const Model& model);

std::vector<unsigned char> encodeCheckpoint(const Simulation& simulation);
// The length of encodeCheckpoint(simulation), without encoding it: every checkpoint of this
// model has it.
std::size_t checkpointSize(const Simulation& simulation);
// Whether the bytes begin with the checkpoint's magic number ("FLURRYCK").
bool hasCheckpointMagic(const std::vector<unsigned char>& bytes);

// What a checkpoint's header says, read without loading it.
struct CheckpointInfo {
  std::uint32_t version = 0;
  Precision precision = Precision::Double;
  std::uint64_t sceneHash = 0, stateHash = 0;
  Method method = Method::SymplecticEuler;
  double dt = 0;
  std::int64_t step = 0;
  double time() const { return double(step) * dt; }
};

// Checks the bytes (magic, version, length, checksum) and reads the header.
Result<CheckpointInfo> readCheckpointInfo(const std::vector<unsigned char>& bytes);

// Replaces the simulation's state with the checkpoint's, after checking that it is one of this
// scene (scene hash, precision, shape), saved at this dt and method, and that its state hashes to
// the recorded hash. On any error (BadInput, saying which) the simulation is unchanged.
Result<CheckpointInfo> loadCheckpoint(const std::vector<unsigned char>& bytes,
                                      Simulation& simulation);

}  // namespace flurry::sim
