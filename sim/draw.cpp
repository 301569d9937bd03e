#include "sim/draw.h"

#include <algorithm>
#include <cmath>

#include "sim/simulation.h"

namespace flurry::sim {

Eigen::Vector4d strainColor(const Look& look, double strain) {
  const double t = std::clamp(strain / look.strainScale, -1.0, 1.0);
  const Eigen::Vector4d& towards = t > 0 ? kStretchColor : kCompressColor;
  Eigen::Vector4d c = look.springColor + std::abs(t) * (towards - look.springColor);
  c[3] = look.springColor[3];  // strain changes the hue, not the opacity
  return c;
}

double shade(const Look& look, const Eigen::Vector3d& n) {
  if (n.squaredNorm() == 0) return 1.0;
  return look.ambient + (1 - look.ambient) * std::abs(n.dot(look.light.normalized()));
}

void vertexNormals(const Model& model, const float* xyz, std::size_t n, std::vector<float>& out) {
  out.assign(3 * n, 0.0f);
  for (const Face& f : model.faces) {
    const Eigen::Map<const Eigen::Vector3f> a(xyz + 3 * f.a), b(xyz + 3 * f.b), c(xyz + 3 * f.c);
    const Eigen::Vector3f cross = (b - a).cross(c - a);
    for (int corner : {f.a, f.b, f.c}) Eigen::Map<Eigen::Vector3f>(&out[3 * corner]) += cross;
  }
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Map<Eigen::Vector3f> v(&out[3 * i]);
    if (const float length = v.norm(); length > 0) v /= length;
  }
}

namespace {

LineVertex vertex(const float* p, const Eigen::Vector4d& c) {
  return {p[0], p[1], p[2], colorByte(c[0]), colorByte(c[1]), colorByte(c[2]), colorByte(c[3])};
}

// `base` with its colour (not its alpha) scaled by the shade at particle i.
Eigen::Vector4d shaded(const Look& look, const Eigen::Vector4d& base, const float* normals, int i) {
  const double s = shade(look, Eigen::Vector3f(normals + 3 * i).cast<double>());
  return {base[0] * s, base[1] * s, base[2] * s, base[3]};
}

void appendSprings(const Model& m, const float* xyz, const float* normals, DrawList& out) {
  const Look& look = m.look;
  for (const Spring& s : m.springs) {
    const float* pa = xyz + 3 * s.a;
    const float* pb = xyz + 3 * s.b;
    Eigen::Vector4d ca = look.springColor, cb = look.springColor;
    if (look.springColorBy == Look::SpringColoring::Strain && s.rest > 0) {
      const double length = std::sqrt(double(pa[0] - pb[0]) * (pa[0] - pb[0]) +
                                      double(pa[1] - pb[1]) * (pa[1] - pb[1]) +
                                      double(pa[2] - pb[2]) * (pa[2] - pb[2]));
      ca = cb = strainColor(look, (length - s.rest) / s.rest);
    } else if (look.springColorBy == Look::SpringColoring::Normal) {
      ca = shaded(look, look.springColor, normals, s.a);
      cb = shaded(look, look.springColor, normals, s.b);
    }
    out.lines.push_back(vertex(pa, ca));
    out.lines.push_back(vertex(pb, cb));
  }
}

void appendSurface(const Model& m, const float* xyz, const float* normals, DrawList& out) {
  for (const Face& f : m.faces)
    for (int i : {f.a, f.b, f.c})
      out.triangles.push_back(vertex(xyz + 3 * i, shaded(m.look, m.look.surfaceColor, normals, i)));
}

}  // namespace

void appendToDrawList(const Simulation& sim, DrawList& out) {
  const Model& m = sim.model();
  const Look& look = m.look;
  out.time = sim.time();
  sim.appendTrails(out);  // first: under the springs, which draw in order after them
  if (look.showParticles) sim.appendPoints(out);
  const bool springs = look.showSprings && !m.springs.empty();
  const bool surface = look.showSurface && !m.faces.empty();
  if (!springs && !surface) return;
  const std::size_t n = sim.particleCount();
  thread_local std::vector<float> xyz, normals;
  xyz.resize(3 * n);
  sim.positionsXyz(xyz.data());
  // Normals only where something is shaded by them.
  if (surface || look.springColorBy == Look::SpringColoring::Normal)
    vertexNormals(m, xyz.data(), n, normals);
  if (surface) appendSurface(m, xyz.data(), normals.data(), out);
  if (springs) appendSprings(m, xyz.data(), normals.data(), out);
}

}  // namespace flurry::sim
