// Must compile: the control for render_sees_model.cpp (same target set-up, an allowed header).
#include "sim/draw_list.h"
#include "render/renderer.h"
