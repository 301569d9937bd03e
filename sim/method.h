// Integration methods: one table of what each is (its name on the command line and in scene
// files, its order, its cost a step, its scratch memory, its stability on an oscillator), which
// the names, the memory estimate and the studies read. docs/methods.md gives the derivations.
#pragma once

#include <array>
#include <cstddef>
#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <string_view>

namespace flurry::sim {

enum class Method { Euler, SymplecticEuler, Midpoint, RK4, Verlet, ImplicitEuler };

struct MethodTraits {
  Method method;
  std::string_view name;  // in scene files and on the command line
  int order;              // global: the error at a fixed time is O(h^order)
  int forceEvaluations;   // a step (implicit_euler: and a linear solve)
  // Phase-sized vectors the Integrator holds (k1..k4, tmp: sim/integrators.cpp); the memory
  // estimate counts them a particle.
  int scratchVectors;
  // Stable on the undamped oscillator x'' = -w^2 x for w h below this: 0 when the energy grows
  // at every h, infinity when no h is unstable.
  double oscillatorLimit;
  std::string_view stabilityText;  // the limit as the studies print it, with why where none
};

inline constexpr double kUnconditionallyStable = std::numeric_limits<double>::infinity();

// In enum order, one row a method (checked below). The figures are docs/methods.md's table,
// checked against it and against measurements by tests/sim/method_traits_test.cpp.
inline constexpr std::array kMethodTraits = {
    MethodTraits{Method::Euler, "euler", 1, 1, 2, 0, "none: energy x(1+(wh)^2) every step"},
    MethodTraits{Method::SymplecticEuler, "symplectic_euler", 1, 1, 2, 2.0, "wh = 2"},
    MethodTraits{Method::Midpoint, "midpoint", 2, 2, 3, 0, "none: energy x(1+(wh)^4/4) every step"},
    MethodTraits{Method::RK4, "rk4", 4, 4, 5, 2 * std::numbers::sqrt2, "wh = 2 sqrt 2 = 2.828"},
    MethodTraits{Method::Verlet, "verlet", 2, 2, 2, 2.0, "wh = 2"},
    MethodTraits{Method::ImplicitEuler, "implicit_euler", 1, 1, 2, kUnconditionallyStable,
                 "unbounded"},
};

// Every enumerator, in a switch without default: a new method without its case here fails to
// compile (-Werror=switch), and then without its row in kMethodTraits fails the static_assert.
constexpr bool isMethod(Method m) {
  switch (m) {
    case Method::Euler:
    case Method::SymplecticEuler:
    case Method::Midpoint:
    case Method::RK4:
    case Method::Verlet:
    case Method::ImplicitEuler:
      return true;
  }
  return false;
}

constexpr bool oneRowPerMethodInEnumOrder() {
  for (std::size_t i = 0; i < kMethodTraits.size(); ++i)
    if (kMethodTraits[i].method != Method(i)) return false;
  return !isMethod(Method(kMethodTraits.size()));
}
static_assert(oneRowPerMethodInEnumOrder(),
              "kMethodTraits needs one row per Method, in the enum's order");

inline constexpr std::array<Method, kMethodTraits.size()> kAllMethods = [] {
  std::array<Method, kMethodTraits.size()> out{};
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = kMethodTraits[i].method;
  return out;
}();

constexpr const MethodTraits& methodTraits(Method m) {
  return kMethodTraits[std::size_t(m)];
}

std::string_view methodName(Method m);
std::optional<Method> parseMethod(std::string_view name);
// "euler, symplectic_euler, ...": for error messages and --help.
std::string methodList();

}  // namespace flurry::sim
