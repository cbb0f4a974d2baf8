// Tessellation: exact boundary parameters, tiling of the domain, orientation, watertight edges.
#include "surfaces/tessellation.h"

#include <gtest/gtest.h>

#include <map>
#include <random>
#include <set>

namespace patchlight {
namespace {

double SignedArea(const Tessellation& t, const std::array<uint32_t, 3>& tri) {
  const glm::dvec2 a = t.uv[tri[0]], b = t.uv[tri[1]], c = t.uv[tri[2]];
  return 0.5 * ((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x));
}

// Every edge of the triangulation is used once in each direction, except boundary edges,
// which are used once, counter-clockwise along the ring: the triangles then tile the domain
// without gaps or overlaps (given positive areas summing to the domain's area).
void ExpectManifoldRing(const Tessellation& t) {
  std::map<std::pair<uint32_t, uint32_t>, int> directed;
  for (const auto& tri : t.triangles)
    for (int e = 0; e < 3; ++e) ++directed[{tri[e], tri[(e + 1) % 3]}];
  std::set<std::pair<uint32_t, uint32_t>> ring;
  for (int i = 0; i < t.numBoundary; ++i)
    ring.insert({uint32_t(i), uint32_t((i + 1) % t.numBoundary)});
  for (const auto& [edge, count] : directed) {
    EXPECT_EQ(count, 1) << "edge " << edge.first << "→" << edge.second << " used twice";
    const bool reverse = directed.count({edge.second, edge.first}) > 0;
    if (ring.count(edge)) {
      EXPECT_FALSE(reverse) << "boundary edge used from outside";
    } else {
      EXPECT_TRUE(reverse) << "interior edge " << edge.first << "→" << edge.second
                           << " has no twin: a crack";
    }
  }
  for (const auto& e : ring) EXPECT_TRUE(directed.count(e)) << "ring edge missing";
}

void ExpectValid(const Tessellation& t, double domainArea) {
  double sum = 0.0;
  for (const auto& tri : t.triangles) {
    const double a = SignedArea(t, tri);
    // No degenerate triangles in parameter space: the smallest legal one has legs of
    // 1/kMaxTessellationRate, so 1e-9 is far below any real one and far above rounding.
    EXPECT_GT(a, 1e-9) << "triangle " << tri[0] << "," << tri[1] << "," << tri[2];
    sum += a;
  }
  // 1e-12: a sum of at most ~10^5 areas each exact to a few ulps.
  EXPECT_NEAR(sum, domainArea, 1e-12);
  ExpectManifoldRing(t);
}

TEST(TessellationTest, QuadBoundaryPointsAtExactRatios) {
  const std::array<int, 4> rates{3, 5, 7, 2};
  const Tessellation t = TessellateQuad(rates, 6, 4);
  ASSERT_EQ(t.numBoundary, 3 + 5 + 7 + 2);
  for (int k = 0; k <= 3; ++k) EXPECT_EQ(t.uv[t.BoundaryIndex(0, k)], glm::dvec2(k / 3.0, 0.0));
  for (int k = 0; k <= 5; ++k) EXPECT_EQ(t.uv[t.BoundaryIndex(1, k)], glm::dvec2(1.0, k / 5.0));
  for (int k = 0; k <= 7; ++k)
    EXPECT_EQ(t.uv[t.BoundaryIndex(2, k)], glm::dvec2((7 - k) / 7.0, 1.0));
  for (int k = 0; k <= 2; ++k)
    EXPECT_EQ(t.uv[t.BoundaryIndex(3, k)], glm::dvec2(0.0, (2 - k) / 2.0));
  // Corners, counter-clockwise from (0,0).
  EXPECT_EQ(t.uv[t.BoundaryIndex(1, 0)], glm::dvec2(1.0, 0.0));
  EXPECT_EQ(t.uv[t.BoundaryIndex(3, 2)], glm::dvec2(0.0, 0.0));
}

TEST(TessellationTest, TriangleBoundaryPointsAtExactRatios) {
  const Tessellation t = TessellateTriangle({4, 3, 6}, 6);
  ASSERT_EQ(t.numBoundary, 13);
  for (int k = 0; k <= 4; ++k) EXPECT_EQ(t.uv[t.BoundaryIndex(0, k)], glm::dvec2(k / 4.0, 0.0));
  for (int k = 0; k <= 3; ++k)
    EXPECT_EQ(t.uv[t.BoundaryIndex(1, k)], glm::dvec2((3 - k) / 3.0, k / 3.0));
  for (int k = 0; k <= 6; ++k)
    EXPECT_EQ(t.uv[t.BoundaryIndex(2, k)], glm::dvec2(0.0, (6 - k) / 6.0));
}

TEST(TessellationTest, RandomQuadsTileTheSquare) {
  std::mt19937 rng(1234);
  std::uniform_int_distribution<int> rate(1, 40);
  for (int iter = 0; iter < 300; ++iter) {
    const std::array<int, 4> r{rate(rng), rate(rng), rate(rng), rate(rng)};
    const int iu = iter % 3 == 0 ? 0 : rate(rng), iv = iter % 3 == 0 ? 0 : rate(rng);
    const Tessellation t = TessellateDomain(PatchDomain::Quad, r, {iu, iv});
    SCOPED_TRACE(testing::Message() << "rates " << r[0] << " " << r[1] << " " << r[2] << " " << r[3]
                                    << " inner " << iu << " " << iv);
    ExpectValid(t, 1.0);
  }
}

TEST(TessellationTest, RandomTrianglesTileTheTriangle) {
  std::mt19937 rng(99);
  std::uniform_int_distribution<int> rate(1, 40);
  for (int iter = 0; iter < 300; ++iter) {
    const std::array<int, 4> r{rate(rng), rate(rng), rate(rng), 0};
    const int in = iter % 2 == 0 ? 0 : rate(rng);
    const Tessellation t = TessellateDomain(PatchDomain::Triangle, r, {in, 0});
    SCOPED_TRACE(testing::Message()
                 << "rates " << r[0] << " " << r[1] << " " << r[2] << " inner " << in);
    ExpectValid(t, 0.5);
  }
}

TEST(TessellationTest, AllRatesOneIsMinimal) {
  const Tessellation q = TessellateQuad({1, 1, 1, 1}, 1, 1);
  EXPECT_EQ(q.uv.size(), 4u);
  EXPECT_EQ(q.triangles.size(), 2u);
  ExpectValid(q, 1.0);
  const Tessellation t = TessellateTriangle({1, 1, 1}, 1);
  EXPECT_EQ(t.triangles.size(), 1u);
  ExpectValid(t, 0.5);
}

TEST(TessellationTest, CollapsedEdgeAtRateOneFansToOneCorner) {
  // A teapot-bottom-like patch: edge 0 collapses to a point and gets rate 1. Its only boundary
  // segment is (0,0)→(1,0), used by exactly one triangle (degenerate in 3D, not in uv).
  const Tessellation t = TessellateQuad({1, 8, 8, 8}, 8, 8);
  ExpectValid(t, 1.0);
  int onEdge0 = 0;
  for (const auto& tri : t.triangles)
    for (int e = 0; e < 3; ++e)
      if (tri[e] == uint32_t(t.BoundaryIndex(0, 0)) &&
          tri[(e + 1) % 3] == uint32_t(t.BoundaryIndex(0, 1)))
        ++onEdge0;
  EXPECT_EQ(onEdge0, 1);
}

TEST(TessellationTest, NeighbouringQuadsShareMirroredBoundary) {
  // Quad A's u=1 edge (edge 1, v rising) is quad B's u=0 edge (edge 3, v falling). With equal
  // rates the v parameters must be bit-identical, point k of A matching point r−k of B.
  for (int r = 1; r <= 64; ++r) {
    const Tessellation a = TessellateQuad({5, r, 3, 2}, 0, 0);
    const Tessellation b = TessellateQuad({7, 4, 9, r}, 0, 0);
    for (int k = 0; k <= r; ++k) {
      const glm::dvec2 pa = a.uv[a.BoundaryIndex(1, k)];
      const glm::dvec2 pb = b.uv[b.BoundaryIndex(3, r - k)];
      EXPECT_EQ(pa.x, 1.0);
      EXPECT_EQ(pb.x, 0.0);
      EXPECT_EQ(pa.y, pb.y) << "rate " << r << " point " << k;
    }
  }
}

}  // namespace
}  // namespace patchlight
