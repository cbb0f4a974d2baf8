// patchlight — render/scene: framing, the camera and lights a scene gets when it names none.
//
// Computed once per render from the scene (Render does it when Scene::autoCamera is set, and
// reports the camera it used), so the image, its metadata and any post-processing agree.
#pragma once

#include "render/scene/scene.h"
#include "shading/phong.h"

#include <glm/vec3.hpp>

#include <span>
#include <vector>

namespace patchlight {

/// A camera that frames `points` for an image of the given aspect (width / height): a
/// three-quarter view from the front (−y), right (+x) and above, +z up (models that are y-up,
/// like Newell's teacup, need an explicit camera), 30° vertical field of view, aimed at the
/// middle of the points' extent across the view, every point inside the image with an 8%
/// margin. orthoHeight is set to the same framing.
CameraDesc FramePoints(std::span<const glm::dvec3> points, double aspect);

/// FramePoints of the 8 corners of `bounds`.
CameraDesc FrameBounds(const Bounds3& bounds, double aspect);

/// Points on every object's surface (a 5×5 parameter grid per patch, world space): what
/// FramePoints needs to frame a scene by its surfaces rather than by its control hulls,
/// which for subdivision cages and curved patches are much larger.
std::vector<glm::dvec3> FramingPoints(const Scene& scene);

/// FramePoints(FramingPoints(scene), aspect), bit for bit, without the list: each distinct
/// model (by pointer: SceneObject::surface) is evaluated once, and its points are placed by
/// each object referencing it as they are needed, so memory grows with the models, not with
/// the objects (instances).
CameraDesc FrameSceneSurfaces(const Scene& scene, double aspect);

/// Lights for a scene that names none: a white key point light above, left of and behind the
/// camera (a visible highlight on the near side), and a dimmer cool directional fill from the
/// lower right.
std::vector<Light> DefaultLights(const CameraDesc& camera, const Bounds3& bounds);

}  // namespace patchlight
