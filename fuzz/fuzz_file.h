// For the readers that take a path (a bake's manifest, a chunk's record): the input written to a
// file of this process's own scratch folder, read back by the reader as a file it was given.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace flurry::fuzz {

// The folder, made once per process (removed by nobody: /tmp is scratch).
inline const std::filesystem::path& scratchFolder() {
  static const std::filesystem::path dir = [] {
    const auto d = std::filesystem::temp_directory_path() /
                   ("flurry-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

inline std::string writeInput(const std::uint8_t* data, std::size_t size, const char* name) {
  const std::string path = (scratchFolder() / name).string();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f || std::fwrite(data, 1, size, f) != size || std::fclose(f) != 0) std::abort();
  return path;
}

}  // namespace flurry::fuzz
