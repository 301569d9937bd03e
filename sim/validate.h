// What every Model must hold before a Simulation is made of it, however it was built: by the
// scene loader (which checks each key and says where), from a checkpoint's scene, by a test or a
// benchmark. The loader's checks are the users' messages; these are the invariants the step
// relies on (an index inside the particles, a finite dt), stated once. Box2D asserts its body
// definitions the same way (b2CreateBody): a model that breaks one is a bug in whatever made it.
#pragma once

#include "base/error.h"
#include "sim/model.h"

namespace flurry::sim {

// BadInput naming the first invariant the model breaks ("spring 3 joins particle 12 of 10").
Status validate(const Model& model);

}  // namespace flurry::sim
