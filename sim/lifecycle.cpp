#include "sim/lifecycle.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "sim/random.h"

namespace flurry::sim {
namespace {
constexpr double kNever = std::numeric_limits<double>::infinity();
}  // namespace

template <typename Real>
Lifecycle<Real>::Lifecycle(const Model& model) : model_(model) {
  const std::size_t n = model.particleCount() + model.emittedCapacity();
  emitterOf_.assign(n, -1);
  std::size_t base = model.particleCount(), trail = 0;
  for (std::size_t e = 0; e < model.emitters.size(); ++e) {
    const Emitter& em = model.emitters[e];
    base_.push_back(base);
    trailOffset_.push_back(trail);
    std::fill(emitterOf_.begin() + std::ptrdiff_t(base),
              emitterOf_.begin() + std::ptrdiff_t(base + em.capacity()), int(e));
    base += em.capacity();
    trail += 3 * em.capacity() * std::size_t(em.trail);
  }
  trailSize_ = trail;
}

template <typename Real>
void Lifecycle<Real>::start(State<Real>& s) const {
  const std::size_t n = s.count;
  s.birth.assign(n, 0.0);
  s.death.assign(n, 0.0);
  s.settled.assign(n, kNever);
  s.size.assign(n, float(model_.look.pointSize));
  s.brightness.assign(n, 1.0f);
  s.colour.assign(3 * n, 1.0f);
  s.alive.assign(n, 0);
  std::fill(s.alive.begin(), s.alive.begin() + std::ptrdiff_t(model_.particleCount()), 1);
  s.emitted.assign(model_.emitters.size(), 0);
  s.trail.assign(trailSize_, 0.0f);
  ageAndEmit(s, 0.0);
}

template <typename Real>
void Lifecycle<Real>::ageAndEmit(State<Real>& s, double t) const {
  for (std::size_t e = 0; e < model_.emitters.size(); ++e) {
    const Emitter& em = model_.emitters[e];
    const std::size_t base = base_[e], cap = em.capacity();
    const Real* invm = s.invMass.data();
    const std::uint8_t* alive = s.alive.data();
    const double* death = s.death.data();
    const double* settled = s.settled.data();
    // Blocks of slots first tested without branches (which vectorises) for any that dies or has
    // just settled; most blocks hold neither and are passed over.
    constexpr std::size_t kBlock = 64;
    for (std::size_t first = base; first < base + cap; first += kBlock) {
      const std::size_t last = std::min(base + cap, first + kBlock);
      int any = 0;
      for (std::size_t slot = first; slot < last; ++slot)
        any |= (alive[slot] != 0) &
               ((t >= death[slot] - 1e-9) | ((invm[slot] == 0) & (settled[slot] == kNever)));
      if (!any) continue;
      for (std::size_t slot = first; slot < last; ++slot) {
        if (!s.alive[slot]) continue;
        if (t >= s.death[slot] - 1e-9) {
          if (em.burstInto >= 0) burst(s, slot, t);
          s.alive[slot] = 0;
          s.freeze(slot);
        } else if (invm[slot] == 0 && s.settled[slot] == kNever) {
          s.settled[slot] = t;  // a sticky collider froze it during this step
        }
      }
    }
    // Births due by t: particle k at start + k / rate, or at times[k].
    const std::int64_t due = dueBy(e, s.emitted[e], t);
    for (std::int64_t k = s.emitted[e]; k < due; ++k) spawn(s, e, k, t);
    s.emitted[e] = std::max(s.emitted[e], due);
    if (em.trail > 0) {  // one sample a step into each living slot's ring
      const std::size_t head = std::size_t(s.step % em.trail);
      for (std::size_t j = 0; j < cap; ++j) {
        if (!s.alive[base + j]) continue;
        float* sample = &s.trail[trailOffset_[e] + 3 * (j * std::size_t(em.trail) + head)];
        for (int c = 0; c < 3; ++c) sample[c] = c < s.dim ? float(s.x(base + j, c)) : 0.0f;
      }
    }
  }
}

template <typename Real>
std::int64_t Lifecycle<Real>::dueBy(std::size_t e, std::int64_t emitted, double t) const {
  const Emitter& em = model_.emitters[e];
  std::int64_t due = emitted;
  if (!em.times.empty()) {
    while (due < std::int64_t(em.times.size()) && em.times[std::size_t(due)] <= t + 1e-9) ++due;
  } else if (!em.isPool() && t >= em.start) {
    due = std::int64_t(std::floor((t - em.start) * em.rate + 1e-9)) + 1;
  }
  return due;
}

template <typename Real>
Status Lifecycle<Real>::checkState(const State<Real>& s, double t) const {
  for (std::size_t e = 0; e < model_.emitters.size(); ++e) {
    if (model_.emitters[e].isPool()) continue;
    // Every step leaves emitted = max(emitted, due), and due never falls, so it is due exactly.
    // (A count below it would be born all at once; a negative one picks slots outside the pool.)
    const std::int64_t due = dueBy(e, 0, t);
    if (s.emitted[e] != due)
      return badInput("corrupted: emitter " + std::to_string(e + 1) + " has " +
                      std::to_string(s.emitted[e]) + " births, where " + std::to_string(due) +
                      " are due by t = " + std::to_string(t) + " s");
  }
  for (std::size_t i = 0; i < model_.particleCount(); ++i)
    if (!s.alive[i])
      return badInput("corrupted: the scene's particle " + std::to_string(i) +
                      " is marked dead (only emitted particles die)");
  return {};
}

template <typename Real>
void Lifecycle<Real>::spawn(State<Real>& s, std::size_t e, std::int64_t k, double t, const Vec3* at,
                            const Vec3* atVelocity, const float* colour,
                            const std::size_t* parentSlot) const {
  const Emitter& em = model_.emitters[e];
  const std::size_t slot = slotOf(e, k);
  // Counter-based: (seed, emitter, particle, attribute), whatever the order of evaluation.
  auto u = [&](int attribute) {
    return uniform01(
        hashCounter(model_.seed, 1000 + e, std::uint64_t(k), std::uint64_t(attribute)));
  };
  const double birth = em.isPool()         ? t
                       : !em.times.empty() ? em.times[std::size_t(k)]
                                           : em.start + double(k) / em.rate;
  if (at) {  // a burst: from the parent, along a direction uniform on the sphere (circle in 2D)
    const double phi = 2 * std::numbers::pi * u(0), z = s.dim == 3 ? 2 * u(1) - 1 : 0.0;
    const double r = std::sqrt(std::max(0.0, 1 - z * z));
    const Vec3 dir(r * std::cos(phi), r * std::sin(phi), z);
    const Emitter& source = model_.emitters[std::size_t(emitterOf_[*parentSlot])];  // its speeds
    const Vec3 v =
        *atVelocity +
        (source.burstSpeedMin + u(2) * (source.burstSpeedMax - source.burstSpeedMin)) * dir;
    for (int c = 0; c < s.dim; ++c) {
      s.x(slot, c) = Real((*at)[c]);
      s.v(slot, c) = Real(v[c]);
    }
  } else {
    for (int c = 0; c < s.dim; ++c) {
      s.x(slot, c) = Real(em.boxMin[c] + u(c) * (em.boxMax[c] - em.boxMin[c]));
      s.v(slot, c) = Real(em.velocity[c] + em.velocityJitter * (2 * u(3 + c) - 1));
    }
  }
  s.setMass(slot, Real(em.massMin + u(6) * (em.massMax - em.massMin)));
  s.size[slot] = float(em.sizeMin + u(7) * (em.sizeMax - em.sizeMin));
  s.brightness[slot] = float(em.brightnessMin + u(8) * (em.brightnessMax - em.brightnessMin));
  s.birth[slot] = birth;
  s.settled[slot] = kNever;
  const double shortest = em.lifetimeMin > 0 ? em.lifetimeMin : em.lifetime;
  s.death[slot] = birth + shortest + u(9) * (em.lifetime - shortest);
  for (int c = 0; c < 3; ++c) {
    float value = float(model_.look.pointColor[c]);
    if (colour)
      value = colour[c];
    else if (!em.colors.empty())
      value = float(em.colors[std::min(em.colors.size() - 1,
                                       std::size_t(u(10) * double(em.colors.size())))][c]);
    s.colour[3 * slot + std::size_t(c)] = value;
  }
  s.alive[slot] = 1;
  if (em.trail > 0) {  // the trail starts collapsed at the birth position
    const std::size_t j = slot - base_[e];
    for (int sample = 0; sample < em.trail; ++sample)
      for (int c = 0; c < 3; ++c)
        s.trail[trailOffset_[e] + 3 * (j * std::size_t(em.trail) + std::size_t(sample)) +
                std::size_t(c)] = c < s.dim ? float(s.x(slot, c)) : 0.0f;
  }
}

template <typename Real>
void Lifecycle<Real>::burst(State<Real>& s, std::size_t slot, double t) const {
  const Emitter& em = model_.emitters[std::size_t(emitterOf_[slot])];
  const std::uint64_t parent = std::uint64_t(slot) ^ (std::uint64_t(s.step) << 32);
  if (em.burstProbability < 1 &&
      uniform01(hashCounter(model_.seed, 2000 + std::uint64_t(emitterOf_[slot]), parent)) >=
          em.burstProbability)
    return;
  Vec3 x = Vec3::Zero(), v = Vec3::Zero();
  for (int c = 0; c < s.dim; ++c) {
    x[c] = double(s.x(slot, c));
    v[c] = double(s.v(slot, c));
  }
  const std::size_t pool = std::size_t(em.burstInto);
  for (int i = 0; i < em.burstCount; ++i)
    spawn(s, pool, s.emitted[pool]++, t, &x, &v, &s.colour[3 * slot], &slot);
}

template <typename Real>
void Lifecycle<Real>::appendPoints(const State<Real>& s, double t, DrawList& out) const {
  const Look& look = model_.look;
  // Settled points refer to their emitter's fade by index; a list may already hold another's.
  const std::uint32_t fadeBase = std::uint32_t(out.fades.size());
  for (const Emitter& em : model_.emitters)
    out.fades.push_back({em.hot, em.fade, look.pointColor[3]});
  const std::uint8_t lookAlpha = colorByte(look.pointColor[3]);
  for (std::size_t i = 0; i < s.count; ++i) {
    if (!s.alive[i]) continue;
    const float x0 = float(s.x(i, 0)), x1 = float(s.x(i, 1)),
                x2 = s.dim == 3 ? float(s.x(i, 2)) : 0.0f;
    if (emitterOf_[i] < 0) {
      out.points.push_back({x0, x1, x2, float(look.pointSize), colorByte(look.pointColor[0]),
                            colorByte(look.pointColor[1]), colorByte(look.pointColor[2]),
                            lookAlpha});
      continue;
    }
    const std::size_t e = std::size_t(emitterOf_[i]);
    const Emitter& em = model_.emitters[e];
    // Colour over life: white-hot for the first `hot` of it, then the particle's colour; alpha
    // fades over the last `fade` seconds. The divisions only where they can change something
    // (a snow frame divides for its ~40,000 fading flakes, not for all ~190,000): without heat
    // the colour is gain * colour, which is what gain * (0 + 1 * colour) rounds to; before its
    // last `fade` seconds (death - t) / fade >= 1, which the clamp makes 1.
    const double gain = s.brightness[i];
    double rgb[3];
    if (em.hot > 0) {
      const double life = std::max(1e-9, s.death[i] - s.birth[i]);
      const double f = std::clamp((t - s.birth[i]) / life, 0.0, 1.0);
      const double heat = std::clamp(1 - f / em.hot, 0.0, 1.0);
      for (int c = 0; c < 3; ++c)
        rgb[c] = gain * (heat + (1 - heat) * s.colour[3 * i + std::size_t(c)]);
    } else {
      for (int c = 0; c < 3; ++c) rgb[c] = gain * s.colour[3 * i + std::size_t(c)];
    }
    double alpha = look.pointColor[3];
    std::uint8_t alphaByte = lookAlpha;
    if (em.fade > 0 && s.death[i] - t < em.fade) {
      alpha *= std::clamp((s.death[i] - t) / em.fade, 0.0, 1.0);
      alphaByte = colorByte(alpha);
    }
    const std::uint8_t r = colorByte(rgb[0]), g = colorByte(rgb[1]), b = colorByte(rgb[2]);
    if (em.trail < 2 && s.settled[i] <= t)  // at rest for good: facts for a settled layer
      out.settled.push_back({std::uint32_t(out.points.size()), fadeBase + std::uint32_t(e),
                             s.settled[i], s.birth[i], s.death[i]});
    out.points.push_back({x0, x1, x2, s.size[i], r, g, b, alphaByte});
    if (em.trail < 2) continue;
    // Trail: from the particle back through its samples, newest first, alpha falling to 0.
    const std::size_t j = i - base_[e], K = std::size_t(em.trail);
    const float* samples = &s.trail[trailOffset_[e] + 3 * j * K];
    std::size_t index = std::size_t(s.step % em.trail);
    for (std::size_t seg = 0; seg + 1 < K; ++seg) {
      const std::size_t older = (index + K - 1) % K;
      const float* a = &samples[3 * index];
      const float* b2 = &samples[3 * older];
      const std::uint8_t a0 = colorByte(alpha * (1 - double(seg) / double(K - 1)));
      const std::uint8_t a1 = colorByte(alpha * (1 - double(seg + 1) / double(K - 1)));
      out.lines.push_back({a[0], a[1], a[2], r, g, b, a0});
      out.lines.push_back({b2[0], b2[1], b2[2], r, g, b, a1});
      index = older;
    }
  }
}

template class Lifecycle<float>;
template class Lifecycle<double>;

}  // namespace flurry::sim
