#include "sim/trails.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace flurry::sim {
namespace {

// The halvings a whole path has had by base sample n: the fewest h with n / 2^h below
// kWholePathSamples, so that samples 0, 2^h, 2 * 2^h, ..., n fit.
int halvings(std::int64_t n) {
  int h = 0;
  while ((n >> h) >= kWholePathSamples) ++h;
  return h;
}

// A point of a drawn path and how long ago (s) the particle was there.
struct PathPoint {
  float x[3];
  double age;
};

// The segments of `path` (newest first), alpha falling from c's alpha at age 0 to 0 at age
// `length` (infinite: c's alpha throughout); a segment that crosses `length` ends there.
void appendPath(const std::vector<PathPoint>& path, const Eigen::Vector4d& c, double length,
                DrawList& out) {
  const std::uint8_t r = colorByte(c[0]), g = colorByte(c[1]), b = colorByte(c[2]);
  auto vertex = [&](const float* x, double age) {
    return LineVertex{x[0], x[1], x[2], r, g, b, colorByte(c[3] * (1 - age / length))};
  };
  for (std::size_t k = 0; k + 1 < path.size() && path[k].age < length; ++k) {
    const PathPoint& newer = path[k];
    PathPoint older = path[k + 1];
    if (older.age > length) {  // cut where the trail ends
      const double f = (length - newer.age) / (older.age - newer.age);
      for (int d = 0; d < 3; ++d) older.x[d] = newer.x[d] + float(f) * (older.x[d] - newer.x[d]);
      older.age = length;
    }
    out.lines.push_back(vertex(newer.x, newer.age));
    out.lines.push_back(vertex(older.x, older.age));
  }
}

}  // namespace

std::int64_t trailSampleSteps(double dt) {
  return std::max<std::int64_t>(1, std::llround(kTrailSampleInterval / dt));
}

namespace {

// The samples a particle's trail needs, uncapped (a double: a length of 1e300 s is a figure to
// report, not an integer to wrap).
double samplesWanted(const Trail& trail, double dt) {
  if (trail.length == Trail::kWholePath) return double(kWholePathSamples);
  const double interval = double(trailSampleSteps(dt)) * dt;
  // The 1e-9 keeps a length that is a whole number of intervals from one sample more.
  return std::ceil(trail.length / interval - 1e-9) + 1;
}

}  // namespace

std::int64_t trailSamples(const Trail& trail, double dt) {
  // Past the limit the loader refuses the scene; the cap only keeps the cast defined.
  return std::int64_t(std::min(samplesWanted(trail, dt), kMaxTrailSamples + 1));
}

double trailSampleCount(const Model& m) {
  double total = 0;
  for (const Trail& t : m.trails) total += double(t.particles.size()) * samplesWanted(t, m.dt);
  return total;
}

template <typename Real>
Trails<Real>::Trails(const Model& model) : model_(model), every_(trailSampleSteps(model.dt)) {
  for (const Trail& t : model.trails) {
    for ([[maybe_unused]] int i : t.particles)
      assert(i >= 0 && std::size_t(i) < model.particleCount());
    samples_.push_back(trailSamples(t, model.dt));
    offset_.push_back(floats_);
    floats_ += 3 * t.particles.size() * std::size_t(samples_.back());
  }
  pinned_.assign(model.particleCount(), 0);
  for (int i : model.pinned) pinned_[std::size_t(i)] = 1;
}

template <typename Real>
void Trails<Real>::start(State<Real>& s) const {
  s.paths.assign(floats_, 0.0f);
  sample(s);
}

template <typename Real>
void Trails<Real>::sample(State<Real>& s) const {
  if (s.step % every_ != 0) return;
  const std::int64_t n = s.step / every_;  // the base sample's number
  for (std::size_t t = 0; t < samples_.size(); ++t) {
    if (model_.trails[t].length != Trail::kWholePath) {
      store(s, t, n % samples_[t]);
      continue;
    }
    const int h = halvings(n);
    if ((n >> h) << h != n) continue;  // between the samples a halved path keeps
    if (n > 0 && h > halvings(n - 1)) halve(s, t);
    store(s, t, n >> h);
  }
}

template <typename Real>
void Trails<Real>::store(State<Real>& s, std::size_t t, std::int64_t slot) const {
  const std::vector<int>& particles = model_.trails[t].particles;
  const std::size_t K = std::size_t(samples_[t]);
  for (std::size_t p = 0; p < particles.size(); ++p) {
    float* sample = &s.paths[offset_[t] + 3 * (p * K + std::size_t(slot))];
    const std::size_t i = std::size_t(particles[p]);
    for (int c = 0; c < 3; ++c) sample[c] = c < s.dim ? float(s.x(i, c)) : 0.0f;
  }
}

template <typename Real>
void Trails<Real>::halve(State<Real>& s, std::size_t t) const {
  const std::size_t K = std::size_t(samples_[t]);
  for (std::size_t p = 0; p < model_.trails[t].particles.size(); ++p) {
    float* block = &s.paths[offset_[t] + 3 * p * K];
    for (std::size_t j = 1; j < K / 2; ++j)  // sample 2j becomes sample j; 0 stays
      std::copy_n(block + 3 * 2 * j, 3, block + 3 * j);
  }
}

template <typename Real>
void Trails<Real>::samplesHeld(std::size_t t, std::int64_t step, std::vector<Sample>& out) const {
  out.clear();
  const std::int64_t n = step / every_;  // the newest base sample
  if (model_.trails[t].length == Trail::kWholePath) {
    const int h = halvings(n);
    for (std::int64_t j = n >> h; j >= 0; --j) out.push_back({j, (j << h) * every_});
    return;
  }
  const std::int64_t K = samples_[t];
  for (std::int64_t m = n; m >= 0 && m > n - K; --m) out.push_back({m % K, m * every_});
}

template <typename Real>
void Trails<Real>::appendLines(const State<Real>& s, DrawList& out) const {
  thread_local std::vector<Sample> held;
  thread_local std::vector<PathPoint> path;
  const Look& look = model_.look;
  for (std::size_t t = 0; t < model_.trails.size(); ++t) {
    const Trail& trail = model_.trails[t];
    samplesHeld(t, s.step, held);
    const std::size_t K = std::size_t(samples_[t]);
    for (std::size_t p = 0; p < trail.particles.size(); ++p) {
      const std::size_t i = std::size_t(trail.particles[p]);
      path.assign(
          1, {{float(s.x(i, 0)), float(s.x(i, 1)), s.dim == 3 ? float(s.x(i, 2)) : 0.0f}, 0.0});
      for (const Sample& h : held) {
        if (h.step == s.step) continue;  // the particle itself
        const float* x = &s.paths[offset_[t] + 3 * (p * K + std::size_t(h.slot))];
        path.push_back({{x[0], x[1], x[2]}, double(s.step - h.step) * model_.dt});
      }
      const Eigen::Vector4d colour = trail.color  ? *trail.color
                                     : pinned_[i] ? look.pinnedColor
                                                  : look.pointColor;
      appendPath(path, colour, trail.length, out);
    }
  }
}

template class Trails<float>;
template class Trails<double>;

}  // namespace flurry::sim
