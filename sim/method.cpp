#include "sim/method.h"

#include <cmath>

#include "sim/model.h"

namespace flurry::sim {

std::string_view methodName(Method m) {
  return isMethod(m) ? methodTraits(m).name : "?";
}

std::optional<Method> parseMethod(std::string_view name) {
  for (const MethodTraits& t : kMethodTraits)
    if (t.name == name) return t.method;
  return std::nullopt;
}

std::string methodList() {
  std::string out;
  for (const MethodTraits& t : kMethodTraits) {
    if (!out.empty()) out += ", ";
    out += t.name;
  }
  return out;
}

std::size_t Emitter::capacity() const {
  if (!times.empty()) return times.size();
  if (isPool()) return poolCapacity;
  return std::size_t(std::ceil(rate * lifetime)) + 1;
}

std::size_t Model::emittedCapacity() const {
  std::size_t total = 0;
  for (const Emitter& e : emitters) total += e.capacity();
  return total;
}

}  // namespace flurry::sim
