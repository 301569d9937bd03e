// The record a `flurry render --frame-range A:B --frames DIR` leaves after its last frame,
// DIR/chunk_A_B.json (docs/commands.md): which scene and seed, and for each frame its PNG's
// name, the hash of the file's bytes and the hash of the simulation's state it shows. A retried
// chunk whose record matches and whose files all hash as recorded is skipped without simulating.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "base/error.h"

namespace flurry::bake {

// 1: the first format.
inline constexpr int kChunkRecordVersion = 1;

struct ChunkFrame {
  std::int64_t index = 0;
  std::string file;  // beside the record
  std::uint64_t hash = 0, stateHash = 0;
};

struct ChunkRecord {
  std::string scene;
  std::uint64_t sceneHash = 0, seed = 0;
  std::int64_t first = 0, last = 0;  // frames [first, last)
  int width = 0, height = 0;
  // The clip the frames are of: frame k at start + k / fps s, of `duration` s, simulated so.
  std::string method;
  double dt = 0, fps = 0, start = 0, duration = 0;
  std::vector<ChunkFrame> frames;
};

// "DIR/frame_00042.png"
std::string framePath(const std::string& dir, std::int64_t frame);

// "DIR/chunk_A_B.json"
std::string chunkRecordPath(const std::string& dir, std::int64_t first, std::int64_t last);

std::string encodeChunkRecord(const ChunkRecord& record);
// BadInput located at the file, naming the field.
Result<ChunkRecord> readChunkRecord(const std::string& path);

// FNV-1a 64 of the file's bytes.
Result<std::uint64_t> fileHash(const std::string& path);

// Why the chunk `want` (its scene hash, seed, range, size and clip) must be rendered again into
// `dir`: no record, another scene, seed, size or clip, or a frame missing or not as recorded.
// Empty when every frame is there with its recorded hash.
std::string whyRenderAgain(const ChunkRecord& want, const std::string& dir);

// Writes the record of the chunk `want` just rendered into `dir`: each frame's frame_%05d.png
// hashed, with the state hash of its frame (stateHashes[k] for frame want.first + k).
Status writeChunkRecord(ChunkRecord want, const std::string& dir,
                        const std::vector<std::uint64_t>& stateHashes);

}  // namespace flurry::bake
