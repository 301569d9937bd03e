// Must not compile: the scene loader knows the view settings (render/view.h), not the renderer.
#include "render/renderer.h"
