// The cloth benchmarks' sheet (bench/cloth.cpp, `flurry bench cloth`): scenes/cloth.toml's
// springs (structural 2000, shear 500, bend 50 N/m, damping 0.02 N s/m) on n x n particles over
// 2 m x 2 m, 4.1 kg in all, pinned along the top, gravity and a little drag, implicit Euler at
// dt = 1/60 s with the CG solver.
#pragma once

#include "sim/model.h"

namespace flurry::scene {

sim::Model clothSheet(int n);

}  // namespace flurry::scene
