// Integration methods: names used on the command line and in scene files.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>

namespace flurry::sim {

enum class Method { Euler, SymplecticEuler, Midpoint, RK4, Verlet, ImplicitEuler };

inline constexpr std::array<Method, 6> kAllMethods = {Method::Euler,    Method::SymplecticEuler,
                                                      Method::Midpoint, Method::RK4,
                                                      Method::Verlet,   Method::ImplicitEuler};

std::string_view methodName(Method m);
std::optional<Method> parseMethod(std::string_view name);
// "euler, symplectic_euler, ...": for error messages and --help.
std::string methodList();

}  // namespace flurry::sim
