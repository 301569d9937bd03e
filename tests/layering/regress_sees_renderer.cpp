// Must not compile: regress/ judges images (media/) and never draws them: no GL.
#include "render/renderer.h"
