// B-spline / NURBS surfaces: de Boor evaluation against finite differences and the known uniform
// cubic basis change, and the Bézier conversion against de Boor at seeded random parameters.
#include "surfaces/bspline.h"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace patchlight {
namespace {

// A random surface: numU×numV points in [-1,1]³, knots built from random positive gaps, some
// zero, optionally clamped at both ends.
BSplineSurface RandomSurface(std::mt19937& rng, int p, int q, int numU, int numV, bool rational,
                             bool clamped) {
  std::uniform_real_distribution<double> coord(-1.0, 1.0);
  std::uniform_real_distribution<double> gap(0.2, 1.5);
  std::uniform_real_distribution<double> weight(0.4, 2.5);
  std::bernoulli_distribution repeat(0.25);
  // Knots from random gaps, a quarter of them zero (a repeated knot) as long as the run stays
  // ≤ d, so the surface stays continuous (d+1 would be a legal but unusual discontinuity). The
  // gap after T_d is never zero, so the domain [T_d, T_n] is not empty. Clamped: d+1 equal
  // knots at each end.
  auto knots = [&](int n, int d) {
    const int count = n + d + 1;
    std::vector<double> T{coord(rng)};
    int run = 1;
    for (int k = 1; k < count; ++k) {
      const bool endRun = clamped && (k <= d || k > n);
      const bool zero = endRun || (k != d + 1 && run < d && repeat(rng));
      T.push_back(zero ? T.back() : T.back() + gap(rng));
      run = zero ? run + 1 : 1;
      if (clamped && k == n && run > 1) {  // the closing run must start fresh at T_n
        T.back() += gap(rng);
        run = 1;
      }
    }
    return T;
  };
  BSplineSurface s;
  s.degreeU = p;
  s.degreeV = q;
  s.numU = numU;
  s.numV = numV;
  s.knotsU = knots(numU, p);
  s.knotsV = knots(numV, q);
  for (int k = 0; k < numU * numV; ++k) {
    s.points.emplace_back(coord(rng), coord(rng), coord(rng));
    if (rational) s.weights.push_back(weight(rng));
  }
  return s;
}

double NetSize(const BSplineSurface& s) {
  Bounds3 b;
  for (const glm::dvec3& p : s.points) b.Extend(p);
  return glm::length(b.Diagonal());
}

// The converted patch holding (u,v) and its local coordinates.
int FindPatch(const BezierConversion& c, double u, double v, glm::dvec2& local) {
  for (size_t k = 0; k < c.spans.size(); ++k) {
    const ParameterRect& r = c.spans[k];
    if (u >= r.u0 && u <= r.u1 && v >= r.v0 && v <= r.v1) {
      local = glm::dvec2((u - r.u0) / (r.u1 - r.u0), (v - r.v0) / (r.v1 - r.v0));
      return static_cast<int>(k);
    }
  }
  return -1;
}

TEST(BSplineTest, UniformBicubicIsTheKnownBasisChange) {
  // Uniform cubic B-spline → Bézier, per span with control points P0..P3 (Böhm's matrix):
  //   B0 = (P0 + 4P1 + P2)/6, B1 = (4P1 + 2P2)/6, B2 = (2P1 + 4P2)/6, B3 = (P1 + 4P2 + P3)/6,
  // applied along u and then along v. A 6×5 net has 3×2 spans.
  const double M[4][4] = {{1, 4, 1, 0}, {0, 4, 2, 0}, {0, 2, 4, 0}, {0, 1, 4, 1}};
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> coord(-2.0, 2.0);
  BSplineSurface s;
  s.numU = 6;
  s.numV = 5;
  for (int k = 0; k < 10; ++k) s.knotsU.push_back(0.5 * k);  // uniform, unclamped
  for (int k = 0; k < 9; ++k) s.knotsV.push_back(2.0 + k);
  for (int k = 0; k < 30; ++k) s.points.emplace_back(coord(rng), coord(rng), coord(rng));
  ASSERT_EQ(CheckBSplineSurface(s), "");

  const BezierConversion c = BSplineToBezier(s);
  ASSERT_EQ(c.patches.size(), 6u);
  // 1e-14 × net size: each Bézier point is ~40 flops of O(1) values from inserted knots.
  const double tol = 1e-14 * NetSize(s);
  for (int sv = 0; sv < 2; ++sv) {
    for (int su = 0; su < 3; ++su) {
      const BezierPatch& patch = c.patches[sv * 3 + su];
      EXPECT_FALSE(patch.IsRational());
      EXPECT_DOUBLE_EQ(c.spans[sv * 3 + su].u0, 1.5 + 0.5 * su);
      EXPECT_DOUBLE_EQ(c.spans[sv * 3 + su].v0, 5.0 + sv);
      for (int a = 0; a < 4; ++a) {
        for (int b = 0; b < 4; ++b) {
          glm::dvec3 expected(0.0);
          for (int i = 0; i < 4; ++i)
            for (int j = 0; j < 4; ++j)
              expected += M[a][i] * M[b][j] / 36.0 * s.Point(sv + i, su + j);
          const glm::dvec3 got = patch.Point(a, b);
          EXPECT_LT(glm::length(got - expected), tol)
              << "span " << su << "," << sv << " B" << a << b;
        }
      }
    }
  }
}

TEST(BSplineTest, ConversionMatchesDeBoorAtRandomParameters) {
  std::mt19937 rng(20240608);
  std::uniform_int_distribution<int> degree(1, 4);
  std::uniform_int_distribution<int> extra(0, 4);
  for (int trial = 0; trial < 60; ++trial) {
    const int p = degree(rng), q = degree(rng);
    const BSplineSurface s = RandomSurface(rng, p, q, p + 1 + extra(rng), q + 1 + extra(rng),
                                           /*rational=*/trial % 2 == 0,
                                           /*clamped=*/trial % 3 == 0);
    ASSERT_EQ(CheckBSplineSurface(s), "") << "trial " << trial;
    const BezierConversion c = BSplineToBezier(s);
    ASSERT_EQ(c.patches.size(), c.spans.size());
    const double size = NetSize(s);
    std::uniform_real_distribution<double> uu(s.UMin(), s.UMax()), vv(s.VMin(), s.VMax());
    for (int k = 0; k < 40; ++k) {
      const double u = uu(rng), v = vv(rng);
      glm::dvec2 local;
      const int patch = FindPatch(c, u, v, local);
      ASSERT_GE(patch, 0);
      const BSplinePoint ref = EvaluateBSpline(s, u, v);
      const SurfaceSample got = c.patches[patch].EvaluateOne(local);
      const ParameterRect& r = c.spans[patch];
      // 1e-12 × size: knot insertion and both evaluations are a few hundred flops on O(1)
      // values; weights within [0.4, 2.5] keep the quotient well-conditioned.
      EXPECT_LT(glm::length(got.P - ref.P), 1e-12 * size) << "trial " << trial;
      // Derivatives scale by the span length (dP/du_bezier = (u1 − u0)·dP/du_knot); 1e-10 ×
      // size allows for the quotient rule's extra cancellation near small weights.
      EXPECT_LT(glm::length(got.dPdu - (r.u1 - r.u0) * ref.dPdu), 1e-10 * size);
      EXPECT_LT(glm::length(got.dPdv - (r.v1 - r.v0) * ref.dPdv), 1e-10 * size);
    }
  }
}

TEST(BSplineTest, DeBoorDerivativesMatchFiniteDifferences) {
  std::mt19937 rng(77);
  for (int trial = 0; trial < 20; ++trial) {
    const BSplineSurface s = RandomSurface(rng, 3, 2, 6, 5, /*rational=*/true, trial % 2 == 0);
    ASSERT_EQ(CheckBSplineSurface(s), "");
    std::uniform_real_distribution<double> uu(s.UMin(), s.UMax()), vv(s.VMin(), s.VMax());
    for (int k = 0; k < 20; ++k) {
      const double u = uu(rng), v = vv(rng);
      // Central differences, h = 1e-6: truncation O(h²·|P'''|) ~ 1e-10 and rounding
      // O(ε/h) ~ 1e-10, so 1e-6 × size is safe — unless a knot lies within h (a kink in the
      // derivative of a degree-2 direction), which these seeds are checked to avoid below.
      const double h = 1e-6;
      auto nearKnot = [h](const std::vector<double>& T, double t) {
        return std::any_of(T.begin(), T.end(), [&](double x) { return std::abs(x - t) < 2 * h; });
      };
      if (nearKnot(s.knotsU, u) || nearKnot(s.knotsV, v)) continue;
      const BSplinePoint p = EvaluateBSpline(s, u, v);
      const glm::dvec3 du =
          (EvaluateBSpline(s, u + h, v).P - EvaluateBSpline(s, u - h, v).P) / (2 * h);
      const glm::dvec3 dv =
          (EvaluateBSpline(s, u, v + h).P - EvaluateBSpline(s, u, v - h).P) / (2 * h);
      const double scale = std::max(1.0, glm::length(p.dPdu) + glm::length(p.dPdv));
      EXPECT_LT(glm::length(du - p.dPdu), 1e-6 * scale);
      EXPECT_LT(glm::length(dv - p.dPdv), 1e-6 * scale);
    }
  }
}

TEST(BSplineTest, ClampedBezierKnotsGiveTheSamePointsBitForBit) {
  std::mt19937 rng(3);
  BSplineSurface s = RandomSurface(rng, 3, 2, 4, 3, /*rational=*/false, /*clamped=*/true);
  s.knotsU = {0, 0, 0, 0, 1, 1, 1, 1};
  s.knotsV = {-1, -1, -1, 2, 2, 2};
  const BezierConversion c = BSplineToBezier(s);
  ASSERT_EQ(c.patches.size(), 1u);
  EXPECT_EQ(c.patches[0].Points(), s.points);  // no insertion, no arithmetic
  EXPECT_EQ(c.spans[0].v0, -1.0);
  EXPECT_EQ(c.spans[0].v1, 2.0);
}

TEST(BSplineTest, SubRangeConversionCoversExactlyThatRange) {
  std::mt19937 rng(11);
  const BSplineSurface s = RandomSurface(rng, 2, 3, 7, 6, /*rational=*/true, /*clamped=*/false);
  ASSERT_EQ(CheckBSplineSurface(s), "");
  const double u0 = s.UMin() + 0.3 * (s.UMax() - s.UMin());
  const double u1 = s.UMin() + 0.8 * (s.UMax() - s.UMin());
  const double v0 = s.VMin() + 0.1 * (s.VMax() - s.VMin());
  const double v1 = s.VMax();
  const BezierConversion c = BSplineToBezier(s, u0, u1, v0, v1);
  double minU = 1e300, maxU = -1e300, minV = 1e300, maxV = -1e300;
  for (const ParameterRect& r : c.spans) {
    minU = std::min(minU, r.u0), maxU = std::max(maxU, r.u1);
    minV = std::min(minV, r.v0), maxV = std::max(maxV, r.v1);
    EXPECT_LT(r.u0, r.u1);
    EXPECT_LT(r.v0, r.v1);
  }
  EXPECT_EQ(minU, u0);
  EXPECT_EQ(maxU, u1);
  EXPECT_EQ(minV, v0);
  EXPECT_EQ(maxV, v1);
  // The first patch's corner is the surface at (u0, v0); 1e-12 × size as above.
  const BSplinePoint ref = EvaluateBSpline(s, u0, v0);
  EXPECT_LT(glm::length(c.patches[0].EvaluateOne({0.0, 0.0}).P - ref.P), 1e-12 * NetSize(s));
}

TEST(BSplineTest, CheckNamesEachBrokenRule) {
  BSplineSurface s;
  s.degreeU = 2;
  s.degreeV = 1;
  s.numU = 3;
  s.numV = 2;
  s.knotsU = {0, 0, 0, 1, 1, 1};
  s.knotsV = {0, 0, 1, 1};
  s.points.assign(6, glm::dvec3(0.0));
  ASSERT_EQ(CheckBSplineSurface(s), "");

  BSplineSurface bad = s;
  bad.knotsU.pop_back();
  EXPECT_EQ(CheckBSplineSurface(bad),
            "u knot vector has 5 values, expected 6 (3 points + degree 2 + 1)");
  bad = s;
  bad.knotsV = {0, 0, 1, 0.5};
  EXPECT_EQ(CheckBSplineSurface(bad),
            "v knot vector decreases at value 4, expected non-decreasing knots");
  bad = s;
  bad.knotsV = {0, 0, 0, 1};
  EXPECT_EQ(CheckBSplineSurface(bad),
            "v knot value 0.000000 is repeated 3 times, expected at most degree + 1 = 2");
  bad = s;
  bad.knotsU = {0, 1, 1, 1, 2, 3};
  EXPECT_EQ(CheckBSplineSurface(bad), "u knot vector has an empty domain (value 3 equals value 4)");
  bad = s;
  bad.weights = {1, 1, 1, 1, 0, 1};
  EXPECT_EQ(CheckBSplineSurface(bad),
            "control point 5 has weight 0.000000, expected a finite weight > 0");
  bad = s;
  bad.degreeU = 16;
  EXPECT_EQ(CheckBSplineSurface(bad), "degree 16 1 out of range 1..15");
}

}  // namespace
}  // namespace patchlight
