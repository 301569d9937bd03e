// From a simulation to its draw list (sim/draw_list.h): particles as points, springs as
// segments, in the look the scene asks for. The draw list itself is plain data that render/
// reads without knowing any of this.
#pragma once

#include <Eigen/Core>

#include "sim/draw_list.h"
#include "sim/model.h"

namespace flurry::sim {

class Simulation;

// Strain colours: warm for stretched springs, cool for compressed ones (alpha from the look).
inline const Eigen::Vector4d kStretchColor{1.0, 0.35, 0.1, 1};
inline const Eigen::Vector4d kCompressColor{0.2, 0.5, 1.0, 1};
// The spring colour for `strain` when look.springColorBy is Strain: look.springColor at 0, blended
// linearly towards kStretchColor (kCompressColor) as strain reaches +strainScale (-strainScale).
Eigen::Vector4d strainColor(const Look& look, double strain);

// The brightness factor of a surface with unit normal n under look.light: two-sided Lambert,
// look.ambient + (1 - look.ambient) |n.l| for the unit l. A zero n (a particle on no face) is 1.
double shade(const Look& look, const Eigen::Vector3d& n);

// Per-particle unit normals of the model's faces (Model::faces), 3 floats a particle from the
// xyz positions: the sum of the adjacent faces' cross products, which weights each face by its
// area, normalised. Particles on no face get zero.
void vertexNormals(const Model& model, const float* xyz, std::size_t n, std::vector<float>& out);

// Appends the particles as points and, when the look asks for it, the springs as segments.
void appendToDrawList(const Simulation& sim, DrawList& out);

}  // namespace flurry::sim
