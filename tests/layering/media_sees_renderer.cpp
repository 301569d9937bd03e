// Must not compile: media/ reads, writes, compares and encodes images on the CPU: no GL.
#include "render/context.h"
