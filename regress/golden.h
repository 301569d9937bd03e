// Goldens: a PNG and a sidecar JSON beside it, which records what the image was made from (the
// state hash at that frame, the flurry version, the GL renderer and version, the size and the
// thresholds), so that a failing frame can tell a change of the physics from one of the drawing.
// Platform variants: name.<renderer slug>.png is preferred to name.png when this machine's GL
// renderer has that slug (OpenImageIO's ref/name-*.ext, Blender's per-device folders).
#pragma once

#include <cstdint>
#include <string>

#include "base/error.h"
#include "regress/suite.h"
#include "media/image.h"

namespace flurry::regress {

struct Sidecar {
  std::uint64_t stateHash = 0;
  std::string flurryVersion, glRenderer, glVersion;
  int width = 0, height = 0;
  std::int64_t frame = 0;
  double time = 0;  // s into the clip
  Thresholds thresholds;
};

std::string toJson(const Sidecar& s);
// BadInput naming `name` when the text is not a sidecar.
Result<Sidecar> parseSidecar(const std::string& text, const std::string& name);

// "llvmpipe (LLVM 15.0.6, 256 bits)" -> "llvmpipe-llvm-15.0.6-256-bits": lower case, every run
// of characters other than letters, digits and '.' one '-'.
std::string rendererSlug(const std::string& renderer);

// Where the golden of `name` is: the variant for `slug` if its PNG exists, else name.png. A
// golden `exists` when its PNG and its sidecar both do: a PNG alone (a golden of the GoogleTest
// golden test) is missing, and --update=missing writes the pair.
struct GoldenPaths {
  std::string png, sidecar;
  bool variant = false, exists = false;
};
GoldenPaths findGolden(const std::string& folder, const std::string& name, const std::string& slug);

struct Golden {
  media::Image image;
  Sidecar sidecar;
};
// Unreadable naming the file when the PNG or its sidecar cannot be read or decoded.
Result<Golden> readGolden(const GoldenPaths& paths);
// The PNG and the sidecar, each to a temporary name, renamed only when both are complete: an
// error leaves the old pair (or none) in place.
Status writeGolden(const media::Image& image, const Sidecar& sidecar, const GoldenPaths& paths);

}  // namespace flurry::regress
