// Checkpoint files for the commands: read (and refuse, naming the file) or write atomically.
#pragma once

#include <string>

#include "base/error.h"
#include "io/output_file.h"
#include "sim/checkpoint.h"

namespace flurry::cli {

// Loads the checkpoint at `path` into the simulation; an error is located at the file.
inline Result<sim::CheckpointInfo> loadCheckpointFile(const std::string& path,
                                                      sim::Simulation& simulation) {
  Result<std::vector<unsigned char>> bytes = io::readFile(path);
  if (!bytes) return bytes.error();
  Result<sim::CheckpointInfo> info = sim::loadCheckpoint(*bytes, simulation);
  if (!info) return badInput(info.error().message, SourceLocation{path});
  return info;
}

inline Status saveCheckpointFile(const std::string& path, const sim::Simulation& simulation) {
  return io::writeFileAtomically(path, sim::encodeCheckpoint(simulation));
}

}  // namespace flurry::cli
