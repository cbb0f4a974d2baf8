// The phong mode's batch (render/shading_points.h): the world-space kernel against the scalar
// rule ShadingPointOf, bit for bit (the bound is zero: the kernel repeats the rule's float
// operations in the same order, from the same values rounded to float), on every
// instruction set this build has a kernel for and this CPU runs, each forced in turn; and
// LightSamples against Shade at those points, within ShadeBatch's bound.
#include "render/shading_points.h"

#include "shading/materials.h"
#include "shading/phong_batch.h"
#include "surfaces/bezier_kernels.h"
#include "surfaces/bezier_patch.h"
#include "surfaces/builtin_models.h"
#include "tests/forced_target.h"

#include <gtest/gtest.h>
#include <hwy/targets.h>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/matrix.hpp>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace patchlight {
namespace {

bool SameBits(const glm::vec3& a, const glm::vec3& b) {
  for (int c = 0; c < 3; ++c)
    if (std::bit_cast<std::uint32_t>(a[c]) != std::bit_cast<std::uint32_t>(b[c])) return false;
  return true;
}

// Samples as an evaluator returns them: unit normals, with the special cases the rule handles
// (no normal; a normal that the transform makes infinite or that is zero; a point at the eye).
std::vector<SurfaceSample> Samples(size_t count, unsigned seed, glm::dvec3 eyeInObject) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> box(-2.0, 2.0), unit(-1.0, 1.0);
  std::vector<SurfaceSample> out;
  for (size_t k = 0; k < count; ++k) {
    SurfaceSample s;
    s.P = {box(rng), box(rng), box(rng)};
    s.N = glm::normalize(glm::dvec3(unit(rng), unit(rng), unit(rng)) + glm::dvec3(1e-3));
    s.normalDefined = true;
    out.push_back(s);
  }
  out[1].normalDefined = false;
  out[1].N = glm::dvec3(0.0);
  out[2].N = glm::dvec3(0.0);  // "defined" but zero: lit facing the viewer
  out[3].N = {std::numeric_limits<double>::infinity(), 0.0, 0.0};
  out[4].P = eyeInObject;  // V falls back to −forward
  return out;
}

std::vector<WorldFrame> Frames() {
  std::vector<WorldFrame> frames;
  const glm::dmat4 placed =
      glm::scale(glm::rotate(glm::translate(glm::dmat4(1.0), glm::dvec3(0.5, -1.0, 2.0)), 0.7,
                             glm::dvec3(0.3, 1.0, -0.2)),
                 glm::dvec3(1.5, 0.25, -2.0));  // non-uniform, mirrored
  for (const glm::dmat4& m : {glm::dmat4(1.0), placed}) {
    for (bool ortho : {false, true}) {
      for (bool flip : {false, true}) {
        WorldFrame f;
        f.worldFromObject = m;
        f.normalFromObject = glm::transpose(glm::inverse(glm::dmat3(m)));
        f.eye = {3.0, -4.0, 5.0};
        f.backward = -glm::normalize(glm::dvec3(0.1, 0.2, 0.3) - f.eye);
        f.orthographic = ortho;
        f.flipNormals = flip;
        frames.push_back(f);
      }
    }
  }
  return frames;
}

TEST(ShadingPointsTest, EveryTargetMatchesTheScalarRuleBitForBit) {
  const std::vector<std::int64_t> targets = detail::ShadingPointsTargets();
  ASSERT_FALSE(targets.empty());
  constexpr size_t kStride = detail::kShadingPointsStride;
  std::vector<float> rows(kShadingRows * kStride);
  for (const WorldFrame& f : Frames()) {
    const glm::dvec3 eyeInObject =
        glm::dvec3(glm::inverse(f.worldFromObject) * glm::dvec4(f.eye, 1.0));
    const std::vector<SurfaceSample> samples =
        Samples(detail::kShadingPointsMaxBatch, 3, eyeInObject);
    std::vector<ShadingPoint> expected;
    for (const SurfaceSample& s : samples) expected.push_back(detail::ShadingPointOf(s, f));
    // The special samples are what they claim to be (where the eye is reached exactly).
    EXPECT_TRUE(SameBits(expected[1].N, expected[1].V));
    EXPECT_TRUE(SameBits(expected[2].N, expected[2].V));
    EXPECT_TRUE(SameBits(expected[3].N, expected[3].V));
    for (std::int64_t target : targets) {
      const ForcedTarget forced(target);
      const std::string name = hwy::TargetName(target);
      for (size_t n : {size_t(1), size_t(7), size_t(100), samples.size()}) {
        detail::ToShadingPoints(samples.data(), n, f, rows.data());
        for (size_t k = 0; k < n; ++k) {
          auto at = [&](int c) { return rows[c * kStride + k]; };
          const ShadingPoint got{{at(kRowPx), at(kRowPy), at(kRowPz)},
                                 {at(kRowNx), at(kRowNy), at(kRowNz)},
                                 {at(kRowVx), at(kRowVy), at(kRowVz)}};
          ASSERT_TRUE(SameBits(got.P, expected[k].P)) << name << " point " << k;
          ASSERT_TRUE(SameBits(got.N, expected[k].N)) << name << " point " << k;
          ASSERT_TRUE(SameBits(got.V, expected[k].V)) << name << " point " << k;
          // Two-sided: N faces the viewer (within float rounding of the double test).
          ASSERT_GE(glm::dot(got.N, got.V), -1e-6f) << name << " point " << k;
        }
      }
    }
  }
}

TEST(ShadingPointsTest, LightSamplesIsShadeAtTheScalarPoints) {
  // Two lights as the renderer's defaults (a point key, a directional fill), plastic; more
  // than one kernel pass (600 = 256 + 256 + 88). Bound: ShadeBatch's, per light
  // kShadeBatchPowError·Ii,c·ks·S_c (f_att = 1), plus 8 float ulps of the value.
  const Material m = *FindMaterialPreset("plastic");
  const std::vector<PreparedLight> lights = {PrepareLight(Light{.type = LightType::Point,
                                                                .intensity = glm::vec3(0.85f),
                                                                .position = {4.0f, -6.0f, 5.0f}}),
                                             PrepareLight(Light{.type = LightType::Directional,
                                                                .intensity = {0.16f, 0.18f, 0.22f},
                                                                .direction = {-0.6f, 0.5f, 0.3f}})};
  const glm::vec3 ambient(1.0f);
  const float powBound = float(kShadeBatchPowError) * (0.85f + 0.22f) * m.ks;
  const WorldFrame f = Frames()[1];  // perspective, flipped
  const std::vector<SurfaceSample> samples = Samples(600, 5, glm::dvec3(100.0));
  // Scattered as the pass does: sample k's colour to colour[where[k]] (reversed here).
  std::vector<std::uint32_t> where(samples.size());
  for (size_t k = 0; k < where.size(); ++k) where[k] = std::uint32_t(where.size() - 1 - k);
  std::vector<glm::vec3> colour(samples.size(), glm::vec3(-1.0f));
  LightSamples(samples, f, m, lights, ambient, where.data(), colour.data());
  for (size_t k = 0; k < samples.size(); ++k) {
    const glm::vec3 expected = Shade(detail::ShadingPointOf(samples[k], f), m, lights, ambient);
    for (int c = 0; c < 3; ++c)
      ASSERT_LE(std::abs(colour[where[k]][c] - expected[c]),
                powBound + 8.0f * 1.2e-7f * std::abs(expected[c]))
          << "point " << k << " channel " << c;
  }
}

// LightPatchSamples (evaluation as float rows, read as they are) against LightSamples of the same
// points evaluated as whole samples, 600 points (three passes), scattered, with the poles the
// kernels hand back:
//  - the rational sphere, whose rows are Evaluate's rounded to float: bit for bit, since the
//    world-space step rounds the samples to float first and the lighting is the same code;
//  - the teapot, bicubic polynomial, whose rows are evaluated in float: within the colour a
//    normal off by δ = kFloatRowsNormalBound (+1e-5 rad for P's error, 2e-6 of the net's size,
//    seen from the light and the eye several sizes away) can move: per light, Ii·(kd·C·δ +
//    ks·S·4n·δ) (L·N moves by δ, R = 2(L·N)N − L by up to 4δ, (R·V)^n by n times that), plus
//    ShadeBatch's power bound and 8 float ulps.
TEST(ShadingPointsTest, LightPatchSamplesIsLightSamplesOfEvaluate) {
  std::string error;
  const std::shared_ptr<const BezierPatchSet> teapot = BuiltinModel("builtin:teapot", &error);
  ASSERT_TRUE(teapot) << error;
  const std::shared_ptr<const BezierPatchSet> sphere = MakeRationalSphere();
  const Material m = *FindMaterialPreset("plastic");
  const glm::vec3 intensity(0.85f);
  const std::vector<PreparedLight> lights = {PrepareLight(
      Light{.type = LightType::Point, .intensity = intensity, .position = {4.0f, -6.0f, 5.0f}})};
  const double delta = detail::kFloatRowsNormalBound + 1e-5;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<glm::dvec2> uv;
  for (double t : {0.0, 0.5, 1.0}) uv.push_back({t, 0.0}), uv.push_back({t, 1.0});
  while (uv.size() < 600) uv.push_back({unit(rng), unit(rng)});
  std::vector<std::uint32_t> where(uv.size());
  for (size_t k = 0; k < where.size(); ++k) where[k] = std::uint32_t(where.size() - 1 - k);
  std::vector<SurfaceSample> eval(uv.size());
  for (const WorldFrame& f : Frames()) {
    for (const BezierPatchSet* set : {teapot.get(), sphere.get()}) {
      const bool exact = set == sphere.get();
      for (int patch : {0, 20 % set->NumPatches(), set->NumPatches() - 1}) {
        set->Evaluate(patch, uv, eval);
        std::vector<glm::vec3> expected(uv.size()), got(uv.size(), glm::vec3(-1.0f));
        LightSamples(eval, f, m, lights, glm::vec3(1.0f), where.data(), expected.data());
        LightPatchSamples(*set, patch, uv, f, m, lights, glm::vec3(1.0f), where.data(), got.data());
        for (size_t k = 0; k < uv.size(); ++k) {
          if (exact) {
            ASSERT_TRUE(SameBits(got[k], expected[k]))
                << "sphere patch " << patch << " point " << k;
            continue;
          }
          for (int c = 0; c < 3; ++c) {
            const double bound =
                intensity[c] * (m.kd * m.color[c] + m.ks * m.specularColor[c] * 4.0 * m.n) * delta +
                kShadeBatchPowError * intensity[c] * m.ks + 8.0 * 1.2e-7 * std::abs(expected[k][c]);
            ASSERT_LE(std::abs(got[k][c] - expected[k][c]), bound)
                << "teapot patch " << patch << " point " << k << " channel " << c;
          }
        }
      }
    }
  }
}

}  // namespace
}  // namespace patchlight
