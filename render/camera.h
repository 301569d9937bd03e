// Camera maths: plain CPU code, no GL (tested without a context).
#pragma once

#include <Eigen/Core>

#include "render/view.h"

namespace flurry::render {

// View and projection for `camera` at time t on a width x height image, and the pixels a unit
// of world length spans at clip w = 1 (for point sizes).
struct CameraMatrices {
  Eigen::Matrix4f viewProjection;
  float pixelsPerUnit;
  Eigen::Vector3f eye;  // the camera's position at t (its orbit applied)
};
CameraMatrices cameraMatrices(const Camera& camera, int width, int height, double t);

// Whether all 8 corners of the box [lo, hi] project inside the image (in front of the camera).
bool boxInView(const Camera& camera, int width, int height, double t, const Eigen::Vector3d& lo,
               const Eigen::Vector3d& hi);

// Rows of the image, [top, bottom) from the top, that drawn motion should stay in: the image less
// the bands its text takes (pipeline/framing.h).
struct RowSpan {
  float top = 0, bottom = 0;
};
// Whether all 8 corners of the box project inside the image and within `rows`.
bool boxInRows(const Camera& camera, int width, int height, double t, const Eigen::Vector3d& lo,
               const Eigen::Vector3d& hi, const RowSpan& rows);

// The camera zoomed out by `factor` (> 1 shows more, < 1 less) about what it looks at: an
// orthographic rectangle scaled about its centre, a perspective eye moved along its line of sight
// (the far plane with it). What it looks at stays at the image's centre.
Camera zoomedOut(const Camera& camera, float factor);

}  // namespace flurry::render
