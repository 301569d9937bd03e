// Options that replace the scene's integrator, for `flurry sim` and `flurry render` alike.
#pragma once

#include <string>

#include "base/error.h"
#include "sim/model.h"

namespace flurry::cli {

// --method NAME replaces the scene's method (and turns method = "auto" off); an unknown name is
// BadInput naming the valid ones and the nearest.
// `option` names where the name came from in the message.
Status overrideMethod(const std::string& name, sim::Model& model,
                      const std::string& option = "--method");

}  // namespace flurry::cli
