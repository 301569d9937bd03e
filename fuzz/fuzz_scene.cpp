// The scene loader on arbitrary text. The contract under test: any text gives a scene or an
// error that names the scene (file:line:col where a key is at fault); never a crash, a hang, an
// uncaught exception or a sanitizer report.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "scene/scene_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const flurry::scene::LoadResult scene = flurry::scene::loadSceneString(text, "fuzz.toml");
  if (scene) return 0;
  // An error that does not say where it comes from is a finding too: abort so libFuzzer keeps
  // the input.
  const std::string message = scene.error().text();
  if (message.rfind("fuzz.toml", 0) != 0 || message.size() <= 10) {
    std::fprintf(stderr, "fuzz_scene: error without the scene's name: '%s'\n", message.c_str());
    std::abort();
  }
  return 0;
}
