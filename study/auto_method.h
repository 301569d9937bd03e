// method = "auto" for the commands: pick (study::chooseMethod) or reuse a cached choice.
#pragma once

#include <string>

#include "base/error.h"
#include "sim/model.h"
#include "sim/simulation.h"

namespace flurry::study {

// When model.autoMethod, sets model.method and model.dt. The choice is cached in `cachePath`
// (JSON, beside the command's output; empty: no cache), keyed by the scene file's bytes, the
// tolerance and the duration, so the next run with the same scene skips the pilot. Prints the
// one-line reason to stderr unless quiet. When nothing fits: BadInput at `method`, the place of
// the scene's method key. `stop` is asked between the pilot's runs (Interrupted).
Status resolveAutoMethod(sim::Model& model, const SourceLocation& method,
                         const std::string& cachePath, bool quiet, const sim::StopToken& stop = {});

}  // namespace flurry::study
