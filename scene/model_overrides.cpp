#include "scene/model_overrides.h"

#include <vector>

#include "base/suggest.h"
#include "sim/method.h"
#include "sim/simulation.h"

namespace flurry::scene {

Status overrideMethod(const std::string& name, sim::Model& model, const std::string& option) {
  if (name.empty()) return {};
  const std::optional<sim::Method> method = sim::parseMethod(name);
  if (!method) {
    std::vector<std::string_view> names;
    for (sim::Method m : sim::kAllMethods) names.push_back(sim::methodName(m));
    return badInput("unknown " + option + " '" + name + "'" + didYouMean(name, names) +
                    "; valid: " + sim::methodList());
  }
  model.method = *method;
  model.autoMethod = false;
  return {};
}

Status overrideDt(double dt, sim::Model& model, const std::string& option,
                  const std::string& remedy, const SourceLocation& where) {
  if (dt <= 0) return {};
  if (model.autoMethod)
    return badInput(option + " with method = \"auto\" in the scene: give " + remedy + " too",
                    where);
  model.dt = dt;
  return sim::checkStepCount("prewarm", model.prewarm, model.dt);
}

}  // namespace flurry::scene
