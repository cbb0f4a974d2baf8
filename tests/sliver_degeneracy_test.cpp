// The degeneracy rule does not depend on a patch's parametric width: a bicubic patch cut to a
// sub-span 1e-3 … 1e-12 wide in u (two de Casteljau splits, the piece reparameterized to
// [0,1]) has no collapsed or degenerate edges and the normals of its parent, and a true pole
// on such a sliver is still found, with its limit normal.
//
// The bound on the normals: the sliver's control points are its parent's evaluated by the
// splits, each off by a few ulps of the largest coordinate (≈ 6ε·|P| after two splits of
// depth 3); dPdu is degree times their differences, whose length is about the sliver's u
// extent E (a row's diagonal), so its direction, and with it the normal, is off by at most
// a few ε·|P|/E (the differences' rounding is ≈ ε·|P| each and partly cancels). The test allows
// 16·ε·|P|/E (≈ 4e-12 rad at a width of 1e-3, 4e-3 rad at 1e-12: a sliver that narrow holds
// only a few thousand ulps across), and never less than 1e-12 rad.
//
// Poles are tested down to a width of 1e-10: below that the limit normals' own rounding
// (ε·|P|/E ≈ 2e-5 rad at 1e-11) nears kLimitAgreementAngle, the angle within which the limit
// normals along a collapsed edge make it a pole rather than a cone apex.
#include "surfaces/bezier_patch.h"
#include "surfaces/model_info.h"
#include "surfaces/normal.h"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <cmath>
#include <limits>
#include <vector>

namespace patchlight {
namespace {

double Angle(glm::dvec3 a, glm::dvec3 b) {
  return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

// A curved bicubic near (but not at) the origin; with `pole`, row 0 collapses to one point and
// row 1 lies in the plane z = 1.5 through it, so the limit normal there is the z axis (a pole,
// not a cone apex).
BezierPatch Parent(bool pole) {
  std::vector<glm::dvec3> p;
  for (int i = 0; i <= 3; ++i)
    for (int j = 0; j <= 3; ++j)
      p.emplace_back(0.5 + 0.7 * j + 0.1 * i, 0.5 + 0.6 * i, 1.0 + 0.3 * std::sin(i + 2.0 * j));
  if (pole) {
    for (int j = 0; j <= 3; ++j) {
      p[j] = glm::dvec3(1.2, 0.3, 1.5);
      p[4 + j].z = 1.5;
    }
  }
  return BezierPatch(3, 3, std::move(p));
}

// The piece of `parent` over u ∈ [a, a + width'], width' = (1 − a)·t for the second split's t.
struct Sliver {
  BezierPatch patch;
  double u0, width;
};
Sliver Cut(const BezierPatch& parent, double a, double width) {
  const BezierPatch right = parent.SplitU(a).second;  // [a, 1]
  const double t = width / (1.0 - a);
  return {right.SplitU(t).first, a, (1.0 - a) * t};
}

double Bound(const BezierPatch& sliver) {
  double largest = 0.0;
  for (const glm::dvec3& p : sliver.Points())
    largest = std::max({largest, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
  double extent = 0.0;
  for (int i = 0; i <= 3; ++i)
    extent = std::max(extent, glm::length(sliver.Point(i, 3) - sliver.Point(i, 0)));
  return std::max(1e-12, 16.0 * std::numeric_limits<double>::epsilon() * largest / extent);
}

TEST(SliverDegeneracy, NarrowSubSpansKeepTheirParentsNormalsAndEdges) {
  const BezierPatch parent = Parent(false);
  for (double width : {1e-3, 1e-6, 1e-9, 1e-12}) {
    const Sliver s = Cut(parent, 0.3, width);
    for (QuadEdge e : {QuadEdge::V0, QuadEdge::U1, QuadEdge::V1, QuadEdge::U0})
      EXPECT_FALSE(s.patch.EdgeCollapsed(e)) << "width " << width << " edge " << int(e);
    const ModelInfo info = AnalyzeModel(BezierPatchSet({s.patch}));
    EXPECT_TRUE(info.degenerate.empty())
        << "width " << width << ": " << info.degenerate.size() << " false degenerate features";
    const double bound = Bound(s.patch);
    double worst = 0.0;
    for (double u : {0.0, 0.25, 0.5, 0.75, 1.0})
      for (double v : {0.0, 0.25, 0.5, 0.75, 1.0}) {
        const SurfaceSample a = s.patch.EvaluateOne({u, v});
        const SurfaceSample b = parent.EvaluateOne({s.u0 + s.width * u, v});
        ASSERT_TRUE(a.normalDefined) << "width " << width << " at " << u << "," << v;
        worst = std::max(worst, Angle(a.N, b.N));
        EXPECT_LE(Angle(a.N, b.N), bound) << "width " << width << " at " << u << "," << v;
        // Not degenerate by the patch's own extents, whatever its parametric width.
        EXPECT_FALSE(IsDegenerate(a.dPdu, a.dPdv, s.patch.LengthScales()));
      }
    std::printf("width %.0e: worst normal %.2e rad (bound %.2e)\n", width, worst, bound);
  }
}

TEST(SliverDegeneracy, APoleOnASliverIsStillAPole) {
  const BezierPatch parent = Parent(true);
  ASSERT_TRUE(parent.EdgeCollapsed(QuadEdge::V0));
  ASSERT_FALSE(parent.EdgeIsApex(QuadEdge::V0));
  for (double width : {1e-3, 1e-6, 1e-9, 1e-10}) {
    const Sliver s = Cut(parent, 0.3, width);
    EXPECT_TRUE(s.patch.EdgeCollapsed(QuadEdge::V0)) << "width " << width;
    EXPECT_FALSE(s.patch.EdgeIsApex(QuadEdge::V0)) << "width " << width;
    for (QuadEdge e : {QuadEdge::U1, QuadEdge::V1, QuadEdge::U0})
      EXPECT_FALSE(s.patch.EdgeCollapsed(e)) << "width " << width << " edge " << int(e);
    // `info` lists the pole, and nothing else.
    const ModelInfo info = AnalyzeModel(BezierPatchSet({s.patch}));
    ASSERT_EQ(info.degenerate.size(), 1u) << "width " << width;
    EXPECT_EQ(info.degenerate[0].where, "v=0");
    // The limit normal at the pole is the z axis (up to the orientation of dPdu × dPdv).
    const double bound = Bound(s.patch);
    for (double u : {0.0, 0.5, 1.0}) {
      const SurfaceSample a = s.patch.EvaluateOne({u, 0.0});
      ASSERT_TRUE(a.normalDefined) << "width " << width;
      EXPECT_LE(std::min(Angle(a.N, {0, 0, 1}), Angle(a.N, {0, 0, -1})), bound)
          << "width " << width << " at u = " << u;
    }
  }
}

}  // namespace
}  // namespace patchlight
