// Internal to the scene loader: reads the [[trail]] tables, the particles whose paths are drawn.
#pragma once

#include "scene/toml_reader.h"

namespace flurry::scene::detail {

// After the particles are read: the trails name them by index.
void readTrails(TableReader& top, sim::Model& m);

}  // namespace flurry::scene::detail
