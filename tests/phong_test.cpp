// Tests of the Phong illumination model (shading/phong.h) and the material presets.
//
// Every expected value is worked out by hand in the comment above it. The geometry is the plane
// z = 0 at the origin, N = +z, unless a test says otherwise.
//
// Tolerance: kTol = 1e-5 absolute on values of magnitude ≤ 2. Float rounding over ~40 flops plus
// one powf/cosf (each ≤ a few ulps) stays below ~50 ulps ≈ 1e-5 at that magnitude.

#include "shading/phong.h"
#include "shading/materials.h"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <cmath>
#include <random>
#include <vector>

namespace patchlight {
namespace {

constexpr float kTol = 1e-5f;

// `{}` alone would be ambiguous between the Light and PreparedLight overloads.
constexpr std::span<const Light> kNoLights{};

void ExpectColor(glm::vec3 actual, glm::vec3 expected, float tol = kTol) {
  EXPECT_NEAR(actual.r, expected.r, tol) << "red";
  EXPECT_NEAR(actual.g, expected.g, tol) << "green";
  EXPECT_NEAR(actual.b, expected.b, tol) << "blue";
}

// C = (1, 0.5, 0.25), a different value per channel so a channel mix-up shows.
Material TestMaterial(float ka, float kd, float ks) {
  return Material{.name = "test",
                  .color = {1.0f, 0.5f, 0.25f},
                  .ka = ka,
                  .kd = kd,
                  .ks = ks,
                  .n = 10.0f,
                  .specular = SpecularModel::Phong,
                  .specularColor = {1.0f, 1.0f, 1.0f}};
}

// A directional light travelling along (0,−1,−1): L = (0,1,1)/√2, 45° from N toward +y.
Light Sun(glm::vec3 intensity) {
  return Light{.type = LightType::Directional, .intensity = intensity, .direction = {0, -1, -1}};
}

// The eye 30° from N toward −y: V = (0, −sin30°, cos30°) = (0, −0.5, 0.8660254).
constexpr glm::vec3 kV30{0.0f, -0.5f, 0.8660254f};

ShadingPoint PlanePoint(glm::vec3 V = kV30) {
  return ShadingPoint{.P = {0, 0, 0}, .N = {0, 0, 1}, .V = glm::normalize(V)};
}

TEST(PhongShade, AmbientAlone) {
  // No lights. ka·C⊙Ia = 0.2·(1, 0.5, 0.25)⊙(1, 0.5, 2) = 0.2·(1, 0.25, 0.5) = (0.2, 0.05, 0.1).
  const Material m = TestMaterial(0.2f, 0.6f, 0.4f);
  ExpectColor(Shade(PlanePoint(), m, kNoLights, {1.0f, 0.5f, 2.0f}), {0.2f, 0.05f, 0.1f});
}

TEST(PhongShade, DiffuseAlone) {
  // ka = ks = 0. L·N = 1/√2. kd·C⊙Ii·(L·N) = 0.6·(1,0.5,0.25)⊙(2,1,1)·0.7071068
  //   = 0.6·(2, 0.5, 0.25)·0.7071068 = (0.8485281, 0.2121320, 0.1060660).
  const Material m = TestMaterial(0.0f, 0.6f, 0.0f);
  const Light lights[] = {Sun({2, 1, 1})};
  ExpectColor(Shade(PlanePoint(), m, lights, glm::vec3(1)), {0.8485281f, 0.2121320f, 0.1060660f});
}

TEST(PhongShade, DiffuseDoesNotDependOnTheEye) {
  // Lambert has no V: the same point seen from straight above and from 60° off gives the same
  // diffuse value (0.6·(1,0.5,0.25)·(L·N = 1/√2) with a white light).
  const Material m = TestMaterial(0.0f, 0.6f, 0.0f);
  const Light lights[] = {Sun({1, 1, 1})};
  const glm::vec3 expected{0.4242641f, 0.2121320f, 0.1060660f};
  ExpectColor(Shade(PlanePoint({0, 0, 1}), m, lights, glm::vec3(0)), expected);
  ExpectColor(Shade(PlanePoint({0.8660254f, 0, 0.5f}), m, lights, glm::vec3(0)), expected);
}

TEST(PhongShade, SpecularPhongAlone) {
  // ka = kd = 0, ks = 0.4, S = white, n = 10. R = 2(L·N)N − L = (0,−1,1)/√2, 45° toward −y.
  // V is 30° toward −y, so R·V = cos 15° = 0.9659258 and spec = cos(15°)^10 = 0.7070299.
  // ks·S⊙Ii·spec with Ii = (1, 2, 0.5): 0.4·0.7070299·(1, 2, 0.5) = (0.2828120, 0.5656239,
  // 0.1414060).
  const Material m = TestMaterial(0.0f, 0.0f, 0.4f);
  const Light lights[] = {Sun({1, 2, 0.5f})};
  ExpectColor(Shade(PlanePoint(), m, lights, glm::vec3(1)), {0.2828120f, 0.5656239f, 0.1414060f});
}

TEST(PhongShade, SpecularBlinnAlone) {
  // Same set-up with Blinn. H = (L+V)/|L+V| bisects L (45° toward +y) and V (30° toward −y):
  // 7.5° from N toward +y, N·H = cos 7.5° = 0.9914449, spec = 0.9914449^10 = 0.9176682.
  // 0.4·0.9176682·(1, 2, 0.5) = (0.3670673, 0.7341345, 0.1835336).
  Material m = TestMaterial(0.0f, 0.0f, 0.4f);
  m.specular = SpecularModel::Blinn;
  const Light lights[] = {Sun({1, 2, 0.5f})};
  ExpectColor(Shade(PlanePoint(), m, lights, glm::vec3(1)), {0.3670673f, 0.7341345f, 0.1835336f});
}

TEST(PhongShade, SpecularPeaksAtTheMirrorDirection) {
  // V = R = (0,−1,1)/√2: R·V = 1, spec = 1 for any n. ks·S·Ii = 0.4·(1,1,1).
  const Material m = TestMaterial(0.0f, 0.0f, 0.4f);
  const Light lights[] = {Sun({1, 1, 1})};
  ExpectColor(Shade(PlanePoint({0, -1, 1}), m, lights, glm::vec3(0)), {0.4f, 0.4f, 0.4f});
}

TEST(PhongShade, TermsSum) {
  // ka = 0.2, kd = 0.6, ks = 0.4, Ia = (1, 0.5, 2), one sun with Ii = (2, 1, 1), V at 30°:
  //   ambient  (0.2, 0.05, 0.1)                                     (AmbientAlone)
  //   diffuse  (0.8485281, 0.2121320, 0.1060660)                    (DiffuseAlone)
  //   specular 0.4·0.7070299·(2, 1, 1) = (0.5656239, 0.2828120, 0.2828120)
  //   sum      (1.6141520, 0.5449440, 0.4888780)
  const Material m = TestMaterial(0.2f, 0.6f, 0.4f);
  const Light lights[] = {Sun({2, 1, 1})};
  ExpectColor(Shade(PlanePoint(), m, lights, {1.0f, 0.5f, 2.0f}),
              {1.6141520f, 0.5449440f, 0.4888780f});
}

TEST(PhongShade, ColourProductsPerChannel) {
  // A red material under a green light has no diffuse at all: C⊙Ii = (1,0,0)⊙(0,1,0) = 0.
  // Its specular colour is blue, so the highlight is blue only: ks·S⊙Ii·spec with Ii = white,
  // V = R (spec = 1): 0.5·(0,0,1) = (0,0,0.5). Under the green light S⊙Ii = 0 as well.
  Material m{.color = {1, 0, 0},
             .ka = 0.0f,
             .kd = 1.0f,
             .ks = 0.5f,
             .n = 5.0f,
             .specularColor = {0, 0, 1}};
  const ShadingPoint p = PlanePoint({0, -1, 1});
  const Light green[] = {Sun({0, 1, 0})};
  ExpectColor(Shade(p, m, green, glm::vec3(0)), {0, 0, 0});
  // White light, V = R: diffuse kd·C·(L·N) = (0.7071068, 0, 0), specular (0, 0, 0.5).
  const Light white[] = {Sun({1, 1, 1})};
  ExpectColor(Shade(p, m, white, glm::vec3(0)), {0.7071068f, 0.0f, 0.5f});
  // Ambient: ka·C⊙Ia with a cyan ambient is black for a red material.
  m.ka = 1.0f;
  ExpectColor(Shade(p, m, kNoLights, {0, 1, 1}), {0, 0, 0});
}

TEST(PhongShade, NoSpecularWhereLightIsBehind) {
  // L = normalize(0, 1, −0.1): L·N = −0.0995 < 0, the light is just below the horizon.
  const Light lights[] = {Light{.type = LightType::Directional, .direction = {0, -1, 0.1f}}};
  Material m = TestMaterial(0.0f, 0.6f, 1.0f);
  m.n = 1.0f;
  // Phong: R = 2(L·N)N − L = (0, −0.995, −0.0995), and V = normalize(0, −1, 0.05) has
  // R·V = 0.99 > 0, so a careless implementation would light it. The model says no diffuse and
  // no specular: exactly zero.
  EXPECT_EQ(Shade(PlanePoint({0, -1, 0.05f}), m, lights, glm::vec3(0)), glm::vec3(0.0f));
  // Blinn: with V = N, H ∝ L + V = (0, 0.995, 0.9005) has N·H > 0; still nothing.
  m.specular = SpecularModel::Blinn;
  EXPECT_EQ(Shade(PlanePoint({0, 0, 1}), m, lights, glm::vec3(0)), glm::vec3(0.0f));
  // Grazing, L·N = 0 exactly: also nothing.
  const Light grazing[] = {Light{.type = LightType::Directional, .direction = {0, -1, 0}}};
  EXPECT_EQ(Shade(PlanePoint({0, 0, 1}), m, grazing, glm::vec3(0)), glm::vec3(0.0f));
}

TEST(PhongShade, AttenuationAtKnownDistances) {
  // f_att(q) = 1/(a + b·q + c·q²) with (a,b,c) = (1, 0.5, 0.25):
  //   q = 0: 1/1 = 1;  q = 2: 1/(1 + 1 + 1) = 1/3;  q = 4: 1/(1 + 2 + 4) = 1/7.
  const glm::vec3 abc{1.0f, 0.5f, 0.25f};
  EXPECT_NEAR(Attenuation(abc, 0.0f), 1.0f, kTol);
  EXPECT_NEAR(Attenuation(abc, 2.0f), 1.0f / 3.0f, kTol);
  EXPECT_NEAR(Attenuation(abc, 4.0f), 1.0f / 7.0f, kTol);
  // Default (1,0,0): none at any distance.
  EXPECT_EQ(Attenuation({1, 0, 0}, 123.0f), 1.0f);

  // Through Shade: a point light 2 above the point, L = N, L·N = 1, diffuse only, Ii = white:
  //   kd·C·f_att(2) = 0.6·(1, 0.5, 0.25)/3 = (0.2, 0.1, 0.05).
  const Material m = TestMaterial(0.0f, 0.6f, 0.0f);
  const Light lights[] = {
      Light{.type = LightType::Point, .position = {0, 0, 2}, .attenuation = abc}};
  ExpectColor(Shade(PlanePoint(), m, lights, glm::vec3(0)), {0.2f, 0.1f, 0.05f});
  // Directional lights ignore attenuation: a sun with the same (a,b,c) gives
  // 0.6·(1,0.5,0.25)·(L·N = 1/√2) = (0.4242641, 0.2121320, 0.1060660).
  Light sun = Sun({1, 1, 1});
  sun.attenuation = abc;
  const Light suns[] = {sun};
  ExpectColor(Shade(PlanePoint(), m, suns, glm::vec3(0)), {0.4242641f, 0.2121320f, 0.1060660f});
}

TEST(PhongShade, AttenuationGuardKeepsResultsFinite) {
  // Pure inverse square (0,0,1) at q = 0 has a zero denominator; negative a is invalid input.
  // Both are raised to kMinAttenuationDenominator: f_att = 1e6, finite.
  EXPECT_FLOAT_EQ(Attenuation({0, 0, 1}, 0.0f), 1.0f / kMinAttenuationDenominator);
  EXPECT_FLOAT_EQ(Attenuation({-1, 0, 0}, 5.0f), 1.0f / kMinAttenuationDenominator);
  EXPECT_FLOAT_EQ(Attenuation({0, 0, 1}, NAN), 1.0f / kMinAttenuationDenominator);
  // Inverse square away from the light is untouched: q = 0.5 → 1/0.25 = 4.
  EXPECT_NEAR(Attenuation({0, 0, 1}, 0.5f), 4.0f, kTol);

  // A light exactly at the shaded point has no direction: it contributes nothing (and no NaN).
  const Material m = TestMaterial(0.1f, 0.6f, 0.4f);
  const Light atPoint[] = {Light{.type = LightType::Point, .position = {0, 0, 0}}};
  ExpectColor(Shade(PlanePoint(), m, atPoint, glm::vec3(1)), {0.1f, 0.05f, 0.025f});
  // A zero-direction sun and a zero-axis spot contribute nothing either.
  const Light zero[] = {
      Light{.type = LightType::Directional, .direction = {0, 0, 0}},
      Light{.type = LightType::Spot, .position = {0, 0, 1}, .direction = {0, 0, 0}}};
  ExpectColor(Shade(PlanePoint(), m, zero, glm::vec3(1)), {0.1f, 0.05f, 0.025f});
  // Even with a cone wider than 90°, where cosθ = 0 would otherwise be inside the cone.
  const Light wide[] = {Light{
      .type = LightType::Spot, .position = {0, 0, 1}, .direction = {0, 0, 0}, .coneAngle = 120.0f}};
  ExpectColor(Shade(PlanePoint(), m, wide, glm::vec3(1)), {0.1f, 0.05f, 0.025f});
}

TEST(PhongShade, AttenuationValidity) {
  EXPECT_TRUE(AttenuationValid({1, 0, 0}));
  EXPECT_TRUE(AttenuationValid({0.5f, 0.1f, 0.01f}));
  // b < 0 but b² < 4ac: 1 − q + q² has its minimum 0.75 at q = 0.5.
  EXPECT_TRUE(AttenuationValid({1, -1, 1}));
  // 1 − 2q + q² = (1 − q)², zero at q = 1.
  EXPECT_FALSE(AttenuationValid({1, -2, 1}));
  EXPECT_FALSE(AttenuationValid({0, 0, 1}));       // zero at q = 0
  EXPECT_FALSE(AttenuationValid({-1, 0, 0}));      // negative everywhere
  EXPECT_FALSE(AttenuationValid({1, -0.1f, 0}));   // 1 − 0.1q is zero at q = 10
  EXPECT_FALSE(AttenuationValid({1, 0, -0.01f}));  // 1 − 0.01q² is zero at q = 10
  EXPECT_FALSE(AttenuationValid({1, NAN, 0}));
}

// A spot 2 above the origin pointing straight down, cone 30°, band 10° (full strength inside
// 20°), exponent 2. A point (x, 0, 0) on the plane sees it at θ = atan(x/2) off the axis, with
// L·N = cos θ and no attenuation. Diffuse only: I = kd·C·s·cosθ with kd = 1, C = white.
Light TestSpot() {
  return Light{.type = LightType::Spot,
               .position = {0, 0, 2},
               .direction = {0, 0, -1},
               .coneAngle = 30.0f,
               .coneDelta = 10.0f,
               .exponent = 2.0f};
}

glm::vec3 ShadeUnderSpot(float thetaDegrees) {
  const float x = 2.0f * std::tan(thetaDegrees * 3.14159265f / 180.0f);
  const ShadingPoint p{.P = {x, 0, 0}, .N = {0, 0, 1}, .V = {0, 0, 1}};
  const Material m{.color = {1, 1, 1}, .ka = 0.0f, .kd = 1.0f, .ks = 0.0f};
  const Light lights[] = {TestSpot()};
  return Shade(p, m, lights, glm::vec3(0));
}

TEST(PhongShade, SpotInsideTheCone) {
  // θ = 10° < 20°: smoothstep = 1, s = cos²10° = 0.9698463; I = s·cos10° = 0.9551122.
  EXPECT_NEAR(SpotFactor(TestSpot(), glm::normalize(glm::vec3(0.3526540f, 0, -2))), 0.9698463f,
              kTol);
  ExpectColor(ShadeUnderSpot(10.0f), glm::vec3(0.9551122f));
}

TEST(PhongShade, SpotInTheFalloffBand) {
  // θ = 25°: cos25° = 0.9063078, between cos30° = 0.8660254 and cos20° = 0.9396926:
  // t = (0.9063078 − 0.8660254)/(0.9396926 − 0.8660254) = 0.5468156,
  // smoothstep = t²(3 − 2t) = 0.5700, s = 0.5700·cos²25° = 0.4682094; I = s·cos25° = 0.4243418.
  ExpectColor(ShadeUnderSpot(25.0f), glm::vec3(0.4243418f));
}

TEST(PhongShade, SpotOutsideTheCone) {
  // θ = 35° > 30°: nothing. Also a point behind the light (cosθ < 0).
  EXPECT_EQ(ShadeUnderSpot(35.0f), glm::vec3(0.0f));
  EXPECT_EQ(SpotFactor(TestSpot(), {0, 0, 1}), 0.0f);
}

TEST(PhongShade, SpotWithZeroDeltaHasAHardEdge) {
  // coneDelta = 0, exponent 0: s = 1 at 29.9°, 0 at 30.1°.
  Light spot = TestSpot();
  spot.coneDelta = 0.0f;
  spot.exponent = 0.0f;
  auto dirAt = [](float deg) {
    const float r = deg * 3.14159265f / 180.0f;
    return glm::vec3(std::sin(r), 0.0f, -std::cos(r));
  };
  EXPECT_EQ(SpotFactor(spot, dirAt(29.9f)), 1.0f);
  EXPECT_EQ(SpotFactor(spot, dirAt(30.1f)), 0.0f);
}

TEST(PhongShade, SpotAttenuates) {
  // Straight below the spot (θ = 0, s = 1), q = 2, attenuation (1, 0.5, 0.25): f_att = 1/3.
  Light spot = TestSpot();
  spot.attenuation = {1.0f, 0.5f, 0.25f};
  const Light lights[] = {spot};
  const Material m{.color = {1, 1, 1}, .ka = 0.0f, .kd = 1.0f, .ks = 0.0f};
  ExpectColor(Shade(PlanePoint({0, 0, 1}), m, lights, glm::vec3(0)), glm::vec3(1.0f / 3.0f));
}

TEST(PhongShade, TwoLightsSum) {
  // The sun of DiffuseAlone, (0.8485281, 0.2121320, 0.1060660), plus a point light straight
  // above (L·N = 1) with Ii = (0, 1, 2): 0.6·(1,0.5,0.25)⊙(0,1,2) = (0, 0.3, 0.3).
  // Sum: (0.8485281, 0.5121320, 0.4060660).
  const Material m = TestMaterial(0.0f, 0.6f, 0.0f);
  const Light lights[] = {
      Sun({2, 1, 1}),
      Light{.type = LightType::Point, .intensity = {0, 1, 2}, .position = {0, 0, 5}}};
  ExpectColor(Shade(PlanePoint(), m, lights, glm::vec3(0)), {0.8485281f, 0.5121320f, 0.4060660f});
  // And in general: Shade over both lights = Shade over each, minus the ambient counted twice.
  const Material full = TestMaterial(0.2f, 0.6f, 0.4f);
  const glm::vec3 ia{1.0f, 0.5f, 2.0f};
  const glm::vec3 both = Shade(PlanePoint(), full, lights, ia);
  const glm::vec3 first = Shade(PlanePoint(), full, std::span(lights, 1), ia);
  const glm::vec3 second = Shade(PlanePoint(), full, std::span(lights + 1, 1), ia);
  const glm::vec3 ambient = Shade(PlanePoint(), full, kNoLights, ia);
  ExpectColor(both, first + second - ambient);
}

TEST(PhongShade, RandomInputsStayFiniteAndBounded) {
  // Property: for unit N, V and any lights, every channel is finite, ≥ 0 and at most
  // ka·C·Ia + Σ f_att·s·Ii·(kd·C + ks·S) (each cosine and spec ≤ 1). With attenuation
  // (1, b, c), b, c ≥ 0, f_att ≤ 1 and s ≤ 1, so the bound is ka·C·Ia + Σ Ii·(kd·C + ks·S).
  std::mt19937 rng(20261213);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  std::uniform_real_distribution<float> sym(-1.0f, 1.0f);
  auto unit = [&] {
    glm::vec3 v;
    do v = {sym(rng), sym(rng), sym(rng)};
    while (glm::dot(v, v) < 1e-3f || glm::dot(v, v) > 1.0f);
    return glm::normalize(v);
  };
  auto colour = [&] { return glm::vec3(u01(rng), u01(rng), u01(rng)); };
  for (int iter = 0; iter < 2000; ++iter) {
    const Material m{.color = colour(),
                     .ka = u01(rng),
                     .kd = u01(rng),
                     .ks = u01(rng),
                     .n = 200.0f * u01(rng),
                     .specular = (iter % 2) ? SpecularModel::Blinn : SpecularModel::Phong,
                     .specularColor = colour()};
    std::vector<Light> lights;
    glm::vec3 bound = m.ka * m.color;  // Ia = white below
    for (int k = 0; k < 3; ++k) {
      Light l{.type = LightType(iter % 3 == k ? 2 : k),
              .intensity = 2.0f * colour(),
              .position = 3.0f * glm::vec3(sym(rng), sym(rng), sym(rng)),
              .direction = unit(),
              .attenuation = {1.0f, u01(rng), u01(rng)},
              .coneAngle = 1.0f + 89.0f * u01(rng),
              .coneDelta = 30.0f * u01(rng),
              .exponent = 10.0f * u01(rng)};
      lights.push_back(l);
      bound += l.intensity * (m.kd * m.color + m.ks * m.specularColor);
    }
    const ShadingPoint p{.P = glm::vec3(sym(rng), sym(rng), sym(rng)), .N = unit(), .V = unit()};
    const glm::vec3 c = Shade(p, m, lights, glm::vec3(1.0f));
    // The prepared fast path is the same computation: bit-identical.
    std::vector<PreparedLight> prepared;
    for (const Light& l : lights) prepared.push_back(PrepareLight(l));
    ASSERT_EQ(Shade(p, m, prepared, glm::vec3(1.0f)), c) << "iter " << iter;
    for (int ch = 0; ch < 3; ++ch) {
      ASSERT_TRUE(std::isfinite(c[ch])) << "iter " << iter;
      ASSERT_GE(c[ch], 0.0f) << "iter " << iter;
      // 1e-5 relative slack: float rounding in the sum of ≤ 3 lights.
      ASSERT_LE(c[ch], bound[ch] * (1.0f + 1e-5f)) << "iter " << iter << " channel " << ch;
    }
  }
}

TEST(MaterialPresets, EveryNameIsFoundAndShowsTheExponentPoint) {
  for (std::string_view name : MaterialPresetNames()) {
    const std::optional<Material> m = FindMaterialPreset(name);
    ASSERT_TRUE(m.has_value()) << name;
    EXPECT_EQ(m->name, name);
    EXPECT_GE(m->n, 0.0f);
  }
  EXPECT_EQ(MaterialPresetNames().size(), 4u);
  EXPECT_FALSE(FindMaterialPreset("unobtainium").has_value());

  const Material metal = *FindMaterialPreset("metal");
  const Material plastic = *FindMaterialPreset("plastic");
  const Material paper = *FindMaterialPreset("paper");
  const Material matte = *FindMaterialPreset("matte");
  // The exponent orders the highlight's sharpness: metal ≫ plastic ≫ paper; matte has none.
  EXPECT_GT(metal.n, plastic.n);
  EXPECT_GT(plastic.n, paper.n);
  EXPECT_EQ(matte.ks, 0.0f);
  // Metal's highlight is coloured (not grey); plastic's is white.
  EXPECT_NE(metal.specularColor.r, metal.specularColor.b);
  EXPECT_EQ(plastic.specularColor, glm::vec3(1.0f));
  // plastic is the default Material.
  const Material def;
  EXPECT_EQ(plastic.color, def.color);
  EXPECT_EQ(plastic.ka, def.ka);
  EXPECT_EQ(plastic.kd, def.kd);
  EXPECT_EQ(plastic.ks, def.ks);
  EXPECT_EQ(plastic.n, def.n);
}

TEST(MaterialPresets, HighlightWidthFollowsTheExponent) {
  // 20° off the mirror direction, spec = cos(20°)^n: metal (n = 200) ≈ 4e-6, plastic (40)
  // ≈ 0.083, paper (3) ≈ 0.83. Checked as an ordering of the specular term alone.
  auto specOnly = [](Material m) {
    m.ka = 0.0f;
    m.kd = 0.0f;
    m.ks = 1.0f;
    m.specularColor = glm::vec3(1.0f);
    const Light lights[] = {Sun({1, 1, 1})};
    // R at 45° toward −y; V at 65° toward −y: 20° apart.
    const float r = 65.0f * 3.14159265f / 180.0f;
    return Shade(PlanePoint({0, -std::sin(r), std::cos(r)}), m, lights, glm::vec3(0)).g;
  };
  const float metal = specOnly(*FindMaterialPreset("metal"));
  const float plastic = specOnly(*FindMaterialPreset("plastic"));
  const float paper = specOnly(*FindMaterialPreset("paper"));
  EXPECT_LT(metal, 1e-4f);
  EXPECT_NEAR(plastic, std::pow(std::cos(20.0f * 3.14159265f / 180.0f), 40.0f), kTol);
  EXPECT_GT(paper, 0.8f);
}

}  // namespace
}  // namespace patchlight
