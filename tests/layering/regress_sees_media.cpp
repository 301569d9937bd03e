// Must compile: the control for regress_sees_renderer.cpp.
#include "media/compare.h"
#include "regress/verdict.h"
