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
};
CameraMatrices cameraMatrices(const Camera& camera, int width, int height, double t);

// Whether all 8 corners of the box [lo, hi] project inside the image (in front of the camera).
bool boxInView(const Camera& camera, int width, int height, double t, const Eigen::Vector3d& lo,
               const Eigen::Vector3d& hi);

}  // namespace flurry::render
