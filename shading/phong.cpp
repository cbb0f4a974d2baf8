// The Phong illumination model (see phong.h for the formula and its symbols).
//
// Shade runs once per visible sample, tens of millions of times per image, so it does no
// allocation, no virtual call and no string work. Both overloads share one per-light term
// (LightTerm) over a PreparedLight; preparing a spot costs two cosines, which the
// PreparedLight overload pays once per frame instead of once per sample.

#include "shading/phong.h"

#include "shading/phong_batch.h"

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include <algorithm>
#include <cmath>

namespace patchlight {
namespace {

// Hermite smoothstep (RenderMan / GLSL): 0 below e0, 1 at or above e1, 3t² − 2t³ between.
// Written with the two comparisons first so e0 == e1 is a hard step, never a division by zero.
float Smoothstep(float e0, float e1, float x) {
  if (x <= e0) return 0.0f;
  if (x >= e1) return 1.0f;
  const float t = (x - e0) / (e1 - e0);
  return t * t * (3.0f - 2.0f * t);
}

}  // namespace

float Attenuation(glm::vec3 abc, float q) {
  // f_att(q) = 1/(a + b·q + c·q²), Horner form; the negated comparison also catches NaN.
  float denom = abc.x + q * (abc.y + q * abc.z);
  if (!(denom >= kMinAttenuationDenominator)) denom = kMinAttenuationDenominator;
  return 1.0f / denom;
}

bool AttenuationValid(glm::vec3 abc) {
  const float a = abc.x, b = abc.y, c = abc.z;
  if (!std::isfinite(a) || !std::isfinite(b) || !std::isfinite(c)) return false;
  // d(0) = a must be positive.
  if (!(a > 0.0f)) return false;
  // A negative q² term eventually wins; a negative slope with no q² term too.
  if (c < 0.0f) return false;
  if (b >= 0.0f) return true;
  if (c == 0.0f) return false;
  // b < 0 < c: the minimum over q > 0 is at q* = −b/(2c), d(q*) = a − b²/(4c) > 0 ⇔ b² < 4ac.
  // Computed in double so the boundary case is not decided by float rounding.
  return double(b) * double(b) < 4.0 * double(a) * double(c);
}

PreparedLight PrepareLight(const Light& light) {
  PreparedLight prepared{.type = light.type,
                         .intensity = light.intensity,
                         .position = light.position,
                         .attenuation = light.attenuation,
                         .exponent = light.exponent};
  if (light.type == LightType::Point) return prepared;
  const float dirLength = glm::length(light.direction);
  if (!(dirLength > 0.0f)) {
    // No direction: the light can never contribute (a cosθ above 1 is never reached).
    prepared.intensity = glm::vec3(0.0f);
    prepared.cosOuter = prepared.cosInner = 2.0f;
    return prepared;
  }
  prepared.axis = light.direction / dirLength;
  if (light.type == LightType::Spot) {
    // Smooth edge from the cone's edge (angle) to angle − delta, full strength inside.
    prepared.cosOuter = std::cos(glm::radians(light.coneAngle));
    prepared.cosInner = std::cos(glm::radians(std::max(0.0f, light.coneAngle - light.coneDelta)));
  }
  return prepared;
}

namespace {

// s = smoothstep(cos(angle), cos(angle − delta), cosθ) · cosθ^exponent, RenderMan's spotlight,
// with cosθ = toPoint · axis.
inline float PreparedSpotFactor(const PreparedLight& light, glm::vec3 toPoint) {
  const float cosTheta = glm::dot(toPoint, light.axis);
  const float edge = Smoothstep(light.cosOuter, light.cosInner, cosTheta);
  if (edge <= 0.0f || light.exponent == 0.0f) return edge;
  // cosθ > 0 whenever the cone is under 90°; clamped so a wider cone never takes a fractional
  // power of a negative number.
  return edge * std::pow(std::max(0.0f, cosTheta), light.exponent);
}

// One light's term: f_att(q) · s · Ii ⊙ (kd·C·max(0, L·N) + ks·S·spec), given kd·C and ks·S.
inline glm::vec3 LightTerm(const ShadingPoint& p, const Material& m, glm::vec3 diffuseColor,
                           glm::vec3 specularColor, const PreparedLight& light) {
  glm::vec3 L;         // unit vector from the point toward the light
  float scale = 1.0f;  // f_att(q) · s

  if (light.type == LightType::Directional) {
    // The light travels along its axis, so it comes from −axis; no attenuation.
    L = -light.axis;
  } else {
    const glm::vec3 toLight = light.position - p.P;
    const float q = glm::length(toLight);
    if (!(q > kMinLightDistance)) return glm::vec3(0.0f);
    L = toLight / q;
    scale = Attenuation(light.attenuation, q);
    if (light.type == LightType::Spot) {
      scale *= PreparedSpotFactor(light, -L);
      if (scale <= 0.0f) return glm::vec3(0.0f);
    }
  }

  // Lambert: max(0, L·N). Where L·N ≤ 0 the light is behind the surface: no diffuse and, by
  // the model's rule, no specular either.
  const float LdotN = glm::dot(L, p.N);
  if (!(LdotN > 0.0f)) return glm::vec3(0.0f);

  // Specular: Phong max(0, R·V)^n with R = 2(L·N)N − L, or Blinn max(0, N·H)^n with
  // H = (L+V)/|L+V|.
  float spec = 0.0f;
  if (m.ks == 0.0f) {
    // Matte: skip the power, it would be multiplied by zero.
  } else if (m.specular == SpecularModel::Phong) {
    const glm::vec3 R = 2.0f * LdotN * p.N - L;
    spec = std::pow(std::max(0.0f, glm::dot(R, p.V)), m.n);
  } else {
    const glm::vec3 H = L + p.V;
    const float hLength = glm::length(H);
    if (hLength > 0.0f) spec = std::pow(std::max(0.0f, glm::dot(p.N, H) / hLength), m.n);
  }

  return scale * light.intensity * (diffuseColor * LdotN + specularColor * spec);
}

}  // namespace

float SpotFactor(const Light& light, glm::vec3 toPoint) {
  return PreparedSpotFactor(PrepareLight(light), toPoint);
}

glm::vec3 Shade(const ShadingPoint& p, const Material& m, std::span<const PreparedLight> lights,
                glm::vec3 ambient) {
  // Ambient: ka·C⊙Ia, then one term per light.
  glm::vec3 result = m.ka * m.color * ambient;
  const glm::vec3 diffuseColor = m.kd * m.color;           // kd·C
  const glm::vec3 specularColor = m.ks * m.specularColor;  // ks·S
  for (const PreparedLight& light : lights) {
    result += LightTerm(p, m, diffuseColor, specularColor, light);
  }
  return result;
}

glm::vec3 Shade(const ShadingPoint& p, const Material& m, std::span<const Light> lights,
                glm::vec3 ambient) {
  // The same sum, each light prepared on the fly (a spot pays two cosines per call).
  glm::vec3 result = m.ka * m.color * ambient;
  const glm::vec3 diffuseColor = m.kd * m.color;
  const glm::vec3 specularColor = m.ks * m.specularColor;
  for (const Light& light : lights) {
    result += LightTerm(p, m, diffuseColor, specularColor, PrepareLight(light));
  }
  return result;
}

}  // namespace patchlight
