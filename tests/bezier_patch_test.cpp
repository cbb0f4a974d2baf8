// BezierPatch: basis properties, de Casteljau oracle, analytic derivatives against finite
// differences, and the exact operations (degree elevation, splitting), plain and rational.
#include "surfaces/bezier_patch.h"

#include "surfaces/builtin_models.h"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace patchlight {
namespace {

// A random net of the given degrees in [-1,1]³; rational with weights in [0.3, 3] if asked.
BezierPatch RandomPatch(std::mt19937& rng, int degU, int degV, bool rational) {
  std::uniform_real_distribution<double> coord(-1.0, 1.0), weight(0.3, 3.0);
  std::vector<glm::dvec3> pts;
  std::vector<double> w;
  for (int k = 0; k < (degU + 1) * (degV + 1); ++k) {
    pts.emplace_back(coord(rng), coord(rng), coord(rng));
    if (rational) w.push_back(weight(rng));
  }
  return BezierPatch(degU, degV, std::move(pts), std::move(w));
}

double MaxAbs(const glm::dvec3& a) {
  return std::max({std::abs(a.x), std::abs(a.y), std::abs(a.z)});
}

TEST(BezierPatchTest, PartitionOfUnityConstantNet) {
  // Every control point at c: P ≡ c and all derivatives vanish iff the (rational) basis sums
  // to 1 everywhere, for any weights.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> t(0.0, 1.0), weight(0.3, 3.0);
  const glm::dvec3 c(0.3, -1.7, 2.5);
  for (int degU = 1; degU <= kMaxBezierDegree; degU += 2) {
    for (int degV : {1, 2, 5, 15}) {
      for (bool rational : {false, true}) {
        std::vector<glm::dvec3> pts((degU + 1) * (degV + 1), c);
        std::vector<double> w;
        if (rational)
          for (size_t k = 0; k < pts.size(); ++k) w.push_back(weight(rng));
        const BezierPatch p(degU, degV, pts, w);
        for (int k = 0; k < 20; ++k) {
          SecondDerivatives d2;
          const SurfaceSample s = p.EvaluateOne({t(rng), t(rng)}, &d2);
          // 1e-13: |c| ≈ 3, sums of ≤ 256 terms in double.
          EXPECT_LT(MaxAbs(s.P - c), 1e-13);
          EXPECT_LT(MaxAbs(s.dPdu), 1e-11);  // derivative sums cancel terms of size ≈ deg·|c|
          EXPECT_LT(MaxAbs(s.dPdv), 1e-11);
          EXPECT_LT(MaxAbs(d2.d2Pduv), 1e-9);  // second order: ≈ deg²·|c|·1e-16·(terms)
        }
      }
    }
  }
}

TEST(BezierPatchTest, LinearPrecision) {
  // P[i][j] = (j/degU, i/degV, 0) reproduces (u, v, 0): Σ (j/n) B_j(t) = t.
  for (int degU : {1, 3, 7, 15}) {
    for (int degV : {1, 2, 9}) {
      std::vector<glm::dvec3> pts;
      for (int i = 0; i <= degV; ++i)
        for (int j = 0; j <= degU; ++j) pts.emplace_back(double(j) / degU, double(i) / degV, 0.0);
      const BezierPatch p(degU, degV, pts);
      for (double u : {0.0, 0.13, 0.5, 0.97, 1.0}) {
        for (double v : {0.0, 0.31, 1.0}) {
          const SurfaceSample s = p.EvaluateOne({u, v});
          EXPECT_NEAR(s.P.x, u, 1e-14);  // unit-size values, ≤ 16-term sums
          EXPECT_NEAR(s.P.y, v, 1e-14);
          EXPECT_LT(MaxAbs(s.dPdu - glm::dvec3(1, 0, 0)), 1e-12);
          EXPECT_LT(MaxAbs(s.dPdv - glm::dvec3(0, 1, 0)), 1e-12);
          EXPECT_EQ(s.N, glm::dvec3(0, 0, 1));
        }
      }
    }
  }
}

TEST(BezierPatchTest, CornersInterpolate) {
  std::mt19937 rng(12);
  for (int trial = 0; trial < 50; ++trial) {
    const int du = 1 + trial % 6, dv = 1 + (trial / 6) % 5;
    const BezierPatch p = RandomPatch(rng, du, dv, trial % 2 == 1);
    // 1e-14: B_0(0) = 1 exactly and the others 0, so only the rational division rounds.
    EXPECT_LT(MaxAbs(p.EvaluateOne({0, 0}).P - p.Point(0, 0)), 1e-14);
    EXPECT_LT(MaxAbs(p.EvaluateOne({1, 0}).P - p.Point(0, du)), 1e-14);
    EXPECT_LT(MaxAbs(p.EvaluateOne({0, 1}).P - p.Point(dv, 0)), 1e-14);
    EXPECT_LT(MaxAbs(p.EvaluateOne({1, 1}).P - p.Point(dv, du)), 1e-14);
  }
}

TEST(BezierPatchTest, DeCasteljauMatchesBernstein) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> t(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const int du = 1 + trial % kMaxBezierDegree, dv = 1 + (trial * 7) % kMaxBezierDegree;
    const BezierPatch p = RandomPatch(rng, du, dv, trial % 2 == 1);
    for (int k = 0; k < 10; ++k) {
      const glm::dvec2 uv(t(rng), t(rng));
      // 1e-12 × bbox (≈ 3.5): two stable algorithms, ≤ 15² convex combinations each.
      EXPECT_LT(MaxAbs(p.EvaluateOne(uv).P - p.EvaluateDeCasteljau(uv)), 1e-12 * 3.5)
          << du << "x" << dv << " at " << uv.x << "," << uv.y;
    }
  }
}

// Central differences of P (for first derivatives) and of the analytic first derivatives (for
// second derivatives), at step h.
struct FdErrors {
  double first = 0.0;
  double second = 0.0;
};

FdErrors CentralDifferenceErrors(const BezierPatch& p, glm::dvec2 uv, double h) {
  SecondDerivatives d2;
  const SurfaceSample s = p.EvaluateOne(uv, &d2);
  const SurfaceSample up = p.EvaluateOne(uv + glm::dvec2(h, 0)),
                      um = p.EvaluateOne(uv - glm::dvec2(h, 0)),
                      vp = p.EvaluateOne(uv + glm::dvec2(0, h)),
                      vm = p.EvaluateOne(uv - glm::dvec2(0, h));
  FdErrors e;
  e.first =
      std::max(MaxAbs((up.P - um.P) / (2 * h) - s.dPdu), MaxAbs((vp.P - vm.P) / (2 * h) - s.dPdv));
  e.second = std::max({MaxAbs((up.dPdu - um.dPdu) / (2 * h) - d2.d2Pduu),
                       MaxAbs((vp.dPdu - vm.dPdu) / (2 * h) - d2.d2Pduv),
                       MaxAbs((up.dPdv - um.dPdv) / (2 * h) - d2.d2Pduv),
                       MaxAbs((vp.dPdv - vm.dPdv) / (2 * h) - d2.d2Pdvv)});
  return e;
}

TEST(BezierPatchTest, DerivativesMatchCentralDifferencesAtSecondOrder) {
  // Central differences err by (h²/6)·f''' + O(h⁴); halving h divides the error by ≈ 4. That
  // ratio only holds where f''' ≠ 0 and truncation dominates rounding, hence degrees ≥ 3
  // (or rational), h = 4e-3 (truncation ≈ 1e-6·f''' ≫ rounding ≈ 1e-16/h ≈ 3e-14).
  std::mt19937 rng(14);
  std::uniform_real_distribution<double> t(0.1, 0.9);
  const double h = 4e-3;
  int ratiosChecked = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const bool rational = trial % 2 == 1;
    const int du = 2 + trial % 4, dv = 2 + (trial / 4) % 4;
    const BezierPatch p = RandomPatch(rng, du, dv, rational);
    const glm::dvec2 uv(t(rng), t(rng));
    const FdErrors e1 = CentralDifferenceErrors(p, uv, h);
    const FdErrors e2 = CentralDifferenceErrors(p, uv, h / 2);
    // Absolute bounds, so the errors must be small at all: h²/6 ≈ 2.7e-6 times the third
    // (for first derivatives) or fourth (for second) derivative, which reach ≈ 1e2 and ≈ 1e3
    // for degree-5 nets in [-1,1]³ (5·4·3·2 × control differences ≈ 2, weights spread 10×).
    EXPECT_LT(e1.first, 1e-3);
    EXPECT_LT(e1.second, 1e-2);
    // The ratio, where the error stands well above rounding (1e-9 ≫ 3e-14 / h-scaled noise).
    for (auto [a, b] : {std::pair{e1.first, e2.first}, std::pair{e1.second, e2.second}}) {
      if (a > 1e-9) {
        EXPECT_NEAR(a / b, 4.0, 0.4) << "trial " << trial << " " << du << "x" << dv;
        ++ratiosChecked;
      }
    }
  }
  EXPECT_GT(ratiosChecked, 100);  // the ratio test did run on most cases
}

TEST(BezierPatchTest, DegreeElevationKeepsTheSurface) {
  std::mt19937 rng(15);
  std::uniform_real_distribution<double> t(0.0, 1.0);
  for (int trial = 0; trial < 40; ++trial) {
    const BezierPatch p = RandomPatch(rng, 1 + trial % 5, 1 + trial % 3, trial % 2 == 1);
    const BezierPatch eu = p.ElevateU(), ev = p.ElevateV();
    EXPECT_EQ(eu.DegreeU(), p.DegreeU() + 1);
    EXPECT_EQ(ev.DegreeV(), p.DegreeV() + 1);
    EXPECT_EQ(eu.IsRational(), p.IsRational());
    for (int k = 0; k < 10; ++k) {
      const glm::dvec2 uv(t(rng), t(rng));
      const SurfaceSample s = p.EvaluateOne(uv);
      // 1e-12: same point through one extra convex-combination layer.
      for (const BezierPatch* q : {&eu, &ev}) {
        const SurfaceSample r = q->EvaluateOne(uv);
        EXPECT_LT(MaxAbs(r.P - s.P), 1e-12);
        EXPECT_LT(MaxAbs(r.dPdu - s.dPdu), 1e-10);  // derivatives: ≈ degree × weight spread
        EXPECT_LT(MaxAbs(r.dPdv - s.dPdv), 1e-10);
      }
    }
  }
}

TEST(BezierPatchTest, SplitKeepsTheSurface) {
  std::mt19937 rng(16);
  std::uniform_real_distribution<double> t(0.0, 1.0);
  for (int trial = 0; trial < 40; ++trial) {
    const BezierPatch p = RandomPatch(rng, 1 + trial % 6, 1 + trial % 4, trial % 2 == 1);
    for (double at : {0.5, 0.3}) {
      const auto [lu, ru] = p.SplitU(at);
      const auto [lv, rv] = p.SplitV(at);
      for (int k = 0; k < 10; ++k) {
        const glm::dvec2 a(t(rng), t(rng));
        // Left half covers [0,at], right [at,1], both reparameterized to [0,1]. 1e-12: a
        // de Casteljau split is convex combinations only.
        EXPECT_LT(MaxAbs(lu.EvaluateOne(a).P - p.EvaluateOne({at * a.x, a.y}).P), 1e-12);
        EXPECT_LT(MaxAbs(ru.EvaluateOne(a).P - p.EvaluateOne({at + (1 - at) * a.x, a.y}).P), 1e-12);
        EXPECT_LT(MaxAbs(lv.EvaluateOne(a).P - p.EvaluateOne({a.x, at * a.y}).P), 1e-12);
        EXPECT_LT(MaxAbs(rv.EvaluateOne(a).P - p.EvaluateOne({a.x, at + (1 - at) * a.y}).P), 1e-12);
        // Chain rule: d/du' of the left half is at·dPdu.
        EXPECT_LT(MaxAbs(lu.EvaluateOne(a).dPdu - at * p.EvaluateOne({at * a.x, a.y}).dPdu), 1e-10);
      }
    }
  }
}

TEST(BezierPatchTest, RationalSphereStaysOnTheSphereAfterElevationAndSplit) {
  // Exactness of the homogeneous operations on a surface whose points are known: |P| = 1.
  const auto sphere = MakeRationalSphere();
  std::mt19937 rng(19);
  std::uniform_real_distribution<double> t(0.0, 1.0);
  for (const BezierPatch& octant : sphere->Patches()) {
    const auto [a, b] = octant.SplitU(0.3);
    const auto [c, d] = octant.ElevateV().SplitV(0.5);
    for (const BezierPatch* p : {&a, &b, &c, &d}) {
      EXPECT_TRUE(p->IsRational());
      for (int k = 0; k < 20; ++k) {
        const SurfaceSample s = p->EvaluateOne({t(rng), t(rng)});
        EXPECT_NEAR(glm::length(s.P), 1.0, 1e-14);                // unit values, rounding only
        EXPECT_LT(glm::length(s.N - glm::normalize(s.P)), 1e-8);  // ≤ pole switch, see normal_test
      }
    }
  }
}

TEST(BezierPatchTest, BatchEvaluationMatchesSingleAndClamps) {
  std::mt19937 rng(17);
  const BezierPatch p = RandomPatch(rng, 3, 4, true);
  std::vector<glm::dvec2> uv{{0.2, 0.7}, {-0.5, 0.3}, {1.5, 2.0}, {std::nan(""), 0.5}};
  std::vector<SurfaceSample> out(uv.size());
  std::vector<SecondDerivatives> d2(uv.size());
  p.Evaluate(uv, out, d2);
  EXPECT_EQ(out[0].P, p.EvaluateOne(uv[0]).P);
  EXPECT_EQ(out[1].P, p.EvaluateOne({0.0, 0.3}).P);  // clamped into [0,1]²
  EXPECT_EQ(out[2].P, p.Point(4, 3));
  EXPECT_EQ(out[3].P, p.EvaluateOne({0.0, 0.5}).P);  // NaN maps to 0
  SecondDerivatives one;
  p.EvaluateOne(uv[0], &one);
  EXPECT_EQ(d2[0].d2Pduv, one.d2Pduv);
}

TEST(BezierPatchTest, BicubicFastPathMatchesGeneralPath) {
  // Evaluate without second derivatives takes the bicubic fast path; with them, the general
  // one. Same operations in the same order: the results must agree bit for bit, on random
  // nets (polynomial and rational), on the teapot (whose knob and bottom patches have poles,
  // where the fast path hands over to the general one) and at the domain's edges.
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::string error;
  auto teapot = BuiltinModel("builtin:teapot", &error);
  ASSERT_TRUE(teapot) << error;
  std::vector<BezierPatch> patches = teapot->Patches();
  for (int trial = 0; trial < 40; ++trial) patches.push_back(RandomPatch(rng, 3, 3, trial % 2));
  std::vector<glm::dvec2> uv;
  for (int k = 0; k < 200; ++k) uv.push_back({unit(rng), unit(rng)});
  for (double t : {0.0, 0.25, 1.0}) {
    uv.push_back({t, 0.0}), uv.push_back({t, 1.0}), uv.push_back({0.0, t}), uv.push_back({1.0, t});
  }
  std::vector<SurfaceSample> fast(uv.size()), general(uv.size());
  std::vector<SecondDerivatives> second(uv.size());
  for (size_t p = 0; p < patches.size(); ++p) {
    patches[p].Evaluate(uv, fast);
    patches[p].Evaluate(uv, general, second);
    for (size_t k = 0; k < uv.size(); ++k) {
      ASSERT_EQ(fast[k].P, general[k].P) << "patch " << p << " point " << k;
      ASSERT_EQ(fast[k].dPdu, general[k].dPdu) << "patch " << p << " point " << k;
      ASSERT_EQ(fast[k].dPdv, general[k].dPdv) << "patch " << p << " point " << k;
      ASSERT_EQ(fast[k].N, general[k].N) << "patch " << p << " point " << k;
      ASSERT_EQ(fast[k].normalDefined, general[k].normalDefined) << "patch " << p;
    }
  }
}

TEST(BezierPatchTest, PatchSetDescribesDegrees) {
  std::mt19937 rng(18);
  BezierPatchSet set;
  set.Add(RandomPatch(rng, 3, 3, false));
  set.Add(RandomPatch(rng, 3, 3, false));
  EXPECT_EQ(set.Describe(), "2 patches, bicubic, polynomial");
  set.Add(RandomPatch(rng, 2, 1, true));
  EXPECT_EQ(set.Describe(), "3 patches, mixed degrees (2×1, 3×3), polynomial and rational");
  EXPECT_EQ(set.NumPatches(), 3);
  EXPECT_EQ(set.Domain(0), PatchDomain::Quad);
}

}  // namespace
}  // namespace patchlight
