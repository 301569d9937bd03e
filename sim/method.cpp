#include "sim/method.h"

#include <cmath>

#include "sim/model.h"

namespace flurry::sim {

std::string_view methodName(Method m) {
  switch (m) {
    case Method::Euler:
      return "euler";
    case Method::SymplecticEuler:
      return "symplectic_euler";
    case Method::Midpoint:
      return "midpoint";
    case Method::RK4:
      return "rk4";
    case Method::Verlet:
      return "verlet";
    case Method::ImplicitEuler:
      return "implicit_euler";
  }
  return "?";
}

std::optional<Method> parseMethod(std::string_view name) {
  for (Method m : kAllMethods)
    if (methodName(m) == name) return m;
  return std::nullopt;
}

std::string methodList() {
  std::string out;
  for (Method m : kAllMethods) {
    if (!out.empty()) out += ", ";
    out += methodName(m);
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
