// Must compile: the control for scene_sees_renderer.cpp.
#include "render/view.h"
#include "scene/scene_loader.h"
