// Camera: look-at view transform plus a perspective or orthographic raster mapping.
#include "render/camera.h"

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>

namespace patchlight {

glm::dvec3 UsableUp(const glm::dvec3& forward, const glm::dvec3& up) {
  const double lenUp = glm::length(up);
  if (lenUp > 0.0 && glm::length(glm::cross(forward, up / lenUp)) > 1e-6) return up / lenUp;
  const glm::dvec3 alt = std::abs(forward.z) < 0.9 ? glm::dvec3(0, 0, 1) : glm::dvec3(0, 1, 0);
  return alt;
}

Camera::Camera(const CameraDesc& desc, int width, int height)
    : desc_(desc), width_(width), height_(height) {
  glm::dvec3 f = desc.target - desc.eye;
  const double len = glm::length(f);
  forward_ = len > 0.0 ? f / len : glm::dvec3(0, 0, -1);
  const glm::dvec3 up = UsableUp(forward_, desc.up);
  desc_.up = up;
  cameraFromWorld_ = glm::lookAt(desc.eye, desc.eye + forward_, up);
  worldFromCamera_ = glm::inverse(cameraFromWorld_);
  if (Orthographic()) {
    // Ortho: raster = centre ± (H / orthoHeight)·(x, y).
    scale_ = height / std::max(desc.orthoHeight, 1e-300);
  } else {
    // Perspective: raster = centre ± (H/2)/tan(fov/2)·(x, y)/depth.
    const double halfFov = 0.5 * glm::radians(std::clamp(desc.fovDegrees, 1e-3, 179.0));
    scale_ = 0.5 * height / std::tan(halfFov);
  }
}

glm::dvec3 Camera::ToEye(const glm::dvec3& p) const {
  if (Orthographic()) return -forward_;
  const glm::dvec3 d = desc_.eye - p;
  const double len = glm::length(d);
  return len > 0.0 ? d / len : -forward_;
}

}  // namespace patchlight
