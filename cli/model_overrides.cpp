#include "cli/model_overrides.h"

#include <vector>

#include "base/suggest.h"
#include "sim/method.h"

namespace flurry::cli {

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

}  // namespace flurry::cli
