// Options that replace a scene's integrator, for every command that runs one (sim, render, bake,
// regress).
#pragma once

#include <string>

#include "base/error.h"
#include "sim/model.h"

namespace flurry::scene {

// --method NAME replaces the scene's method (and turns method = "auto" off); an unknown name is
// BadInput naming the valid ones and the nearest.
// `option` names where the name came from in the message.
Status overrideMethod(const std::string& name, sim::Model& model,
                      const std::string& option = "--method");

// dt > 0 replaces the scene's step (dt <= 0 leaves it). With method = "auto" the step is the
// tool's choice, which would override a dt alone: refused at `where` (the scene's method key),
// "<option> with method = "auto" in the scene: give <remedy> too". The prewarm's step count is
// checked at the new dt.
Status overrideDt(double dt, sim::Model& model, const std::string& option,
                  const std::string& remedy, const SourceLocation& where);

}  // namespace flurry::scene
