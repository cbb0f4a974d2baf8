// Parameter-space tessellation: an inner regular grid plus a stitched boundary strip.
//
// The ring of boundary points is laid at exactly k/rate along each edge; the inner grid sits
// one inner step inside the domain. Each side of the domain is then a convex trapezoid between
// the outer polyline (the edge) and the inner polyline (the grid's outermost row), and a
// monotone "zipper" over the two polylines triangulates it without overlaps or inversions
// (every triangle has two vertices on one polyline and its apex on the other).
#include "surfaces/tessellation.h"

#include <algorithm>
#include <cassert>

namespace patchlight {
namespace {

// A polyline of point indices with their parameter t along the side's direction.
struct Chain {
  std::vector<uint32_t> index;
  std::vector<double> t;
  void Add(uint32_t i, double ti) {
    index.push_back(i);
    t.push_back(ti);
  }
};

// Zipper between the outer chain a (along the edge, interior on its left) and the inner chain
// b (same direction). Advances whichever chain's next segment has the smaller midpoint, which
// keeps the triangles close to the edge-normal direction. Emits counter-clockwise triangles.
void Stitch(const Chain& a, const Chain& b, std::vector<std::array<uint32_t, 3>>& out) {
  size_t i = 0, j = 0;
  const size_t m = a.index.size() - 1, n = b.index.size() - 1;
  while (i < m || j < n) {
    bool advanceOuter;
    if (i == m) {
      advanceOuter = false;
    } else if (j == n) {
      advanceOuter = true;
    } else {
      advanceOuter = (a.t[i] + a.t[i + 1]) <= (b.t[j] + b.t[j + 1]);
    }
    if (advanceOuter) {
      out.push_back({a.index[i], a.index[i + 1], b.index[j]});
      ++i;
    } else {
      out.push_back({a.index[i], b.index[j + 1], b.index[j]});
      ++j;
    }
  }
}

// Lays the boundary ring; `corner(e)` and `dir(e)` describe edge e as corner + s·dir, but the
// coordinates are written from integer ratios so that they are exactly j/r.
void LayRing(Tessellation& t, const std::array<int, 4>& rates, int numEdges, bool triangle) {
  t.numEdges = numEdges;
  t.edgeRates = rates;
  int start = 0;
  for (int e = 0; e < numEdges; ++e) {
    t.edgeStart[e] = start;
    const int r = rates[e];
    const double rd = r;
    for (int k = 0; k < r; ++k) {
      const double s = double(k) / rd;         // k/r along the edge
      const double sRev = double(r - k) / rd;  // (r−k)/r, exact, not 1 − k/r
      glm::dvec2 p;
      if (!triangle) {
        switch (e) {
          case 0:
            p = {s, 0.0};
            break;
          case 1:
            p = {1.0, s};
            break;
          case 2:
            p = {sRev, 1.0};
            break;
          default:
            p = {0.0, sRev};
            break;
        }
      } else {
        switch (e) {
          case 0:
            p = {s, 0.0};
            break;
          case 1:
            p = {sRev, s};
            break;
          default:
            p = {0.0, sRev};
            break;
        }
      }
      t.uv.push_back(p);
    }
    start += r;
  }
  t.numBoundary = start;
}

// The outer chain of edge e: its points k = 0..rate with t = k/rate.
Chain OuterChain(const Tessellation& t, int e) {
  Chain c;
  const int r = t.edgeRates[e];
  for (int k = 0; k <= r; ++k) c.Add(uint32_t(t.BoundaryIndex(e, k)), double(k) / double(r));
  return c;
}

}  // namespace

Tessellation TessellateQuad(const std::array<int, 4>& edgeRates, int innerU, int innerV) {
  for ([[maybe_unused]] int r : edgeRates) assert(r >= 1 && r <= kMaxTessellationRate);
  Tessellation t;
  LayRing(t, edgeRates, 4, false);
  const bool allOne =
      edgeRates[0] == 1 && edgeRates[1] == 1 && edgeRates[2] == 1 && edgeRates[3] == 1;
  if (allOne && innerU <= 1 && innerV <= 1) {
    t.triangles = {{0, 1, 2}, {0, 2, 3}};
    return t;
  }
  const int nu = std::clamp(innerU, 2, kMaxTessellationRate);
  const int nv = std::clamp(innerV, 2, kMaxTessellationRate);

  // Inner grid: points (i/nu, j/nv) for 1 ≤ i ≤ nu−1, 1 ≤ j ≤ nv−1.
  const uint32_t base = uint32_t(t.uv.size());
  auto inner = [&](int i, int j) { return base + uint32_t((j - 1) * (nu - 1) + (i - 1)); };
  for (int j = 1; j < nv; ++j)
    for (int i = 1; i < nu; ++i) t.uv.push_back({double(i) / nu, double(j) / nv});
  t.triangles.reserve(size_t(2) * nu * nv + 2 * size_t(t.numBoundary));
  for (int j = 1; j + 1 < nv; ++j) {
    for (int i = 1; i + 1 < nu; ++i) {
      const uint32_t a = inner(i, j), b = inner(i + 1, j), c = inner(i + 1, j + 1),
                     d = inner(i, j + 1);
      t.triangles.push_back({a, b, c});
      t.triangles.push_back({a, c, d});
    }
  }

  // Inner ring, one chain per side, running in the same direction as the outer edge.
  std::array<Chain, 4> in;
  for (int i = 1; i < nu; ++i) in[0].Add(inner(i, 1), double(i) / nu);
  for (int j = 1; j < nv; ++j) in[1].Add(inner(nu - 1, j), double(j) / nv);
  for (int i = nu - 1; i >= 1; --i) in[2].Add(inner(i, nv - 1), 1.0 - double(i) / nu);
  for (int j = nv - 1; j >= 1; --j) in[3].Add(inner(1, j), 1.0 - double(j) / nv);
  for (int e = 0; e < 4; ++e) Stitch(OuterChain(t, e), in[e], t.triangles);
  return t;
}

Tessellation TessellateTriangle(const std::array<int, 3>& edgeRates, int innerRate) {
  for ([[maybe_unused]] int r : edgeRates) assert(r >= 1 && r <= kMaxTessellationRate);
  Tessellation t;
  LayRing(t, {edgeRates[0], edgeRates[1], edgeRates[2], 0}, 3, true);
  const bool allOne = edgeRates[0] == 1 && edgeRates[1] == 1 && edgeRates[2] == 1;
  if (allOne && innerRate <= 1) {
    t.triangles = {{0, 1, 2}};
    return t;
  }
  const int n = std::clamp(innerRate, 3, kMaxTessellationRate);

  // Inner points (i/n, j/n) with i, j ≥ 1 and i + j ≤ n − 1, indexed through a table.
  std::vector<uint32_t> table(size_t(n + 1) * (n + 1), UINT32_MAX);
  auto at = [&](int i, int j) -> uint32_t& { return table[size_t(j) * (n + 1) + i]; };
  for (int j = 1; j < n; ++j) {
    for (int i = 1; i + j <= n - 1; ++i) {
      at(i, j) = uint32_t(t.uv.size());
      t.uv.push_back({double(i) / n, double(j) / n});
    }
  }
  auto interior = [&](int i, int j) { return i >= 1 && j >= 1 && i + j <= n - 1; };
  for (int j = 1; j < n; ++j) {
    for (int i = 1; i + j <= n - 1; ++i) {
      if (interior(i + 1, j) && interior(i, j + 1))
        t.triangles.push_back({at(i, j), at(i + 1, j), at(i, j + 1)});
      if (interior(i + 1, j + 1))
        t.triangles.push_back({at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  }

  std::array<Chain, 3> in;
  for (int i = 1; i <= n - 2; ++i) in[0].Add(at(i, 1), double(i) / n);
  for (int i = n - 2; i >= 1; --i) in[1].Add(at(i, n - 1 - i), double(n - 1 - i) / n);
  for (int j = n - 2; j >= 1; --j) in[2].Add(at(1, j), 1.0 - double(j) / n);
  for (int e = 0; e < 3; ++e) Stitch(OuterChain(t, e), in[e], t.triangles);
  return t;
}

Tessellation TessellateDomain(PatchDomain domain, const std::array<int, 4>& edgeRates,
                              std::array<int, 2> inner) {
  if (domain == PatchDomain::Quad) {
    if (inner[0] <= 0 || inner[1] <= 0) inner = QuadInnerRates(edgeRates);
    return TessellateQuad(edgeRates, inner[0], inner[1]);
  }
  const std::array<int, 3> r{edgeRates[0], edgeRates[1], edgeRates[2]};
  const int n = inner[0] > 0 ? inner[0] : std::max({r[0], r[1], r[2]});
  return TessellateTriangle(r, n);
}

}  // namespace patchlight
