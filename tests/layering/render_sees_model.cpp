// Must not compile: render/ sees the draw list of sim/, never the model and its forces.
#include "sim/model.h"
