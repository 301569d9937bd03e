// Internal to the scene loader: reads the [[emitter]] tables, resolves their bursts and sizes the
// pools they fill.
#pragma once

#include "scene/toml_reader.h"

namespace flurry::scene::detail {

void readEmitters(TableReader& top, sim::Model& m);

}  // namespace flurry::scene::detail
