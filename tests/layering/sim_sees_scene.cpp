// Must not compile: the physics does not know scene files.
#include "scene/scene_loader.h"
