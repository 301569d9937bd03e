// Must not compile: the physics writes no files.
#include "io/output_file.h"
