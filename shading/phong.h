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

/// Which specular term Shade uses.
enum class SpecularModel {
  Phong,  ///< max(0, R·V)^n, R = 2(L·N)N − L
  Blinn,  ///< max(0, N·H)^n, H = (L+V)/|L+V|
};

/// A named material: I = ka·C·Ia + kd·C·(L·N) + ks·S·spec.
struct Material {
  std::string name = "plastic";
  glm::vec3 color{0.8f, 0.8f, 0.8f};  ///< C, linear RGB
  float ka = 0.1f;                    ///< ambient coefficient
  float kd = 0.7f;                    ///< diffuse coefficient
  float ks = 0.5f;                    ///< specular coefficient
  float n = 40.0f;                    ///< specular exponent
  SpecularModel specular = SpecularModel::Phong;
  glm::vec3 specularColor{1.0f};  ///< S, linear RGB
};

/// The kinds of light source.
enum class LightType {
  Point,        ///< at `position`, shining every way, attenuated with distance
  Directional,  ///< from infinitely far along `direction`: no attenuation, L = −direction
  Spot,         ///< a point light limited to a cone about `direction` (SpotFactor)
};

/// A light source. Which fields matter depends on the type.
struct Light {
  LightType type = LightType::Point;
  glm::vec3 intensity{1.0f};                ///< Ii, linear RGB
  glm::vec3 position{0.0f};                 ///< point and spot
  glm::vec3 direction{0.0f, 0.0f, -1.0f};   ///< directional and spot: the way the light travels
  glm::vec3 attenuation{1.0f, 0.0f, 0.0f};  ///< (a,b,c) of f_att(q) = 1/(a + b·q + c·q²)
  float coneAngle = 30.0f;                  ///< spot: half-angle of the cone, degrees
  float coneDelta = 5.0f;  ///< spot: width of the smooth falloff band inside the edge, degrees
  float exponent = 0.0f;   ///< spot: concentration toward the axis, cos(angle)^exponent
};

/// What the illumination model needs to know about one surface point.
struct ShadingPoint {
  glm::vec3 P;  ///< position, world space
  glm::vec3 N;  ///< unit normal, already facing the viewer for two-sided lighting
  glm::vec3 V;  ///< unit vector from P toward the eye
};

/// The whole model above, for one point. Never returns NaN or Inf for finite inputs: a light
/// at the shaded point itself, a zero light direction or a zero Blinn half-vector contribute
/// nothing, and the attenuation denominator is clamped (see Attenuation). Allocation-free.
glm::vec3 Shade(const ShadingPoint& p, const Material& m, std::span<const Light> lights,
                glm::vec3 ambient);

/// A light with its per-light constants worked out once (unit direction, cone cosines), so the
/// per-sample loop does no trigonometry. Build with PrepareLight; read-only afterwards.
struct PreparedLight {
  LightType type = LightType::Point;
  glm::vec3 intensity{0.0f};  ///< Ii; zero for a light that can never contribute
  glm::vec3 position{0.0f};   ///< point and spot
  glm::vec3 axis{0.0f};       ///< unit direction of travel (directional, spot); 0 if none
  glm::vec3 attenuation{1.0f, 0.0f, 0.0f};
  float cosOuter = -2.0f;  ///< spot: cos(coneAngle)
  float cosInner = -2.0f;  ///< spot: cos(max(0, coneAngle − coneDelta))
  float exponent = 0.0f;   ///< spot
};

/// The prepared form of `light`; Shade over prepared lights equals Shade over the originals.
PreparedLight PrepareLight(const Light& light);

/// Shade over prepared lights: the per-sample fast path for a renderer, which prepares its
/// scene's lights once per frame. Same result as the Light overload (which prepares on the fly).
glm::vec3 Shade(const ShadingPoint& p, const Material& m, std::span<const PreparedLight> lights,
                glm::vec3 ambient);

/// Smallest attenuation denominator a + b·q + c·q² that Shade uses: anything smaller (zero,
/// negative, NaN) is raised to it, so f_att ≤ 1e6 and stays finite. It only bites in the
/// pure inverse-square case (a = 0) within 1e-3 units of the light, or for attenuation
/// coefficients the scene reader rejects.
inline constexpr float kMinAttenuationDenominator = 1e-6f;

/// Distance attenuation f_att(q) = 1/(a + b·q + c·q²), abc = (a,b,c), with the guard above.
float Attenuation(glm::vec3 abc, float q);

/// True if f_att's denominator a + b·q + c·q² is positive for every q ≥ 0 (what the scene reader
/// requires): a > 0 and, on q > 0, either b ≥ 0 and c ≥ 0, or the quadratic has no root there.
bool AttenuationValid(glm::vec3 abc);

/// RenderMan-style spot factor for a unit vector `toPoint` from the light toward the surface:
/// smoothstep(cos(coneAngle), cos(coneAngle − coneDelta), cosθ) · cosθ^exponent with
/// cosθ = toPoint · normalize(direction). 0 outside the cone and for a zero direction; a
/// coneDelta of 0 gives a hard edge. Angles in degrees.
float SpotFactor(const Light& light, glm::vec3 toPoint);

}  // namespace patchlight
