// Checkpoint files for the commands: read (and refuse, naming the file) or write atomically.
#pragma once

#include <string>

#include "base/error.h"
#include "io/output_file.h"
#include "sim/checkpoint.h"

namespace flurry::bake {

// Loads the checkpoint at `path` into the simulation; an error is located at the file. The file
// is checked before it is read whole: a regular file (not a FIFO or /dev/zero), a checkpoint
// (its magic number), and no longer than a checkpoint of this scene (its arrays' lengths follow
// from the model), so a large file that is no checkpoint costs a stat and 8 bytes. One that is
// shorter is read, and loadCheckpoint says what is wrong with it (another scene, truncated).
inline Result<sim::CheckpointInfo> loadCheckpointFile(const std::string& path,
                                                      sim::Simulation& simulation) {
  Result<std::vector<unsigned char>> head = io::readFile(path, 8, "checkpoint", true);
  if (!head) return head.error();
  if (!sim::hasCheckpointMagic(*head))
    return badInput("not a flurry checkpoint (no FLURRYCK magic number at its start)",
                    SourceLocation{path});
  const std::size_t expected = sim::checkpointSize(simulation);
  Result<std::uintmax_t> size = io::inputFileSize(path, "checkpoint");
  if (!size) return size.error();
  if (*size > expected)
    return badInput(std::to_string(*size) + " bytes, where a checkpoint of this scene holds " +
                        std::to_string(expected) + ": a checkpoint of another scene, or padded",
                    SourceLocation{path});
  Result<std::vector<unsigned char>> bytes = io::readFile(path, expected, "checkpoint");
  if (!bytes) return bytes.error();
  Result<sim::CheckpointInfo> info = sim::loadCheckpoint(*bytes, simulation);
  if (!info) return badInput(info.error().message, SourceLocation{path});
  return info;
}

inline Status saveCheckpointFile(const std::string& path, const sim::Simulation& simulation) {
  return io::writeFileAtomically(path, sim::encodeCheckpoint(simulation));
}

}  // namespace flurry::bake
