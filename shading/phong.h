// patchlight — shading: the Phong illumination model of the lecture notes, and nothing else.
//
//   I = ka·C⊙Ia + Σ_i f_att(q_i) · s_i · Ii ⊙ (kd·C·max(0, L_i·N) + ks·S·spec_i)
//
// C the material colour, S its specular colour, Ia the ambient light, Ii light i's RGB
// intensity, q_i the distance to light i, f_att(q) = 1/(a + b·q + c·q²), s_i the spot factor
// (1 for point and directional lights), and spec_i = max(0, R·V)^n with R = 2(L·N)N − L (Phong)
// or max(0, N·H)^n with H = (L+V)/|L+V| (Blinn); no specular where L·N ≤ 0.
//
// Principles: colours are linear RGB floats; vectors are world space; N and V are unit vectors
// (V points from the surface toward the eye). This library knows nothing of patches or pixels,
// and every function here is pure and thread-safe.
#pragma once

#include <glm/vec3.hpp>

#include <span>
#include <string>

namespace patchlight {

enum class SpecularModel { Phong, Blinn };

/// A named material: I = ka·C·Ia + kd·C·(L·N) + ks·S·spec.
struct Material {
  std::string name = "plastic";
  glm::vec3 color{0.8f, 0.8f, 0.8f};     ///< C, linear RGB
  float ka = 0.1f;                       ///< ambient coefficient
  float kd = 0.7f;                       ///< diffuse coefficient
  float ks = 0.5f;                       ///< specular coefficient
  float n = 40.0f;                       ///< specular exponent
  SpecularModel specular = SpecularModel::Phong;
  glm::vec3 specularColor{1.0f};         ///< S, linear RGB
};

enum class LightType { Point, Directional, Spot };

/// A light source. Which fields matter depends on the type.
struct Light {
  LightType type = LightType::Point;
  glm::vec3 intensity{1.0f};          ///< Ii, linear RGB
  glm::vec3 position{0.0f};           ///< point and spot
  glm::vec3 direction{0.0f, 0.0f, -1.0f};  ///< directional and spot: the way the light travels
  glm::vec3 attenuation{1.0f, 0.0f, 0.0f}; ///< (a,b,c) of f_att(q) = 1/(a + b·q + c·q²)
  float coneAngle = 30.0f;            ///< spot: half-angle of the cone, degrees
  float coneDelta = 5.0f;             ///< spot: width of the smooth falloff band inside the edge, degrees
  float exponent = 0.0f;              ///< spot: concentration toward the axis, cos(angle)^exponent
};

/// What the illumination model needs to know about one surface point.
struct ShadingPoint {
  glm::vec3 P;  ///< position, world space
  glm::vec3 N;  ///< unit normal, already facing the viewer for two-sided lighting
  glm::vec3 V;  ///< unit vector from P toward the eye
};

/// The whole model above, for one point.
glm::vec3 Shade(const ShadingPoint& p, const Material& m, std::span<const Light> lights,
                glm::vec3 ambient);

}  // namespace patchlight
