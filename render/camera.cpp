#include "render/camera.h"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

namespace flurry::render {
namespace {

Eigen::Matrix4f lookAt(const Eigen::Vector3f& eye, const Eigen::Vector3f& target,
                       const Eigen::Vector3f& up) {
  const Eigen::Vector3f f = (target - eye).normalized();
  const Eigen::Vector3f s = f.cross(up).normalized();
  const Eigen::Vector3f u = s.cross(f);
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  m.row(0) << s.transpose(), -s.dot(eye);
  m.row(1) << u.transpose(), -u.dot(eye);
  m.row(2) << -f.transpose(), f.dot(eye);
  return m;
}

}  // namespace

CameraMatrices cameraMatrices(const Camera& camera, int width, int height, double t) {
  const float aspect = float(width) / float(height);
  Eigen::Vector3f eye = camera.position;
  if (camera.orbitDegreesPerSecond != 0) {
    const float angle = float(camera.orbitDegreesPerSecond * t * std::numbers::pi / 180.0);
    eye = camera.lookAt +
          Eigen::AngleAxisf(angle, camera.up.normalized()) * (camera.position - camera.lookAt);
  }
  const Eigen::Matrix4f view = lookAt(eye, camera.lookAt, camera.up);
  Eigen::Matrix4f projection = Eigen::Matrix4f::Zero();
  const float n = camera.nearPlane, f = camera.farPlane;
  CameraMatrices out;
  if (camera.kind == Camera::Kind::Perspective) {
    const float focal = 1.0f / std::tan(camera.fovDegrees * float(std::numbers::pi) / 360.0f);
    projection(0, 0) = focal / aspect;
    projection(1, 1) = focal;
    projection(2, 2) = (f + n) / (n - f);
    projection(2, 3) = 2 * f * n / (n - f);
    projection(3, 2) = -1;
    out.pixelsPerUnit = 0.5f * float(height) * focal;
  } else {
    // The rectangle is in world units along the camera's right and up axes, measured from the
    // world origin (for a camera looking down -z with y up: world x and y), so shift it by the
    // origin's view-space position; then grow it to the image's aspect ratio about its centre.
    const Eigen::Vector4f origin = view * Eigen::Vector4f(0, 0, 0, 1);
    float l = camera.rect[0] + origin.x(), r = camera.rect[1] + origin.x();
    float b = camera.rect[2] + origin.y(), tp = camera.rect[3] + origin.y();
    const float cx = 0.5f * (l + r), cy = 0.5f * (b + tp);
    float hw = 0.5f * (r - l), hh = 0.5f * (tp - b);
    if (hw / hh < aspect)
      hw = hh * aspect;
    else
      hh = hw / aspect;
    projection(0, 0) = 1 / hw;
    projection(1, 1) = 1 / hh;
    projection(0, 3) = -cx / hw;
    projection(1, 3) = -cy / hh;
    projection(2, 2) = -2 / (f - n);
    projection(2, 3) = -(f + n) / (f - n);
    projection(3, 3) = 1;
    out.pixelsPerUnit = float(height) / (2 * hh);
  }
  out.viewProjection = projection * view;
  out.eye = eye;
  return out;
}

bool boxInView(const Camera& camera, int width, int height, double t, const Eigen::Vector3d& lo,
               const Eigen::Vector3d& hi) {
  return boxInRows(camera, width, height, t, lo, hi, RowSpan{0, float(height)});
}

bool boxInRows(const Camera& camera, int width, int height, double t, const Eigen::Vector3d& lo,
               const Eigen::Vector3d& hi, const RowSpan& rows) {
  const Eigen::Matrix4f vp = cameraMatrices(camera, width, height, t).viewProjection;
  // Rows from the top map to NDC y = 1 - 2 row / height.
  const float yTop = 1 - 2 * rows.top / float(height),
              yBottom = 1 - 2 * rows.bottom / float(height);
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector4f p(float(corner & 1 ? hi.x() : lo.x()),
                            float(corner & 2 ? hi.y() : lo.y()),
                            float(corner & 4 ? hi.z() : lo.z()), 1);
    const Eigen::Vector4f c = vp * p;
    if (c.w() <= 0 || std::abs(c.x()) > c.w() || c.y() > yTop * c.w() || c.y() < yBottom * c.w())
      return false;
  }
  return true;
}

Camera zoomedOut(const Camera& camera, float factor) {
  Camera c = camera;
  if (c.kind == Camera::Kind::Orthographic) {
    const float cx = 0.5f * (c.rect[0] + c.rect[1]), cy = 0.5f * (c.rect[2] + c.rect[3]);
    c.rect = Eigen::Vector4f(cx + factor * (c.rect[0] - cx), cx + factor * (c.rect[1] - cx),
                             cy + factor * (c.rect[2] - cy), cy + factor * (c.rect[3] - cy));
  } else {
    c.position = c.lookAt + factor * (c.position - c.lookAt);
    c.farPlane *= std::max(1.0f, factor);
  }
  return c;
}

}  // namespace flurry::render
