// Subdivision surfaces, the faces' own properties: N-gons as sub-face patches, watertight shared
// edges, Bfr's tiled coordinates, derivatives against finite differences, every test shape's
// normals and orientation, the bilinear scheme, holes, the info counts, concurrent evaluation,
// and bad cages. The oracle tests are in tests/subdivision_surface_test.cpp.
#include "surfaces/subdivision_surface.h"

#include "tests/subdiv_test_data.h"
#include "tests/subdivision_oracle.h"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vector_relational.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <string>
#include <thread>
#include <vector>

namespace patchlight {
namespace {

using namespace subdiv_oracle;  // NOLINT: the shared builders and the Far oracle

// --- Code meshes with N-gons ---------------------------------------------------------------

// A pentagonal prism: two pentagons (faces 0, 1) and five quads, counter-clockwise from
// outside. Under Catmull-Clark each pentagon is 5 quad sub-face patches.
ObjCage PentagonPrism() {
  ObjCage cage;
  cage.name = "prism";
  for (int level = 0; level < 2; ++level)
    for (int k = 0; k < 5; ++k) {
      const double a = 2.0 * M_PI * k / 5.0 + 0.3 * level;  // twisted: no symmetry
      cage.positions.emplace_back(std::cos(a), std::sin(a) * (1.0 + 0.2 * level), 1.5 * level);
    }
  auto face = [&](std::vector<int> v) {
    cage.faceSizes.push_back(static_cast<int>(v.size()));
    cage.faceLines.push_back(cage.NumFaces());
    cage.faceIndices.insert(cage.faceIndices.end(), v.begin(), v.end());
  };
  face({4, 3, 2, 1, 0});  // bottom, seen from below
  face({5, 6, 7, 8, 9});  // top
  for (int k = 0; k < 5; ++k) face({k, (k + 1) % 5, 5 + (k + 1) % 5, 5 + k});
  return cage;
}

// --- Watertightness ------------------------------------------------------------------------

// Every patch edge as a pair of corner ids (a cage vertex, an edge midpoint or a face centre),
// so that the two patches meeting along an edge name it alike.
struct PatchEdge {
  int patch = 0;
  glm::dvec2 from, to;           // the edge in the patch's (u,v), from the smaller id
  std::pair<int, int> cageEdge;  // the cage edge it lies on; (-1,-1) inside a face
};

std::map<std::pair<int64_t, int64_t>, std::vector<PatchEdge>> PatchEdges(
    const ObjCage& cage, const SubdivisionSurface& s) {
  auto vertexId = [](int v) { return int64_t(v); };
  auto midId = [](int a, int b) {
    return (int64_t(1) << 50) + (int64_t(std::min(a, b)) << 24) + std::max(a, b);
  };
  auto centreId = [](int f) { return (int64_t(2) << 50) + f; };
  static constexpr glm::dvec2 kQuad[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  static constexpr glm::dvec2 kTri[3] = {{0, 0}, {1, 0}, {0, 1}};
  std::map<std::pair<int64_t, int64_t>, std::vector<PatchEdge>> edges;
  auto add = [&](int patch, int64_t a, int64_t b, glm::dvec2 ua, glm::dvec2 ub,
                 std::pair<int, int> cageEdge) {
    edges[{std::min(a, b), std::max(a, b)}].push_back(a < b ? PatchEdge{patch, ua, ub, cageEdge}
                                                            : PatchEdge{patch, ub, ua, cageEdge});
  };
  for (int f = 0, offset = 0; f < cage.NumFaces(); offset += cage.faceSizes[f++]) {
    const int n = cage.faceSizes[f];
    const int* v = &cage.faceIndices[offset];
    if (n == 3 && s.NumFacePatches(f) == 1) {  // a Loop triangle
      for (int e = 0; e < 3; ++e)
        add(s.FacePatch(f), vertexId(v[e]), vertexId(v[(e + 1) % 3]), kTri[e], kTri[(e + 1) % 3],
            {v[e], v[(e + 1) % 3]});
    } else if (n == 4) {  // one patch, or four quadrants over the face's (u,v) halved
      // Ids and cage edges by face coordinate, in halves: (0..2, 0..2).
      auto id = [&](int a, int b) -> int64_t {
        static constexpr int kCorner[3][3] = {{0, -1, 3}, {-1, -1, -1}, {1, -1, 2}};
        if (kCorner[a][b] >= 0) return vertexId(v[kCorner[a][b]]);
        if (a == 1 && b == 1) return centreId(f);
        if (b == 0) return midId(v[0], v[1]);
        if (a == 2) return midId(v[1], v[2]);
        if (b == 2) return midId(v[2], v[3]);
        return midId(v[3], v[0]);
      };
      auto side = [&](glm::ivec2 p, glm::ivec2 q) -> std::pair<int, int> {
        if (p.y == 0 && q.y == 0) return {v[0], v[1]};
        if (p.x == 2 && q.x == 2) return {v[1], v[2]};
        if (p.y == 2 && q.y == 2) return {v[2], v[3]};
        if (p.x == 0 && q.x == 0) return {v[3], v[0]};
        return {-1, -1};
      };
      const int count = s.NumFacePatches(f);
      for (int k = 0; k < count; ++k) {
        static constexpr glm::ivec2 kOrigin[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
        const int scale = count == 1 ? 2 : 1;
        const glm::ivec2 o = count == 1 ? glm::ivec2(0) : kOrigin[k];
        for (int e = 0; e < 4; ++e) {
          const glm::ivec2 p = o + scale * glm::ivec2(kQuad[e]);
          const glm::ivec2 q = o + scale * glm::ivec2(kQuad[(e + 1) % 4]);
          add(s.FacePatch(f, k), id(p.x, p.y), id(q.x, q.y), kQuad[e], kQuad[(e + 1) % 4],
              side(p, q));
        }
      }
    } else {  // Bfr sub-faces
      for (int k = 0; k < s.NumFacePatches(f); ++k) {
        const int next = v[(k + 1) % n], prev = v[(k + n - 1) % n];
        const int64_t c[4] = {vertexId(v[k]), midId(v[k], next), centreId(f), midId(prev, v[k])};
        const int patch = s.FacePatch(f, k);
        add(patch, c[0], c[1], kQuad[0], kQuad[1], {v[k], next});
        add(patch, c[1], c[2], kQuad[1], kQuad[2], {-1, -1});
        add(patch, c[2], c[3], kQuad[2], kQuad[3], {-1, -1});
        add(patch, c[3], c[0], kQuad[3], kQuad[0], {prev, v[k]});
      }
    }
  }
  return edges;
}

TEST(SubdivisionSurface, SharedEdgesEvaluateToTheSamePointsFromBothSides) {
  std::vector<std::pair<std::string, ObjCage>> cages;
  for (const char* name : {"catmark_cube", "catmark_pyramid", "catmark_gregory_test1",
                           "catmark_xord_interior", "catmark_cube_creases0", "catmark_car",
                           "loop_icosahedron", "loop_cube_creases0", "bilinear_cube"})
    cages.emplace_back(name, LoadCage(name));
  cages.emplace_back("prism", PentagonPrism());
  // catmark_chaikin1's creases under the uniform ("normal") rule, i.e. catmark_chaikin0; the
  // Chaikin rule itself is the known Bfr mismatch below.
  cages.emplace_back("catmark_chaikin0", LoadCage("catmark_chaikin1"));
  cages.back().second.creaseMethod = CreaseMethod::Normal;
  for (const auto& [name, cage] : cages) {
    auto s = Build(cage, SubdivisionOptions{.scheme = SchemeOf(name)});
    ASSERT_TRUE(s) << name;
    // Cage edges used by one face: the only places a patch edge may go unmatched.
    std::map<std::pair<int, int>, int> uses;
    for (int f = 0, offset = 0; f < cage.NumFaces(); offset += cage.faceSizes[f++])
      for (int k = 0; k < cage.faceSizes[f]; ++k) {
        const int a = cage.faceIndices[offset + k];
        const int b = cage.faceIndices[offset + (k + 1) % cage.faceSizes[f]];
        ++uses[{std::min(a, b), std::max(a, b)}];
      }
    const double size = Size(*s);
    double worst = 0.0;
    int shared = 0;
    for (const auto& [key, list] : PatchEdges(cage, *s)) {
      ASSERT_LE(list.size(), 2u) << name;
      if (list.size() == 1) {
        const auto [a, b] = list[0].cageEdge;
        ASSERT_GE(a, 0) << name << ": an edge inside a face has one patch";
        EXPECT_EQ((uses[{std::min(a, b), std::max(a, b)}]), 1) << name;
        continue;
      }
      ++shared;
      for (int j = 0; j <= 16; ++j) {
        const double t = j / 16.0;
        const PatchEdge &e0 = list[0], &e1 = list[1];
        const glm::dvec3 p0 = s->EvaluateOne(e0.patch, glm::mix(e0.from, e0.to, t)).P;
        const glm::dvec3 p1 = s->EvaluateOne(e1.patch, glm::mix(e1.from, e1.to, t)).P;
        worst = std::max(worst, glm::length(p0 - p1) / size);
      }
    }
    EXPECT_GT(shared, 0) << name;
    // 1e-12 × size: the same limit curve evaluated from two patch representations, rounding
    // only (measured ≤ 4.4e-16, catmark_car).
    EXPECT_LT(worst, 1e-12) << name;
  }
}

TEST(SubdivisionSurface, KnownBfrChaikinMismatchIsPinned) {
  // OpenSubdiv 3.5's Bfr gets face 11 of catmark_chaikin1 (22 23 1 0: all four edges
  // semi-sharp 5, Chaikin rule) wrong: at its corners 0 and 1 it is 1.7e-3 away from Far's
  // Chaikin limit, which faces 0, 12 and 17 match to 1e-15. Under the uniform rule all agree
  // (the watertightness test above). Pinned so that a fixed OpenSubdiv shows up here.
  const ObjCage cage = LoadCage("catmark_chaikin1");
  ASSERT_EQ(cage.creaseMethod, CreaseMethod::Chaikin);
  auto s = Build(cage, {});
  ASSERT_TRUE(s);
  const FarRefinement far = RefineUniform(cage, SubdivisionScheme::Catmark, 7);  // past sharpness 5
  const glm::dvec3 limit0 = far.limit[Descendant(*far.refiner, 0, 7)].p;
  auto at = [&](int face, int corner) {
    const auto [patch, uv] = CornerPatch(*s, face, corner, 4);
    return s->EvaluateOne(patch, uv).P;
  };
  EXPECT_LT(glm::length(at(0, 0) - limit0), 1e-12);    // face 0 = (0 1 3 2)
  EXPECT_LT(glm::length(at(17, 1) - limit0), 1e-12);   // face 17 = (22 0 2 20)
  const double bad = glm::length(at(11, 3) - limit0);  // face 11 = (22 23 1 0)
  EXPECT_GT(bad, 1e-4);
  EXPECT_LT(bad, 1e-2);
}

// --- Sub-faces, EvaluateFace, derivatives --------------------------------------------------

TEST(SubdivisionSurface, PentagonsAreFiveSubFacePatches) {
  auto s = Build(PentagonPrism(), {});
  ASSERT_TRUE(s);
  EXPECT_EQ(s->NumFaces(), 7);
  // 2 pentagons × 5 sub-faces, 5 quads × 4 quadrants (conforming with the sub-faces).
  EXPECT_EQ(s->NumPatches(), 5 + 5 + 5 * 4);
  EXPECT_EQ(s->Info().patches, 30);
  for (int f : {0, 1}) {
    EXPECT_EQ(s->NumFacePatches(f), 5);
    for (int k = 0; k < 5; ++k) {
      const int p = s->FacePatch(f, k);
      EXPECT_EQ(s->PatchFace(p).face, f);
      EXPECT_EQ(s->PatchFace(p).subFace, k);
      EXPECT_EQ(s->Domain(p), PatchDomain::Quad);
    }
    // All sub-faces meet at the face centre, (1,1) of each.
    const glm::dvec3 centre = s->EvaluateOne(s->FacePatch(f, 0), {1, 1}).P;
    for (int k = 1; k < 5; ++k)
      EXPECT_LT(glm::length(s->EvaluateOne(s->FacePatch(f, k), {1, 1}).P - centre), 1e-13);
  }
  EXPECT_EQ(s->FacePatch(0, 5), -1);
  EXPECT_TRUE(s->FaceHasSubFaces(0));
  EXPECT_FALSE(s->FaceHasSubFaces(2));
  EXPECT_EQ(s->NumFacePatches(2), 4);
  EXPECT_EQ(s->FacePatch(2, 4), -1);
  // Quadrant k of a quad is the face's (u,v) halved toward corner k.
  const int quad = 3;
  const glm::dvec2 origin[4] = {{0, 0}, {0.5, 0}, {0.5, 0.5}, {0, 0.5}};
  for (int k = 0; k < 4; ++k) {
    const glm::dvec2 st(0.3, 0.6), uv = origin[k] + 0.5 * st;
    SurfaceSample whole;
    s->EvaluateFace(quad, std::span(&uv, 1), std::span(&whole, 1));
    const SurfaceSample part = s->EvaluateOne(s->FacePatch(quad, k), st);
    EXPECT_LT(glm::length(whole.P - part.P), 1e-13);
    EXPECT_LT(glm::length(whole.dPdu - 2.0 * part.dPdu), 1e-12);
    EXPECT_LT(glm::length(whole.N - part.N), 1e-13);
  }
}

TEST(SubdivisionSurface, EvaluateFaceUsesBfrTiledCoordinates) {
  auto s = Build(PentagonPrism(), {});
  ASSERT_TRUE(s);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  // The pentagon's tiling is 3 wide (Bfr: d = 3 for 5..9 sides): sub-face k at
  // (k mod 3, k div 3) + ½·[0,1]².
  for (int k = 0; k < 5; ++k) {
    for (int n = 0; n < 10; ++n) {
      const glm::dvec2 st(unit(rng), unit(rng));
      const glm::dvec2 tiled = glm::dvec2(k % 3, k / 3) + 0.5 * st;
      SurfaceSample whole, part;
      SecondDerivatives wholeD2, partD2;
      s->EvaluateFace(1, std::span(&tiled, 1), std::span(&whole, 1), std::span(&wholeD2, 1));
      s->Evaluate(s->FacePatch(1, k), std::span(&st, 1), std::span(&part, 1),
                  std::span(&partD2, 1));
      // The same evaluation; derivatives with respect to tiled (u,v) are twice those in the
      // normalized sub-face, second derivatives four times (1e-12: rounding of the scaling).
      EXPECT_LT(glm::length(whole.P - part.P), 1e-13);
      EXPECT_LT(glm::length(whole.dPdu - 2.0 * part.dPdu), 1e-12);
      EXPECT_LT(glm::length(whole.dPdv - 2.0 * part.dPdv), 1e-12);
      EXPECT_LT(glm::length(wholeD2.d2Pduv - 4.0 * partD2.d2Pduv), 1e-11);
      EXPECT_LT(glm::length(whole.N - part.N), 1e-13);
    }
  }
  // In an all-quad mesh EvaluateFace of a quad is its one patch.
  auto cube = Load("catmark_cube");
  const glm::dvec2 uv(0.3, 0.8);
  SurfaceSample a;
  cube->EvaluateFace(3, std::span(&uv, 1), std::span(&a, 1));
  EXPECT_EQ(a.P, cube->EvaluateOne(cube->FacePatch(3), uv).P);
  // Far out of the domain and NaN are clamped, never undefined.
  for (const glm::dvec2 bad :
       {glm::dvec2(-5, 7), glm::dvec2(9, -3), glm::dvec2(NAN, 0.2), glm::dvec2(1e300, -1e300)}) {
    SurfaceSample out;
    s->EvaluateFace(0, std::span(&bad, 1), std::span(&out, 1));
    EXPECT_TRUE(std::isfinite(out.P.x + out.P.y + out.P.z + out.N.x + out.N.y + out.N.z));
    EXPECT_TRUE(out.normalDefined);
    const SurfaceSample clamped = s->EvaluateOne(0, bad);
    EXPECT_TRUE(std::isfinite(clamped.P.x + clamped.N.x));
  }
}

// Central differences of P (and of the first derivatives) at one point against the analytic
// derivatives: the largest mismatch of first derivatives, relative to |dPdu| + |dPdv|, and of
// second derivatives, relative to the size.
std::pair<double, double> FiniteDifferenceMismatch(const PatchSet& s, int p, glm::dvec2 uv,
                                                   double size) {
  constexpr double h = 1e-6;
  SecondDerivatives d2;
  SurfaceSample c;
  s.Evaluate(p, std::span(&uv, 1), std::span(&c, 1), std::span(&d2, 1));
  const SurfaceSample u0 = s.EvaluateOne(p, uv - glm::dvec2(h, 0));
  const SurfaceSample u1 = s.EvaluateOne(p, uv + glm::dvec2(h, 0));
  const SurfaceSample v0 = s.EvaluateOne(p, uv - glm::dvec2(0, h));
  const SurfaceSample v1 = s.EvaluateOne(p, uv + glm::dvec2(0, h));
  const double first = std::max(glm::length((u1.P - u0.P) / (2 * h) - c.dPdu),
                                glm::length((v1.P - v0.P) / (2 * h) - c.dPdv)) /
                       (glm::length(c.dPdu) + glm::length(c.dPdv));
  const double second = std::max({glm::length((u1.dPdu - u0.dPdu) / (2 * h) - d2.d2Pduu),
                                  glm::length((v1.dPdu - v0.dPdu) / (2 * h) - d2.d2Pduv),
                                  glm::length((v1.dPdv - v0.dPdv) / (2 * h) - d2.d2Pdvv)}) /
                        size;
  return {first, second};
}

TEST(SubdivisionSurface, DerivativesMatchFiniteDifferences) {
  // Points away from extraordinary corners, where Bfr's patches are polynomial (B-spline,
  // box-spline, bilinear) and its derivatives exact; this holds the sub-face and quadrant
  // scalings (½, ¼) to account. Quad faces: [0.3,0.7]² avoids the ¼ corner squares of
  // approximation level 2; Loop: near the centroid, inside the middle (rotated) sub-triangle
  // whose second derivatives OpenSubdiv gets with the wrong sign (fixed in the library).
  struct Case {
    std::string name;
    std::unique_ptr<SubdivisionSurface> s;
    double lo, hi;
  };
  std::vector<Case> cases;
  cases.push_back({"prism", Build(PentagonPrism(), {}), 0.6, 0.95});
  for (const char* name : {"catmark_cube", "catmark_torus", "catmark_cube_creases0",
                           "bilinear_cube", "catmark_xord_interior"})
    cases.push_back({name, Load(name), 0.3, 0.7});
  cases.push_back({"loop_icosahedron", Load("loop_icosahedron"), 0.3, 0.36});
  std::mt19937 rng(5);
  for (const auto& [name, s, lo, hi] : cases) {
    ASSERT_TRUE(s);
    const std::pair<double, double> range(lo, hi);
    std::uniform_real_distribution<double> in(range.first, range.second);
    const double size = Size(*s);
    for (int p = 0; p < s->NumPatches(); ++p) {
      glm::dvec2 uv(in(rng), in(rng));
      if (name == "prism") {
        // Quadrants only (the pentagons' sub-faces meet extraordinary points at both their
        // vertex and centre corners): face coordinates in [0.3,0.7]², i.e. the quadrant's
        // half toward the face centre.
        if (s->NumFacePatches(s->PatchFace(p).face) != 4) continue;
        const int k = s->PatchFace(p).subFace;
        const bool right = k == 1 || k == 2, top = k == 2 || k == 3;
        uv = glm::dvec2(right ? 1.0 - uv.x : uv.x, top ? 1.0 - uv.y : uv.y);
      }
      const auto [first, second] = FiniteDifferenceMismatch(*s, p, uv, size);
      // Truncation h²·|d³P| ≈ 1e-12 and rounding 1e-16/h ≈ 1e-10 (first), 1e-16·size/h² is
      // avoided by differencing the analytic first derivatives (second): 1e-7 and 1e-6.
      EXPECT_LT(first, 1e-7) << name << " patch " << p;
      EXPECT_LT(second, 1e-6) << name << " patch " << p;
    }
  }
}

TEST(SubdivisionSurface, GregoryCornerDerivativesAreBfrsApproximation) {
  // Inside the Gregory patch at an extraordinary corner (u,v < ¼ at level 2) OpenSubdiv's
  // derivatives ignore the rational weights' own derivatives: not exact, but close. This pins
  // down how close (measured 0.7% on the cube, 1.3% on the icosahedron, relative to
  // |dPdu| + |dPdv|), so a change in Bfr shows up here.
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> corner(0.02, 0.2);
  for (const char* name : {"catmark_cube", "loop_icosahedron"}) {
    auto s = Load(name);
    ASSERT_TRUE(s);
    double worst = 0.0;
    for (int p = 0; p < s->NumPatches(); ++p)
      for (int k = 0; k < 4; ++k)
        worst = std::max(
            worst, FiniteDifferenceMismatch(*s, p, {corner(rng), corner(rng)}, Size(*s)).first);
    EXPECT_GT(worst, 1e-6) << name;  // if this fails, Bfr now differentiates exactly
    EXPECT_LT(worst, 0.05) << name;
  }
}

// --- Whole-model properties ----------------------------------------------------------------

TEST(SubdivisionSurface, EveryShapeEvaluatesToUnitPerpendicularNormals) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const std::string& name : kAllShapes) {
    auto s = Load(name);
    ASSERT_TRUE(s) << name;
    ASSERT_GT(s->NumPatches(), 0) << name;
    int failures = 0;
    for (int p = 0; p < s->NumPatches() && failures < 5; ++p) {
      const bool tri = s->Domain(p) == PatchDomain::Triangle;
      // Corners, edge midpoints, the centre and random interior points.
      std::vector<glm::dvec2> uv =
          tri ? std::vector<glm::dvec2>{{0, 0},   {1, 0},  {0, 1},          {.5, 0},
                                        {.5, .5}, {0, .5}, {1 / 3., 1 / 3.}}
              : std::vector<glm::dvec2>{{0, 0},  {1, 0},  {1, 1},  {0, 1},  {.5, 0},
                                        {1, .5}, {.5, 1}, {0, .5}, {.5, .5}};
      for (int k = 0; k < 8; ++k) {
        glm::dvec2 r(unit(rng), unit(rng));
        if (tri && r.x + r.y > 1) r = glm::dvec2(1) - r;
        uv.push_back(r);
      }
      std::vector<SurfaceSample> out(uv.size());
      s->Evaluate(p, uv, out);
      const Bounds3 bounds = s->PatchBounds(p);
      const double slack = 1e-12 * glm::length(bounds.Diagonal());
      for (size_t k = 0; k < uv.size(); ++k) {
        const SurfaceSample& o = out[k];
        const bool finite = std::isfinite(o.P.x + o.P.y + o.P.z + o.N.x + o.N.y + o.N.z + o.dPdu.x +
                                          o.dPdu.y + o.dPdu.z + o.dPdv.x + o.dPdv.y + o.dPdv.z);
        const glm::dvec3 cross = glm::cross(o.dPdu, o.dPdv);
        const double du = glm::length(o.dPdu), dv = glm::length(o.dPdv);
        // Unit: 1e-12 (one normalization). Perpendicular where dPdu × dPdv is not degenerate
        // (elsewhere N is the second-order limit): |N·dPdu| ≤ 1e-10·|dPdu|, rounding of a
        // normalized cross product.
        const bool regular = glm::length(cross) > 1e-6 * du * dv;
        const bool ok = finite && o.normalDefined && std::abs(glm::length(o.N) - 1.0) < 1e-12 &&
                        (!regular || (std::abs(glm::dot(o.N, o.dPdu)) <= 1e-10 * du &&
                                      std::abs(glm::dot(o.N, o.dPdv)) <= 1e-10 * dv &&
                                      glm::dot(o.N, cross) > 0.0)) &&
                        glm::all(glm::greaterThanEqual(o.P, bounds.min - slack)) &&
                        glm::all(glm::lessThanEqual(o.P, bounds.max + slack));
        if (!ok && ++failures <= 5)
          ADD_FAILURE() << name << " patch " << p << " uv (" << uv[k].x << "," << uv[k].y << "): P "
                        << o.P.x << "," << o.P.y << "," << o.P.z << " N " << o.N.x << "," << o.N.y
                        << "," << o.N.z << " defined " << o.normalDefined;
      }
    }
  }
}

TEST(SubdivisionSurface, ClosedShapesFaceOutward) {
  // Signed volume V = ⅓∮ P·N dA = ⅓ Σ P·(dPdu × dPdv) du dv over a midpoint grid: positive
  // when N points outward.
  std::vector<std::pair<std::string, std::unique_ptr<SubdivisionSurface>>> shapes;
  for (const char* name : {"catmark_cube", "catmark_torus", "catmark_pyramid", "catmark_chaikin1",
                           "loop_icosahedron", "loop_cube", "bilinear_cube"})
    shapes.emplace_back(name, Load(name));
  shapes.emplace_back("prism", Build(PentagonPrism(), {}));
  for (const auto& [name, s] : shapes) {
    ASSERT_TRUE(s) << name;
    constexpr int n = 12;
    double volume = 0.0;
    for (int p = 0; p < s->NumPatches(); ++p)
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          const glm::dvec2 uv((i + 0.5) / n, (j + 0.5) / n);
          if (s->Domain(p) == PatchDomain::Triangle && uv.x + uv.y > 1.0) continue;
          const SurfaceSample o = s->EvaluateOne(p, uv);
          volume += glm::dot(o.P, glm::cross(o.dPdu, o.dPdv)) / (3.0 * n * n);
          // Pointwise too: the normal is the oriented cross product.
          EXPECT_GT(glm::dot(o.N, glm::cross(o.dPdu, o.dPdv)), 0.0);
        }
    EXPECT_GT(volume, 0.0) << name;
  }
}

TEST(SubdivisionSurface, BilinearSchemeIsTheCageItself) {
  const ObjCage cage = LoadCage("bilinear_cube");
  auto s = Load("bilinear_cube");
  ASSERT_TRUE(s);
  for (int f = 0; f < cage.NumFaces(); ++f) {
    const int* v = &cage.faceIndices[4 * f];
    for (const glm::dvec2 uv : {glm::dvec2(0.25, 0.75), glm::dvec2(0.5, 0.5), glm::dvec2(1, 0.1)}) {
      // Bilinear: (1−u)(1−v)p0 + u(1−v)p1 + uv·p2 + (1−u)v·p3, exact up to rounding.
      const glm::dvec3 expected = (1 - uv.x) * (1 - uv.y) * cage.positions[v[0]] +
                                  uv.x * (1 - uv.y) * cage.positions[v[1]] +
                                  uv.x * uv.y * cage.positions[v[2]] +
                                  (1 - uv.x) * uv.y * cage.positions[v[3]];
      EXPECT_LT(glm::length(s->EvaluateOne(s->FacePatch(f), uv).P - expected), 1e-14);
    }
  }
}

TEST(SubdivisionSurface, HolesHaveNoPatches) {
  ObjCage cage = LoadCage("catmark_cube");
  cage.holes = {5};
  auto s = Build(cage, {});
  ASSERT_TRUE(s);
  EXPECT_EQ(s->NumPatches(), 5);
  EXPECT_EQ(s->NumFacePatches(5), 0);
  EXPECT_EQ(s->FacePatch(5), -1);
  EXPECT_EQ(s->Info().holes, 1);
  for (int p = 0; p < s->NumPatches(); ++p) EXPECT_NE(s->PatchFace(p).face, 5);
  const glm::dvec2 uv(0.5, 0.5);
  SurfaceSample out;
  s->EvaluateFace(5, std::span(&uv, 1), std::span(&out, 1));
  EXPECT_FALSE(out.normalDefined);
}

TEST(SubdivisionSurface, InfoCountsMatchTheShapeTable) {
  // Counts checked with an independent parser when the shapes were converted.
  auto car = Load("catmark_car");
  ASSERT_TRUE(car);
  EXPECT_EQ(car->Info().faces, 1575);
  EXPECT_EQ(car->Info().extraordinaryVertices, 346);
  EXPECT_EQ(car->Info().creases, 314);
  EXPECT_EQ(car->Info().boundaryEdges, 60);
  EXPECT_EQ(car->Info().holes, 0);
  EXPECT_GT(car->Info().irregularFaces, 0);
  auto gregory = Load("catmark_gregory_test1");
  ASSERT_TRUE(gregory);
  EXPECT_EQ(gregory->Info().extraordinaryVertices, 6);  // 5 interior + 1 boundary
  EXPECT_EQ(gregory->Info().boundaryEdges, 4);
  auto torus = Load("catmark_torus");
  EXPECT_EQ(torus->Info().irregularFaces, 0);
  EXPECT_EQ(torus->Info().extraordinaryVertices, 0);
  auto corner = Load("catmark_cube_corner0");
  EXPECT_EQ(corner->Info().corners, 1);
  auto pyramid = Load("catmark_pyramid");
  // 4 triangles as 3 sub-faces each, and the quad base split into 4 quadrants to match.
  EXPECT_EQ(pyramid->Info().patches, 4 * 3 + 4);
}

TEST(SubdivisionSurface, ConcurrentEvaluationMatchesSerial) {
  auto s = Load("catmark_car");
  ASSERT_TRUE(s);
  std::vector<glm::dvec2> grid;
  for (int i = 0; i <= 4; ++i)
    for (int j = 0; j <= 4; ++j) grid.emplace_back(i / 4.0, j / 4.0);
  const int n = s->NumPatches();
  const size_t g = grid.size();
  std::vector<SurfaceSample> serial(size_t(n) * g);
  for (int p = 0; p < n; ++p) s->Evaluate(p, grid, std::span(serial).subspan(size_t(p) * g, g));
  constexpr int kThreads = 4;
  std::vector<std::vector<SurfaceSample>> results(kThreads,
                                                  std::vector<SurfaceSample>(serial.size()));
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      // Each thread walks the patches in its own shuffled order, so threads meet on faces.
      std::vector<int> order(n);
      for (int k = 0; k < n; ++k) order[k] = k;
      std::shuffle(order.begin(), order.end(), std::mt19937(100 + t));
      for (int p : order) s->Evaluate(p, grid, std::span(results[t]).subspan(size_t(p) * g, g));
    });
  for (std::thread& t : threads) t.join();
  for (int t = 0; t < kThreads; ++t)
    for (size_t k = 0; k < serial.size(); ++k) {
      ASSERT_EQ(results[t][k].P, serial[k].P) << "thread " << t << " sample " << k;
      ASSERT_EQ(results[t][k].N, serial[k].N) << "thread " << t << " sample " << k;
    }
}

// --- Bad cages -------------------------------------------------------------------------------

TEST(SubdivisionSurface, BadCagesAreClearErrors) {
  std::string error;
  // Loop takes triangles only: the error names the quad's line.
  const std::string mixed =
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\n"
      "f 2 5 3\n"
      "f 1 2 3 4\n";
  auto cage = ReadObjCageText(mixed, "mixed.obj", error);
  ASSERT_TRUE(cage) << error;
  EXPECT_FALSE(SubdivisionSurface::Create(*cage, {.scheme = SubdivisionScheme::Loop}, error));
  EXPECT_EQ(error, "mixed.obj:7: face has 4 vertices; the loop scheme takes triangles only");
  // The same cage is fine under Catmull-Clark (the triangle becomes 3 sub-faces).
  auto catmark = SubdivisionSurface::Create(*cage, {}, error);
  ASSERT_TRUE(catmark) << error;
  EXPECT_EQ(catmark->NumPatches(), 3 + 4);
  // Out-of-range options.
  EXPECT_FALSE(SubdivisionSurface::Create(*cage, {.approxLevelSmooth = 0}, error));
  EXPECT_EQ(error, "mixed.obj: approximation levels must be in 1..10, got smooth 0 and sharp 6");
  // A cage built in code is checked again (no source lines: faces are named by index).
  ObjCage coded = *cage;
  coded.faceLines.clear();
  coded.faceIndices[0] = 9;
  EXPECT_FALSE(SubdivisionSurface::Create(coded, {}, error));
  EXPECT_EQ(error, "mixed.obj: face 0: vertex index 9 out of range (0-based, 5 vertices)");
  // Out-of-range index and a non-manifold edge stop at the reader, before OpenSubdiv sees them.
  EXPECT_FALSE(ReadObjCageText("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "range.obj", error));
  EXPECT_EQ(error, "range.obj:4: face vertex index 4 out of range (3 vertices)");
  EXPECT_FALSE(
      ReadObjCageText("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n",
                      "fin.obj", error));
  EXPECT_EQ(error,
            "fin.obj:8: non-manifold edge 1-2: used by more than two faces (first on line 6)");
}
}  // namespace
}  // namespace patchlight
