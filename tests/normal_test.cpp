// The exact-normal rule (surfaces/normal.h) on Bézier patches: regular points, collapsed edges
// and poles, triangle domains, cone apexes, and a seeded property loop.
#include "surfaces/normal.h"

#include "surfaces/bezier_patch.h"
#include "surfaces/builtin_models.h"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace patchlight {
namespace {

bool Finite(const glm::dvec3& a) {
  return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z);
}

// Parameter values that include both domain edges and points just inside them.
const std::vector<double> kEdgeAndInterior{0.0, 1e-12, 1e-9, 1e-6, 0.25, 0.5, 0.75, 1 - 1e-9, 1.0};

TEST(NormalTest, PlanarPatchHasThePlaneNormal) {
  // Points on a·x + b·y + c·z = d, laid out with a jittered but orientation-preserving grid in
  // a frame (e1, e2) with e1 × e2 = (a,b,c)/|(a,b,c)|.
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> jitter(-0.1, 0.1), coef(-2.0, 2.0);
  for (int trial = 0; trial < 50; ++trial) {
    const glm::dvec3 n = glm::normalize(glm::dvec3(coef(rng), coef(rng), coef(rng)));
    const glm::dvec3 e1 = glm::normalize(
        glm::cross(n, std::abs(n.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0)));
    const glm::dvec3 e2 = glm::cross(n, e1);
    const glm::dvec3 origin = 1.7 * n;
    const int du = 1 + trial % 4, dv = 1 + trial % 3;
    std::vector<glm::dvec3> pts;
    for (int i = 0; i <= dv; ++i)
      for (int j = 0; j <= du; ++j)
        pts.push_back(origin + (double(j) / du + jitter(rng) / du) * e1 +
                      (double(i) / dv + jitter(rng) / dv) * e2);
    const BezierPatch p(du, dv, pts);
    for (double u : kEdgeAndInterior) {
      for (double v : kEdgeAndInterior) {
        const SurfaceSample s = p.EvaluateOne({u, v});
        ASSERT_TRUE(s.normalDefined);
        // 1e-12: a cross product of O(1) in-plane vectors, exact up to rounding.
        EXPECT_LT(glm::length(s.N - n), 1e-12) << u << "," << v;
      }
    }
  }
}

TEST(NormalTest, FlatBilinearTriangleHasTheEdgeCrossProduct) {
  // A bilinear patch over a triangle's edges: P00 = A, P01 = B, P10 = P11 = C (the v = 1 edge
  // collapsed onto C). Its normal is normalize((B−A) × (C−A)) everywhere, C included, where
  // the rule must step into the domain with the − sign of the v = 1 edge.
  std::mt19937 rng(22);
  std::uniform_real_distribution<double> c(-3.0, 3.0);
  for (int trial = 0; trial < 50; ++trial) {
    const glm::dvec3 a(c(rng), c(rng), c(rng)), b(c(rng), c(rng), c(rng)),
        cc(c(rng), c(rng), c(rng));
    const glm::dvec3 expected = glm::normalize(glm::cross(b - a, cc - a));
    const BezierPatch p(1, 1, {a, b, cc, cc});
    EXPECT_TRUE(p.EdgeCollapsed(QuadEdge::V1));
    EXPECT_FALSE(p.EdgeIsApex(QuadEdge::V1));
    for (double u : kEdgeAndInterior) {
      for (double v : kEdgeAndInterior) {
        const SurfaceSample s = p.EvaluateOne({u, v});
        ASSERT_TRUE(s.normalDefined) << u << "," << v;
        // 1e-9: near v = 1 the cross product is ≈ (1−v)·|B−A|·|C−A| and loses digits as
        // 1e-16/(1−v); the Taylor branch takes over below 1.5e-8 relative, so ≤ 1e-8·1e-1.
        EXPECT_LT(glm::length(s.N - expected), 1e-9) << u << "," << v;
      }
    }
  }
}

TEST(NormalTest, RationalSphereNormalIsTheRadiusPolesIncluded) {
  const auto sphere = MakeRationalSphere();
  ASSERT_EQ(sphere->NumPatches(), 8);
  for (int patch = 0; patch < 8; ++patch) {
    EXPECT_TRUE(sphere->Patch(patch).EdgeCollapsed(QuadEdge::V0));
    EXPECT_FALSE(sphere->Patch(patch).EdgeIsApex(QuadEdge::V0));
    for (double u : kEdgeAndInterior) {
      for (double v : kEdgeAndInterior) {
        const SurfaceSample s = sphere->EvaluateOne(patch, {u, v});
        ASSERT_TRUE(s.normalDefined);
        // 1e-12 on |P| = 1: exact rational surface, rounding only.
        EXPECT_NEAR(glm::length(s.P), 1.0, 1e-12);
        // 2e-8: at v below the degeneracy switch (≈ 1e-8) the limit normal is used, off by
        // ≈ v·√2 ≤ 1.5e-8 from the true normal at that point; elsewhere rounding (≈ 1e-15).
        EXPECT_LT(glm::length(s.N - SphereNormal(s.P)), 2e-8) << patch << " " << u << "," << v;
      }
      // Exactly at the pole: the implicit gradient (0,0,±1), to rounding.
      const SurfaceSample pole = sphere->EvaluateOne(patch, {u, 0.0});
      EXPECT_LT(glm::length(pole.N - glm::dvec3(0, 0, patch < 4 ? 1.0 : -1.0)), 1e-12);
    }
  }
}

TEST(NormalTest, AnalyticBuiltinsMatchTheirClosedFormNormals) {
  // Torus and cylinder have no degenerate points: the cross product is the implicit gradient
  // direction to rounding. The sphere (poles included) is covered above.
  for (const char* name : {"builtin:torus", "builtin:cylinder", "builtin:sphere"}) {
    std::string error;
    const auto model = BuiltinModel(name, &error);
    ASSERT_TRUE(model) << error;
    const ClosedFormNormal exact = BuiltinClosedFormNormal(name);
    ASSERT_NE(exact, nullptr);
    for (int patch = 0; patch < model->NumPatches(); ++patch) {
      for (int i = 0; i <= 16; ++i) {
        for (int j = 0; j <= 16; ++j) {
          const SurfaceSample s = model->EvaluateOne(patch, {j / 16.0, i / 16.0});
          ASSERT_TRUE(s.normalDefined);
          // 1e-13: exact rational surfaces, ≈ 50 flops of rounding on unit-size values.
          EXPECT_LT(glm::length(s.N - exact(s.P)), 1e-13) << name << " " << patch;
        }
      }
    }
  }
  EXPECT_EQ(BuiltinClosedFormNormal("builtin:teapot"), nullptr);
}

TEST(NormalTest, TeapotKnobAndBottomHaveVerticalNormalsAlongTheirCollapsedEdge) {
  // samples/models/README.md: knob patches 20-23 have row i = 0 collapsed to (0,0,3.15);
  // bottom patches 28-31 have row i = 0 collapsed to (0,0,0). Row i = 0 is v = 0.
  std::string error;
  const auto teapot = BuiltinModel("builtin:teapot", &error);
  ASSERT_TRUE(teapot) << error;
  for (int patch : {20, 21, 22, 23, 28, 29, 30, 31}) {
    const glm::dvec3 expected(0, 0, patch < 28 ? 1.0 : -1.0);
    EXPECT_TRUE(teapot->Patch(patch).EdgeCollapsed(QuadEdge::V0)) << patch;
    for (int k = 0; k <= 20; ++k) {
      const SurfaceSample s = teapot->EvaluateOne(patch, {k / 20.0, 0.0});
      ASSERT_TRUE(s.normalDefined) << patch;
      // 1e-12: the limit Suv × Sv of a surface of revolution is exactly axial; rounding only.
      EXPECT_LT(glm::length(s.N - expected), 1e-12) << patch << " u=" << k / 20.0;
      // Continuity into the patch: a point just inside agrees to O(v).
      const SurfaceSample in = teapot->EvaluateOne(patch, {k / 20.0, 1e-5});
      EXPECT_GT(glm::dot(in.N, expected), 1.0 - 1e-6);
    }
  }
}

TEST(NormalTest, ConeApexHasNoNormal) {
  // A cone over a curved base: row 0 collapsed to the apex, row 1 a quadratic curve in z = 0.
  // The limit normal at the apex depends on the direction of approach (on u).
  const glm::dvec3 apex(0, 0, 1);
  const BezierPatch cone(2, 1, {apex, apex, apex, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}});
  EXPECT_TRUE(cone.EdgeCollapsed(QuadEdge::V0));
  EXPECT_TRUE(cone.EdgeIsApex(QuadEdge::V0));
  for (double u : kEdgeAndInterior) {
    const SurfaceSample s = cone.EvaluateOne({u, 0.0});
    EXPECT_FALSE(s.normalDefined) << u;
    EXPECT_EQ(s.N, glm::dvec3(0.0));
    // Off the apex the normal exists and is unit.
    const SurfaceSample near = cone.EvaluateOne({u, 1e-3});
    EXPECT_TRUE(near.normalDefined);
    EXPECT_NEAR(glm::length(near.N), 1.0, 1e-14);
  }
}

TEST(NormalTest, TriangleDiagonalEdgeStepsInward) {
  // P(u,v) = (u + v, s·(v − u), 0) with s = 1 − u − v: Su × Sv = (0, 0, 2s), so N = +z inside
  // the unit triangle and Su ∥ Sv on the diagonal u + v = 1. The rule must step toward the
  // interior (−1,−1) there. Derivatives written out by hand:
  // Su = (1, −(v−u) − s, 0), Sv = (1, −(v−u) + s, 0), Suu = (0,2,0), Suv = 0, Svv = (0,−2,0).
  for (double u : {0.0, 0.2, 0.5, 0.9, 1.0}) {
    const double v = 1.0 - u, s = 0.0;
    SurfaceSample sample;
    sample.dPdu = glm::dvec3(1, -(v - u) - s, 0);
    sample.dPdv = glm::dvec3(1, -(v - u) + s, 0);
    const SecondDerivatives d2{glm::dvec3(0, 2, 0), glm::dvec3(0), glm::dvec3(0, -2, 0)};
    EXPECT_TRUE(IsDegenerate(sample.dPdu, sample.dPdv, 1.0));
    ComputeNormal({u, v}, PatchDomain::Triangle, sample, d2, 1.0);
    ASSERT_TRUE(sample.normalDefined) << u;
    EXPECT_EQ(sample.N, glm::dvec3(0, 0, 1)) << u;
  }
}

TEST(NormalTest, NoNormalWhereEverythingVanishes) {
  SurfaceSample s;  // all derivatives zero: a patch collapsed to a point
  ComputeNormal({0.5, 0.5}, PatchDomain::Quad, s, SecondDerivatives{}, 1.0);
  EXPECT_FALSE(s.normalDefined);
  EXPECT_EQ(s.N, glm::dvec3(0.0));
  s.dPdu = glm::dvec3(std::nan(""), 0, 0);  // non-finite input never yields NaN output
  s.dPdv = glm::dvec3(0, 1, 0);
  ComputeNormal({0.5, 0.5}, PatchDomain::Quad, s, SecondDerivatives{}, 1.0);
  EXPECT_FALSE(s.normalDefined);
  EXPECT_EQ(s.N, glm::dvec3(0.0));
}

TEST(NormalTest, LimitNormalsAgreeUsesTheAngle) {
  const glm::dvec3 a(0, 0, 1);
  const std::vector<glm::dvec3> same{a, 2.0 * a, glm::dvec3(1e-6, 0, 1)};
  EXPECT_TRUE(LimitNormalsAgree(same));
  const std::vector<glm::dvec3> fan{a, glm::dvec3(1e-3, 0, 1)};
  EXPECT_FALSE(LimitNormalsAgree(fan));
  const std::vector<glm::dvec3> flipped{a, -a};
  EXPECT_FALSE(LimitNormalsAgree(flipped));
  const std::vector<glm::dvec3> zero{a, glm::dvec3(0)};
  EXPECT_FALSE(LimitNormalsAgree(zero));
}

TEST(NormalTest, RandomPatchesGiveUnitPerpendicularNormalsAndNoNaN) {
  // 1000 seeded random patches of degrees 1..6, plain and rational, some with a collapsed
  // edge (rows or columns merged, as in real models), evaluated on a grid that includes the
  // domain edges.
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> coord(-1.0, 1.0), weight(0.3, 3.0);
  int regular = 0, defined = 0, total = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    const int du = 1 + trial % 6, dv = 1 + (trial / 6) % 6;
    std::vector<glm::dvec3> pts;
    std::vector<double> w;
    for (int k = 0; k < (du + 1) * (dv + 1); ++k) {
      pts.emplace_back(coord(rng), coord(rng), coord(rng));
      if (trial % 2) w.push_back(weight(rng));
    }
    if (trial % 5 == 0)  // collapse the v = 0 edge onto its first point
      for (int j = 1; j <= du; ++j) pts[j] = pts[0];
    if (trial % 7 == 0)  // collapse the u = 1 edge
      for (int i = 0; i <= dv; ++i) pts[i * (du + 1) + du] = pts[du];
    const BezierPatch p(du, dv, pts, w);
    for (double u : {0.0, 0.37, 1.0}) {
      for (double v : {0.0, 0.61, 1.0}) {
        ++total;
        const SurfaceSample s = p.EvaluateOne({u, v});
        ASSERT_TRUE(Finite(s.N) && Finite(s.P) && Finite(s.dPdu) && Finite(s.dPdv));
        if (!s.normalDefined) {
          EXPECT_EQ(s.N, glm::dvec3(0.0));
          continue;
        }
        ++defined;
        EXPECT_NEAR(glm::length(s.N), 1.0, 1e-14);  // normalize of a finite nonzero vector
        if (!IsDegenerate(s.dPdu, s.dPdv, p.LengthScale())) {
          ++regular;
          // 1e-12 relative: N = normalize(Su × Sv) is perpendicular to both up to rounding.
          EXPECT_LT(std::abs(glm::dot(s.N, s.dPdu)), 1e-12 * glm::length(s.dPdu));
          EXPECT_LT(std::abs(glm::dot(s.N, s.dPdv)), 1e-12 * glm::length(s.dPdv));
        }
      }
    }
  }
  // Most points are regular; the collapsed edges produce degenerate ones, almost all with a
  // defined limit (a collapsed edge of a random net is a cone apex, so undefined there).
  EXPECT_GT(regular, total * 3 / 4);
  EXPECT_GT(defined, regular);
}

}  // namespace
}  // namespace patchlight
