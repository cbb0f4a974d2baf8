// The batched Phong model (shading/phong_batch.h) against the scalar Shade, on every
// instruction set this build has a kernel for and this CPU runs, each forced in turn.
//
// Bounds, from phong_batch.h:
//  - the vector power: |pow − x^n| ≤ x^n·(3.7e-7·|n·ln x| + 1.2e-7), against x^n in double,
//    plus the one rounding of a result below float's normal range into the subnormals;
//  - every target computes the same bits (the power included), so the batch does not depend
//    on the CPU;
//  - with no power to take (ks = 0 and no spot exponent) the batch repeats Shade's operations in
//    Shade's order: equal bit for bit;
//  - otherwise, per channel c, |batch − Shade| ≤ Σ_lights kShadeBatchPowError·f_max·Ii,c·
//    (ks·S_c + [spot exponent]·(kd·C_c + ks·S_c)), f_max = 1 here (attenuation a = 1, b, c ≥ 0),
//    plus 8 float ulps of the value for the roundings after the two powers part (each later
//    multiply and add rounds its own, slightly different, operands).
#include "shading/phong_batch.h"

#include "shading/materials.h"
#include "tests/forced_target.h"

#include <gtest/gtest.h>
#include <hwy/targets.h>
#include <glm/geometric.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace patchlight {
namespace {

TEST(PhongBatchTest, PowerIsWithinItsBoundOnEveryTarget) {
  // x over [0, 1]: a uniform grid, a geometric one down to subnormals, and the ends.
  std::vector<float> x = {0.0f, 1.0f, std::numeric_limits<float>::denorm_min(), 1e-30f,
                          std::nextafter(1.0f, 0.0f)};
  for (int i = 0; i <= 20000; ++i) x.push_back(float(i) / 20000.0f);
  for (float v = 1.0f; v > 1e-38f; v *= 0.93f) x.push_back(v);
  for (float v = 1e-38f; v > 0.0f; v *= 0.5f) x.push_back(v);  // subnormal x
  // n = 1.3 takes x below ~1e-29 to subnormal results; 200 and 1000 take x near 0.6 and 0.9.
  const float exponents[] = {0.0f,  0.5f,  1.0f,   1.3f,    2.5f, 3.0f,
                             10.0f, 40.0f, 200.0f, 1000.0f, 1e5f};
  std::vector<float> out(x.size());
  for (std::int64_t target : detail::PhongBatchTargets()) {
    const ForcedTarget forced(target);
    const std::string name = detail::PhongBatchTargetName(target);
    ASSERT_EQ(detail::PhongBatchActiveTarget(), target) << name;
    int subnormalResults = 0;
    for (const float n : exponents) {
      detail::PowBatch(x.data(), x.size(), n, out.data());
      for (size_t k = 0; k < x.size(); ++k) {
        const double exact = std::pow(double(x[k]), double(n));
        const double y = x[k] > 0.0f ? std::abs(double(n) * std::log(double(x[k]))) : 0.0;
        // A result below float's normal range (2^-126) rounds once into the subnormals, by at
        // most half their step (2^-150) after the relative error: a whole step (2^-149,
        // denorm_min) is allowed, for the double roundings of this bound itself.
        const double bound = exact * (kPowRelativeErrorPerLog * y + kPowRelativeErrorExp) +
                             double(std::numeric_limits<float>::denorm_min());
        ASSERT_LE(std::abs(out[k] - exact), bound)
            << name << ": " << x[k] << "^" << n << " gave " << out[k] << ", exactly " << exact;
        // The absolute bound the colour bound is built on.
        ASSERT_LE(std::abs(out[k] - std::pow(x[k], n)), kShadeBatchPowError) << name;
        if (out[k] > 0.0f && out[k] < std::numeric_limits<float>::min()) ++subnormalResults;
      }
    }
    // The rounding into the subnormals was exercised.
    EXPECT_GT(subnormalResults, 100) << name;
  }
}

// Random shading points: P in a box around the lights, N a unit vector, V a unit vector on N's
// side (as the renderer passes them: N already faces the viewer), in the rows of phong_batch.h.
std::vector<ShadingPoint> RandomPoints(size_t count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> box(-3.0f, 3.0f), unit(-1.0f, 1.0f);
  auto direction = [&] {
    glm::vec3 v;
    do v = {unit(rng), unit(rng), unit(rng)};
    while (glm::length(v) < 0.1f || glm::length(v) > 1.0f);
    return glm::normalize(v);
  };
  std::vector<ShadingPoint> points;
  for (size_t k = 0; k < count; ++k) {
    ShadingPoint p{{box(rng), box(rng), box(rng)}, direction(), direction()};
    if (glm::dot(p.N, p.V) < 0.0f) p.N = -p.N;
    points.push_back(p);
  }
  // Sorted by the normal's direction, so that runs of neighbours (whole vector blocks) face
  // away from a light or its highlight together, as a pixel's samples do: the blocks a light
  // leaves dark, whose power ShadeBatch skips, are compared too.
  std::sort(points.begin(), points.end(), [](const ShadingPoint& a, const ShadingPoint& b) {
    return a.N.z + 0.5f * a.N.x < b.N.z + 0.5f * b.N.x;
  });
  // A point exactly at the point light below: no direction, no contribution.
  points[count / 2].P = {1.0f, 2.0f, 3.0f};
  return points;
}

std::vector<float> Rows(const std::vector<ShadingPoint>& points) {
  const size_t n = points.size();
  std::vector<float> rows(kShadingRows * n);
  for (size_t k = 0; k < n; ++k) {
    const ShadingPoint& p = points[k];
    const float values[kShadingRows] = {p.P.x, p.P.y, p.P.z, p.N.x, p.N.y,
                                        p.N.z, p.V.x, p.V.y, p.V.z};
    for (int c = 0; c < kShadingRows; ++c) rows[c * n + k] = values[c];
  }
  return rows;
}

std::vector<Light> TestLights(bool spotExponent) {
  std::vector<Light> lights;
  lights.push_back(Light{
      .type = LightType::Point, .intensity = {0.85f, 0.8f, 0.7f}, .position = {1.0f, 2.0f, 3.0f}});
  lights.push_back(Light{.type = LightType::Directional,
                         .intensity = {0.16f, 0.18f, 0.22f},
                         .direction = {-0.5f, 0.3f, -0.8f}});
  lights.push_back(Light{.type = LightType::Point,
                         .intensity = {1.0f, 0.5f, 0.25f},
                         .position = {-2.0f, 0.5f, 1.0f},
                         .attenuation = {1.0f, 0.2f, 0.05f}});
  lights.push_back(Light{.type = LightType::Spot,
                         .intensity = {0.6f, 0.7f, 0.9f},
                         .position = {0.0f, 0.0f, 5.0f},
                         .direction = {0.1f, 0.0f, -1.0f},
                         .coneAngle = 40.0f,
                         .coneDelta = 15.0f,
                         .exponent = spotExponent ? 8.0f : 0.0f});
  lights.push_back(Light{.type = LightType::Spot,
                         .intensity = {0.3f, 0.3f, 0.3f},
                         .position = {4.0f, -4.0f, 0.0f},
                         .direction = {-1.0f, 1.0f, 0.0f},
                         .coneAngle = 25.0f,
                         .coneDelta = 0.0f});                                         // a hard edge
  lights.push_back(Light{.type = LightType::Spot, .direction = {0.0f, 0.0f, 0.0f}});  // dark
  return lights;
}

std::vector<PreparedLight> Prepared(const std::vector<Light>& lights) {
  std::vector<PreparedLight> out;
  for (const Light& l : lights) out.push_back(PrepareLight(l));
  return out;
}

// Runs ShadeBatch over `points` on every target and compares with Shade; `exact` demands the
// same bits, otherwise the bound in the header comment.
void CompareWithShade(const Material& m, const std::vector<Light>& lights, bool exact) {
  const std::vector<ShadingPoint> points = RandomPoints(1001, 7);  // not a multiple of 16
  const size_t n = points.size();
  const std::vector<float> rows = Rows(points);
  const std::vector<PreparedLight> prepared = Prepared(lights);
  const glm::vec3 ambient{0.9f, 1.0f, 1.1f};
  // The per-channel bound of the powers (f_max = 1: every attenuation has a = 1, b, c ≥ 0).
  glm::vec3 powBound(0.0f);
  for (const Light& l : lights) {
    const glm::vec3 specular = m.ks != 0.0f ? m.ks * m.specularColor : glm::vec3(0.0f);
    const bool spot = l.type == LightType::Spot && l.exponent != 0.0f;
    const glm::vec3 spotPart = spot ? m.kd * m.color + m.ks * m.specularColor : glm::vec3(0.0f);
    powBound += float(kShadeBatchPowError) * l.intensity * (specular + spotPart);
  }
  std::vector<float> rgb(3 * n);
  for (std::int64_t target : detail::PhongBatchTargets()) {
    const ForcedTarget forced(target);
    const std::string name = detail::PhongBatchTargetName(target);
    ShadeBatch(rows.data(), n, n, m, prepared, ambient, rgb.data(), n);
    int lit = 0;
    for (size_t k = 0; k < n; ++k) {
      const glm::vec3 expected = Shade(points[k], m, prepared, ambient);
      if (expected != m.ka * m.color * ambient) ++lit;
      for (int c = 0; c < 3; ++c) {
        const float got = rgb[c * n + k];
        if (exact) {
          ASSERT_EQ(std::bit_cast<std::uint32_t>(got), std::bit_cast<std::uint32_t>(expected[c]))
              << name << " point " << k << " channel " << c << ": " << got << " vs " << expected[c];
        } else {
          const float bound = powBound[c] + 8.0f * 1.2e-7f * std::abs(expected[c]);
          ASSERT_LE(std::abs(got - expected[c]), bound)
              << name << " point " << k << " channel " << c << ": " << got << " vs " << expected[c];
        }
      }
    }
    // The comparison is not vacuous: most points see some light.
    EXPECT_GT(lit, int(n / 2)) << name;
  }
}

TEST(PhongBatchTest, WithoutPowersEveryTargetEqualsShadeBitForBit) {
  CompareWithShade(*FindMaterialPreset("matte"), TestLights(/*spotExponent=*/false), true);
}

TEST(PhongBatchTest, EveryTargetIsWithinTheBoundOfShade) {
  for (const char* preset : {"plastic", "metal", "paper"})
    CompareWithShade(*FindMaterialPreset(preset), TestLights(true), false);
  Material blinn = *FindMaterialPreset("plastic");
  blinn.specular = SpecularModel::Blinn;
  CompareWithShade(blinn, TestLights(true), false);
  Material sharp = *FindMaterialPreset("metal");
  sharp.n = 5000.0f;  // a highlight a few ulps wide: the power underflows almost everywhere
  CompareWithShade(sharp, TestLights(true), false);
  Material flat = *FindMaterialPreset("paper");
  flat.n = 0.0f;  // spec = x^0 = 1 wherever the light reaches (0^0 = 1 included)
  CompareWithShade(flat, TestLights(true), false);
}

TEST(PhongBatchTest, PowersItCannotTakeAreShadedByShade) {
  // A negative exponent (rejected by the readers, possible through the API) goes point by
  // point through Shade: the same bits.
  Material m = *FindMaterialPreset("plastic");
  m.n = -2.0f;
  CompareWithShade(m, TestLights(false), true);
  std::vector<Light> lights = TestLights(false);
  lights[3].exponent = std::numeric_limits<float>::quiet_NaN();
  CompareWithShade(*FindMaterialPreset("matte"), lights, true);
}

// The farm guarantee: a power and a whole batch come out the same bits whichever vector unit
// shades them (each target is forced in turn and compared with the first, bit for bit).
TEST(PhongBatchTest, EveryTargetGivesTheSameBits) {
  const std::vector<std::int64_t> targets = detail::PhongBatchTargets();
  // Every x86-64 build has at least SSE2-class and portable kernels; one target would compare
  // nothing.
  ASSERT_GE(targets.size(), 2u);

  // The power alone, over x in [0, 1] down to subnormals, slightly above 1 (a rounded R·V) and
  // beyond, with exponents whose results underflow, and n = 0.
  std::vector<float> x = {0.0f,
                          std::numeric_limits<float>::denorm_min(),
                          1e-40f,
                          1e-30f,
                          std::nextafter(1.0f, 2.0f),
                          1.5f,
                          3.0f,
                          1e10f};
  for (int i = 0; i <= 4099; ++i) x.push_back(float(i) / 4099.0f);  // not a multiple of 16
  for (float v = 1.0f; v > 1e-38f; v *= 0.9f) x.push_back(v);
  const float exponents[] = {0.0f, 0.7f, 1.3f, 8.0f, 37.25f, 300.0f, 1000.0f, 5000.0f};
  std::vector<std::vector<float>> powers;

  // Batches with powers in them: Phong and Blinn highlights (ks > 0, several n) and a spot
  // light with an exponent (TestLights(true)), over random points.
  const std::vector<ShadingPoint> points = RandomPoints(1001, 11);
  const size_t count = points.size();
  const std::vector<float> rows = Rows(points);
  const std::vector<PreparedLight> lights = Prepared(TestLights(true));
  std::vector<Material> materials;
  for (const char* preset : {"plastic", "metal", "paper"})
    materials.push_back(*FindMaterialPreset(preset));
  Material blinn = *FindMaterialPreset("plastic");
  blinn.specular = SpecularModel::Blinn;
  blinn.n = 37.25f;
  materials.push_back(blinn);
  Material sharp = *FindMaterialPreset("metal");
  sharp.n = 1000.0f;
  materials.push_back(sharp);
  std::vector<std::vector<float>> colours;

  for (size_t t = 0; t < targets.size(); ++t) {
    const ForcedTarget forced(targets[t]);
    const std::string name = detail::PhongBatchTargetName(targets[t]);
    ASSERT_EQ(detail::PhongBatchActiveTarget(), targets[t]) << name;
    std::vector<float> pow(x.size() * std::size(exponents));
    for (size_t i = 0; i < std::size(exponents); ++i)
      detail::PowBatch(x.data(), x.size(), exponents[i], pow.data() + i * x.size());
    std::vector<float> rgb(3 * count * materials.size());
    for (size_t i = 0; i < materials.size(); ++i)
      ShadeBatch(rows.data(), count, count, materials[i], lights, {0.9f, 1.0f, 1.1f},
                 rgb.data() + 3 * count * i, count);
    if (t == 0) {
      powers.push_back(pow);
      colours.push_back(rgb);
      continue;
    }
    const std::string first = detail::PhongBatchTargetName(targets[0]);
    for (size_t k = 0; k < pow.size(); ++k)
      ASSERT_EQ(std::bit_cast<std::uint32_t>(pow[k]), std::bit_cast<std::uint32_t>(powers[0][k]))
          << name << " vs " << first << ": " << x[k % x.size()] << "^" << exponents[k / x.size()]
          << " gave " << pow[k] << " and " << powers[0][k];
    for (size_t k = 0; k < rgb.size(); ++k)
      ASSERT_EQ(std::bit_cast<std::uint32_t>(rgb[k]), std::bit_cast<std::uint32_t>(colours[0][k]))
          << name << " vs " << first << ": material " << k / (3 * count) << " channel "
          << k / count % 3 << " point " << k % count << ": " << rgb[k] << " and " << colours[0][k];
  }
  // The powers mattered: the highlights and the spot's exponent moved the colours (against the
  // same batches with ks = 0 and without the exponent, which take no power).
  const std::vector<PreparedLight> plain = Prepared(TestLights(false));
  Material dull = materials[0];
  dull.ks = 0.0f;
  std::vector<float> rgb(3 * count);
  ShadeBatch(rows.data(), count, count, dull, plain, {0.9f, 1.0f, 1.1f}, rgb.data(), count);
  int moved = 0;
  for (size_t k = 0; k < rgb.size(); ++k) moved += rgb[k] != colours[0][k];
  EXPECT_GT(moved, int(count / 2));
}

}  // namespace
}  // namespace patchlight
