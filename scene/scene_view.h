// Internal to the scene loader: reads the [render] table into a render::View and the model's look.
#pragma once

#include "render/view.h"
#include "scene/scene_reader.h"

namespace flurry::scene::detail {

render::View readView(Reader& top, sim::Model& model);

}  // namespace flurry::scene::detail
