// Option checks that reject NaN and infinity and say what is wanted in words ("--fps: 0 is not
// a positive number"), where CLI11's own print their bounds to 309 digits and let NaN through.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <optional>
#include <string>

#include "base/error.h"

namespace flurry::cli {

// A finite number > 0.
const CLI::Validator& positiveNumber();
// A finite number >= 0.
const CLI::Validator& nonNegativeNumber();
// A finite number in [lo, hi].
CLI::Validator numberIn(double lo, double hi);
// A size in bytes: "512M", "4G" (powers of 1024), or a plain number of bytes.
const CLI::Validator& byteSize();
// A file name ending in `extension` (".csv"): what the option writes is that format.
CLI::Validator fileNameEnding(std::string extension, std::string format);

// An output path that may be written: absent, or a regular file (io::checkOutputTarget). A
// device, FIFO, folder or symbolic link there is refused before any work is done.
const CLI::Validator& replaceableOutput();

// The checks of a clip's spans, one copy for `render`, `bake` (and its manifest), `regress` and
// `bench accuracy`: BadInput with the figures and no location (the caller adds the file or the
// option). Computed in double, so any finite span and dt > 0 are safe to ask about.

// The most frames one clip has: 10^7 is 93 hours at 30 frames/s.
inline constexpr double kMaxFrames = 1e7;

// The prewarm and the duration each within sim::kMaxSteps steps of dt, and duration x fps
// within kMaxFrames: "duration x fps = ... frames, more than one clip has (1e7)".
Status checkClipLength(double duration, double fps, double prewarm, double dt);

// A run of `t` s at dt takes at least one step and at most sim::kMaxSteps: "--until / dt = 1 s /
// 10 s = 0.1 steps, less than one step; ..." (`what` names the span).
Status checkStepSpan(const std::string& what, double t, double dt);

// The frame shown `t` >= 0 s into a clip of `frames` frames at `fps` (render::frameAtTime:
// round(t x fps)), or none when that is past the clip's last frame; t x fps is compared in
// double first, so t = 1e300 is past the clip, not a wrapped index.
std::optional<std::int64_t> frameInClip(double t, double fps, std::int64_t frames);

}  // namespace flurry::cli
