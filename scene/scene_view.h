// Internal to the scene loader: reads the [render] table into a render::View and the model's look.
#pragma once

#include "scene/scene_reader.h"
#include "render/view.h"

namespace flurry::scene::detail {

render::View readView(Reader& top, sim::Model& model);

}  // namespace flurry::scene::detail
