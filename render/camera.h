// patchlight — render: the camera (world → raster).
//
// Conventions: right-handed, looking down −z in camera space; cameraFromWorld comes from
// glm::lookAt(eye, target, up). Raster space has x to the right and y down, in pixels, with
// the image's top-left corner at (0,0), so pixel (i,j)'s centre is (i + 0.5, j + 0.5). Depth is
// the camera-space distance in front of the eye along the view axis (−z_camera).
#pragma once

#include "render/scene/scene.h"

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <span>
#include <vector>

namespace patchlight {

/// A perspective or orthographic camera for an image of width × height pixels.
class Camera {
 public:
  Camera(const CameraDesc& desc, int width, int height);

  /// Camera-space point: right-handed, the eye at the origin looking down −z. (Inline, as is
  /// RasterFromCamera: the dicer projects every grid vertex through both.)
  glm::dvec3 CameraFromWorld(const glm::dvec3& pWorld) const {
    return glm::dvec3(cameraFromWorld_ * glm::dvec4(pWorld, 1.0));
  }
  /// (raster x, raster y, depth) of a camera-space point; depth = −z. For perspective the
  /// point must be in front of the eye (depth > 0) for x, y to mean anything.
  glm::dvec3 RasterFromCamera(const glm::dvec3& p) const {
    const double depth = -p.z;
    // Raster y runs down while camera y runs up: hence the minus on y.
    const double k = Orthographic() ? scale_ : scale_ / depth;
    return glm::dvec3(0.5 * width_ + k * p.x, 0.5 * height_ - k * p.y, depth);
  }
  glm::dvec3 RasterFromWorld(const glm::dvec3& pWorld) const {
    return RasterFromCamera(CameraFromWorld(pWorld));
  }
  /// Unit vector from a world point toward the eye (the V of the Phong model); for an
  /// orthographic camera the same everywhere (the reverse of the view direction).
  glm::dvec3 ToEye(const glm::dvec3& pWorld) const;

  /// The view matrix, glm::lookAt(eye, target, up).
  const glm::dmat4& cameraFromWorld() const { return cameraFromWorld_; }
  /// Its inverse.
  const glm::dmat4& worldFromCamera() const { return worldFromCamera_; }
  /// True for Projection::Orthographic.
  bool Orthographic() const { return desc_.projection == Projection::Orthographic; }
  /// The description the camera was built from.
  const CameraDesc& Desc() const { return desc_; }
  /// The eye position, world space.
  glm::dvec3 Eye() const { return desc_.eye; }
  /// Unit viewing direction in world space (from the eye toward the target).
  glm::dvec3 Forward() const { return forward_; }
  /// Image width in pixels.
  int Width() const { return width_; }
  /// Image height in pixels.
  int Height() const { return height_; }
  /// Pixels per camera-space unit at depth 1 (perspective) or everywhere (orthographic).
  double PixelsPerUnit() const { return scale_; }

 private:
  CameraDesc desc_;
  int width_, height_;
  glm::dmat4 cameraFromWorld_, worldFromCamera_;
  glm::dvec3 forward_;
  double scale_;  // raster pixels per unit of x/depth (perspective) or of x (orthographic)
};

/// An up vector usable with lookAt for the unit view direction `forward`: `up` normalized,
/// unless it is (nearly) parallel to `forward`, then +z (or +y when looking along z).
glm::dvec3 UsableUp(const glm::dvec3& forward, const glm::dvec3& up);

}  // namespace patchlight
