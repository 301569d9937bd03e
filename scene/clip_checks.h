// The checks of a clip's spans, one copy for `render`, `bake` (and its manifest), `regress` and
// `bench accuracy`: BadInput with the figures and no location (the caller adds the file or the
// option). Computed in double, so any finite span and dt > 0 are safe to ask about.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "base/error.h"

namespace flurry::scene {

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

}  // namespace flurry::scene
