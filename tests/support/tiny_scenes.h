// Small scenes written by the tests that need a clip of their own.
#pragma once

namespace flurry::test {

// No [render.camera], so the camera is fitted to the whole clip: a spring pair and a fountain
// of emitted particles, 12 frames (1.2 s at 10 frames/s) after a 0.25 s prewarm, 96x64.
inline constexpr const char* kFramedFountain = R"(dimension = 3
duration = 1.2
dt = 0.01
prewarm = 0.25
seed = 11
[[particle]]
position = [0, 1, 0]
[[particle]]
position = [0.5, 1, 0]
velocity = [0, 1, 0]
[[spring]]
a = 0
b = 1
stiffness = 20
rest = 0.5
[[emitter]]
rate = 40
lifetime = 0.8
box_min = [-0.1, 0, -0.1]
box_max = [0.1, 0.1, 0.1]
velocity = [0, 4, 0]
velocity_jitter = 1.5
[[force]]
type = "gravity"
[render]
width = 96
height = 64
fps = 10
[render.points]
size = 0.08
color = [1, 0.8, 0.4, 0.9]
)";

// A stiff spring (w = 100 rad/s) with explicit Euler at dt = 0.1: energy x1e2 a step, so it
// blows up within a few steps.
inline constexpr const char* kBlowUp = R"(dimension = 2
duration = 100
dt = 0.1
method = "euler"
pinned = [0]
[[particle]]
position = [0, 0]
[[particle]]
position = [1, 0]
[[spring]]
a = 0
b = 1
stiffness = 10000
rest = 0.5
)";

}  // namespace flurry::test
