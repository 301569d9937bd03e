// The bake manifest reader (bake::readManifest: flurry's JSON reader and every field check) on
// arbitrary bytes as DIR/manifest.json: a manifest or an error naming the file, never a crash,
// an uncaught exception or a sanitizer report.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "bake/manifest.h"
#include "fuzz_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = flurry::fuzz::writeInput(data, size, "manifest.json");
  auto manifest = flurry::bake::readManifest(flurry::fuzz::scratchFolder().string());
  if (manifest) return 0;
  const std::string message = manifest.error().text();
  if (message.find(path) == std::string::npos) {
    std::fprintf(stderr, "fuzz_manifest: error without the file's name: '%s'\n", message.c_str());
    std::abort();
  }
  return 0;
}
