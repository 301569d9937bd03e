#include "sim/validate.h"

#include <cmath>
#include <string>

namespace flurry::sim {
namespace {

bool finite(const Vec3& v) {
  return v.allFinite();
}

std::string at(const char* what, std::size_t i) {
  return std::string(what) + " " + std::to_string(i);
}

// The particles' arrays and what indexes into them.
Status validateParticles(const Model& m) {
  const std::size_t n = m.particleCount();
  if (m.velocities.size() != n || m.masses.size() != n)
    return badInput("positions, velocities and masses differ in count: " + std::to_string(n) +
                    ", " + std::to_string(m.velocities.size()) + ", " +
                    std::to_string(m.masses.size()));
  for (std::size_t i = 0; i < n; ++i)
    if (!finite(m.positions[i]) || !finite(m.velocities[i]) || !std::isfinite(m.masses[i]) ||
        m.masses[i] <= 0)
      return badInput(at("particle", i) + " has a non-finite state or a mass that is not > 0");
  auto index = [n](int i) { return i >= 0 && std::size_t(i) < n; };
  for (std::size_t k = 0; k < m.pinned.size(); ++k)
    if (!index(m.pinned[k])) return badInput(at("pinned entry", k) + " is no particle");
  for (std::size_t k = 0; k < m.springs.size(); ++k) {
    const Spring& s = m.springs[k];
    if (!index(s.a) || !index(s.b) || s.a == s.b)
      return badInput(at("spring", k) + " does not join two particles of the model");
    if (!std::isfinite(s.stiffness) || s.stiffness < 0 || !std::isfinite(s.damping) ||
        s.damping < 0 || !std::isfinite(s.rest) || s.rest < 0)
      return badInput(at("spring", k) + " has a stiffness, damping or rest length not >= 0");
  }
  for (std::size_t k = 0; k < m.faces.size(); ++k)
    if (!index(m.faces[k].a) || !index(m.faces[k].b) || !index(m.faces[k].c))
      return badInput(at("face", k) + " names a particle the model lacks");
  for (std::size_t k = 0; k < m.trails.size(); ++k)
    for (int i : m.trails[k].particles)
      if (!index(i)) return badInput(at("trail", k) + " follows a particle the model lacks");
  return {};
}

Status validateEmitters(const Model& m) {
  for (std::size_t e = 0; e < m.emitters.size(); ++e) {
    const Emitter& em = m.emitters[e];
    if (!std::isfinite(em.rate) || em.rate < 0 || !std::isfinite(em.lifetime) || em.lifetime <= 0 ||
        !std::isfinite(em.start))
      return badInput(at("emitter", e) + " has a rate, lifetime or start out of range");
    if (em.burstInto >= 0 && (std::size_t(em.burstInto) >= m.emitters.size() ||
                              !m.emitters[std::size_t(em.burstInto)].isPool()))
      return badInput(at("emitter", e) + " bursts into an emitter that is no pool");
    for (std::size_t k = 1; k < em.times.size(); ++k)
      if (!(em.times[k - 1] <= em.times[k]))
        return badInput(at("emitter", e) + "'s times do not ascend");
  }
  return {};
}

}  // namespace

Status validate(const Model& m) {
  if (m.dimension != 2 && m.dimension != 3)
    return badInput("dimension " + std::to_string(m.dimension) + ", not 2 or 3");
  if (!std::isfinite(m.dt) || m.dt <= 0) return badInput("dt is not a finite number > 0");
  if (!std::isfinite(m.duration) || m.duration < 0 || !std::isfinite(m.prewarm) || m.prewarm < 0)
    return badInput("the duration or prewarm is not a finite number >= 0");
  if (m.threads < 1) return badInput("threads " + std::to_string(m.threads) + ", not >= 1");
  if (Status ok = validateParticles(m); !ok) return ok;
  return validateEmitters(m);
}

}  // namespace flurry::sim
