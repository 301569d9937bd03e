// Internal to the scene loader: reads the [render] table into a render::View and the model's look.
#pragma once

#include "render/view.h"
#include "scene/toml_reader.h"

namespace flurry::scene::detail {

render::View readView(TableReader& top, sim::Model& model);

}  // namespace flurry::scene::detail
