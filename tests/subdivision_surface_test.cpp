// Subdivision surfaces against independent oracles: a regular Catmull-Clark face is a uniform
// bicubic B-spline patch; vertex limit normals are Far's limit masks; refined-mesh normals
// converge to them; creases split normals; Loop's limit matches uniform refinement. The faces'
// own properties (N-gons, watertightness, sub-faces, derivatives, whole models, bad cages) are in
// tests/subdivision_surface_faces_test.cpp.
#include "surfaces/subdivision_surface.h"

#include "surfaces/bezier_patch.h"
#include "tests/subdiv_test_data.h"
#include "tests/subdivision_oracle.h"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <random>
#include <string>
#include <vector>

namespace patchlight {
namespace {

using namespace subdiv_oracle;  // NOLINT: the shared builders and the Far oracle

double Angle(const glm::dvec3& a, const glm::dvec3& b) {
  return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

// --- Oracle: a regular Catmull-Clark face is a uniform bicubic B-spline patch ----------------

// The 4×4 B-spline net around quad `face` of an all-quad valence-4 mesh, G[i][j] with j along
// the face's first edge (Bfr's u) and i along its last edge (Bfr's v), the face at [1..2]².
std::array<std::array<int, 4>, 4> RegularNet(const ObjCage& cage, int face) {
  // Directed edge a→b ↦ the two other vertices (c, d) of the quad (a, b, c, d).
  std::map<std::pair<int, int>, std::pair<int, int>> across;
  for (int f = 0; f < cage.NumFaces(); ++f) {
    const int* q = &cage.faceIndices[4 * f];
    for (int k = 0; k < 4; ++k) across[{q[k], q[(k + 1) % 4]}] = {q[(k + 2) % 4], q[(k + 3) % 4]};
  }
  auto other = [&](int a, int b) { return across.at({a, b}); };
  const int* q = &cage.faceIndices[4 * face];
  std::array<std::array<int, 4>, 4> g{};
  g[1][1] = q[0], g[1][2] = q[1], g[2][2] = q[2], g[2][1] = q[3];
  // Edge neighbours: the face across p→q is (q, p, c, d), c next to p and d next to q.
  std::tie(g[0][1], g[0][2]) = other(g[1][2], g[1][1]);
  std::tie(g[1][3], g[2][3]) = other(g[2][2], g[1][2]);
  std::tie(g[3][2], g[3][1]) = other(g[2][1], g[2][2]);
  std::tie(g[2][0], g[1][0]) = other(g[1][1], g[2][1]);
  // Corner neighbours, through the edge they share with an edge neighbour.
  g[0][0] = other(g[0][1], g[1][1]).second;
  g[0][3] = other(g[1][2], g[0][2]).first;
  g[3][3] = other(g[3][2], g[2][2]).second;
  g[3][0] = other(g[2][1], g[3][1]).first;
  return g;
}

TEST(SubdivisionSurface, RegularFaceEqualsBicubicBSplineAsBezier) {
  const ObjCage cage = LoadCage("catmark_torus");
  auto surface = Load("catmark_torus");
  ASSERT_TRUE(surface);
  ASSERT_EQ(surface->Info().irregularFaces, 0);
  const double size = Size(*surface);
  // Uniform cubic B-spline → Bézier basis change, per direction: bez = M · bspline.
  const double m[4][4] = {{1 / 6.0, 4 / 6.0, 1 / 6.0, 0},
                          {0, 4 / 6.0, 2 / 6.0, 0},
                          {0, 2 / 6.0, 4 / 6.0, 0},
                          {0, 1 / 6.0, 4 / 6.0, 1 / 6.0}};
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double maxP = 0, maxN = 0;
  for (int face = 0; face < cage.NumFaces(); face += 3) {
    const auto g = RegularNet(cage, face);
    std::vector<glm::dvec3> bez(16, glm::dvec3(0.0));
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j)
        for (int a = 0; a < 4; ++a)
          for (int b = 0; b < 4; ++b) bez[4 * i + j] += m[i][a] * m[j][b] * cage.positions[g[a][b]];
    const BezierPatch bezier(3, 3, bez);
    const int patch = surface->FacePatch(face);
    for (int k = 0; k < 20; ++k) {
      const glm::dvec2 uv(unit(rng), unit(rng));
      const SurfaceSample a = surface->EvaluateOne(patch, uv);
      const SurfaceSample b = bezier.EvaluateOne(uv);
      maxP = std::max(maxP, glm::length(a.P - b.P) / size);
      maxN = std::max(maxN, glm::length(a.N - b.N));
      EXPECT_LT(glm::length(a.dPdu - b.dPdu), 1e-12 * size);
      EXPECT_LT(glm::length(a.dPdv - b.dPdv), 1e-12 * size);
    }
  }
  // 1e-12: both are double evaluations of the same cubic, ~100 flops of rounding apart.
  EXPECT_LT(maxP, 1e-12);
  EXPECT_LT(maxN, 1e-12);
}

// --- Limit normals at vertices against Far's limit masks ------------------------------------

struct CornerError {
  double position = 0.0;  // max |P_bfr − P_far| / size
  double angle = 0.0;     // max angle between N_bfr and normalize(tan1 × tan2), radians
};

// Bfr at every face corner against Far's limit masks on the level-`farLevel` refinement.
CornerError CornersAgainstFar(const std::string& name, int approxLevel, int farLevel) {
  const ObjCage cage = LoadCage(name);
  auto surface = Build(cage, SubdivisionOptions{.scheme = SchemeOf(name),
                                                .approxLevelSmooth = approxLevel,
                                                .approxLevelSharp = approxLevel});
  if (!surface) return {1e300, 1e300};
  const FarRefinement far = RefineUniform(cage, SchemeOf(name), farLevel);
  const double size = Size(*surface);
  CornerError e;
  for (int f = 0, offset = 0; f < cage.NumFaces(); offset += cage.faceSizes[f++]) {
    for (int k = 0; k < cage.faceSizes[f]; ++k) {
      const int v = Descendant(*far.refiner, cage.faceIndices[offset + k], farLevel);
      const auto [patch, uv] = CornerPatch(*surface, f, k, cage.faceSizes[f]);
      const SurfaceSample s = surface->EvaluateOne(patch, uv);
      const glm::dvec3 farN = glm::normalize(glm::cross(far.tan1[v].p, far.tan2[v].p));
      e.position = std::max(e.position, glm::length(s.P - far.limit[v].p) / size);
      e.angle = std::max(e.angle, Angle(s.N, farN));
    }
  }
  return e;
}

TEST(SubdivisionSurface, VertexLimitNormalMatchesFarLimitTangents) {
  // Interior extraordinary vertices of valence 3..12 in all-quad rings, boundary corners
  // (edge-and-corner), a semi-sharp corner, Loop's valence-4/5 vertices: Bfr's patches
  // interpolate the limit point and tangent plane at these face corners. Far level 3 lies
  // past every sharpness here (≤ 0.7), so its masks are exact too.
  for (const std::string name :
       {"catmark_cube", "catmark_torus", "catmark_xord_interior", "catmark_edgecorner",
        "catmark_dart_edgecorner", "catmark_cube_corner0", "loop_icosahedron", "loop_cube",
        "loop_triangle_edgecorner"}) {
    const CornerError e = CornersAgainstFar(name, 2, 3);
    // 1e-10: measured ≤ 2e-16 (position) and ≤ 1.3e-14 rad; Far's masks are applied in
    // double, Bfr's corner points come from a few hundred flops of refinement.
    EXPECT_LT(e.position, 1e-10) << name;
    EXPECT_LT(e.angle, 1e-10) << name;
  }
}

TEST(SubdivisionSurface, ApproximatedVertexNormalsConvergeWithApproxLevel) {
  // Next to triangles under Catmull-Clark (pyramid) and semi-sharp creases (cube_creases0),
  // Bfr's tangent plane at an extraordinary corner is that of its level-n approximation:
  // positions stay exact, normals converge as the approximation level rises. Far at level 5
  // is past the creases' sharpness 2, so its masks are the exact limit.
  for (const std::string name : {"catmark_pyramid", "catmark_cube_creases0"}) {
    const CornerError coarse = CornersAgainstFar(name, 2, 5);
    const CornerError fine = CornersAgainstFar(name, 6, 5);
    EXPECT_LT(coarse.position, 1e-10) << name;
    EXPECT_LT(fine.position, 1e-10) << name;
    // Measured 0.012 → 2.3e-4 (pyramid) and 0.017 → 3.2e-4 (creases): ≥ 50× over 4 levels.
    EXPECT_GT(coarse.angle, 0.0) << name;
    EXPECT_LT(fine.angle, coarse.angle / 10.0) << name;
    EXPECT_LT(fine.angle, 1e-3) << name;
  }
}

// Level-k control-mesh vertex normal: the sum of the corner cross products of the faces
// around vertex w, (next − w) × (prev − w), normalized.
glm::dvec3 MeshVertexNormal(const Far::TopologyLevel& level, const std::vector<FarPoint>& pts,
                            int w) {
  glm::dvec3 n(0.0);
  for (int f : level.GetVertexFaces(w)) {
    const auto fv = level.GetFaceVertices(f);
    const int size = fv.size();
    for (int k = 0; k < size; ++k) {
      if (fv[k] != w) continue;
      const glm::dvec3 p = pts[w].p;
      n += glm::cross(pts[fv[(k + 1) % size]].p - p, pts[fv[(k + size - 1) % size]].p - p);
    }
  }
  return glm::normalize(n);
}

TEST(SubdivisionSurface, RefinedMeshNormalsApproachLimitNormalsFourfoldPerLevel) {
  // A torus with every vertex moved at random (seeded): still all regular, but with no
  // symmetry that would make mesh normals exact.
  ObjCage cage = LoadCage("catmark_torus");
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-0.05, 0.05);
  for (glm::dvec3& p : cage.positions) p += glm::dvec3(jitter(rng), jitter(rng), jitter(rng));
  auto surface = Build(cage, {});
  ASSERT_TRUE(surface);
  constexpr int kLevels = 6;
  const FarRefinement far = RefineUniform(cage, SubdivisionScheme::Catmark, kLevels);
  for (int face : {0, 9, 21}) {
    const int v = cage.faceIndices[4 * face];
    const glm::dvec3 limitN = surface->EvaluateOne(surface->FacePatch(face), {0, 0}).N;
    std::vector<double> error;
    for (int l = 2; l <= kLevels; ++l) {
      const int w = Descendant(*far.refiner, v, l);
      error.push_back(Angle(MeshVertexNormal(far.refiner->GetLevel(l), far.points[l], w), limitN));
    }
    // O(h²) convergence: the error ratio per level tends to 4 (measured 3.985..4.000 over
    // levels 2→6; errors 1e-3 → 1e-5).
    for (size_t k = 1; k < error.size(); ++k) {
      const double ratio = error[k - 1] / error[k];
      EXPECT_GT(ratio, 3.8) << "face " << face << " level " << k + 2;
      EXPECT_LT(ratio, 4.2) << "face " << face << " level " << k + 2;
    }
  }
}

// --- Creases ---------------------------------------------------------------------------------

// A 4×4-face "roof" over [-2,2]² with a ridge along x = 0, asymmetric so that no mirror
// symmetry makes the two sides agree by itself: z = ½x (x < 0), −0.3x (x > 0), plus 0.05y².
// `ridge` is the sharpness of the four ridge edges (0: no crease tags). Vertex (i,j) is
// j·5 + i, face (i,j) is j·4 + i.
ObjCage RoofCage(double ridge) {
  ObjCage cage;
  cage.name = "roof";
  for (int j = 0; j < 5; ++j)
    for (int i = 0; i < 5; ++i) {
      const double x = i - 2, y = j - 2;
      cage.positions.emplace_back(x, y, (x < 0 ? 0.5 : -0.3) * x + 0.05 * y * y);
    }
  for (int j = 0; j < 4; ++j) {
    for (int i = 0; i < 4; ++i) {
      cage.faceSizes.push_back(4);
      cage.faceLines.push_back(1 + j * 4 + i);
      cage.faceIndices.insert(cage.faceIndices.end(),
                              {j * 5 + i, j * 5 + i + 1, (j + 1) * 5 + i + 1, (j + 1) * 5 + i});
    }
  }
  if (ridge > 0.0)
    for (int j = 0; j < 4; ++j) cage.creases.push_back({j * 5 + 2, (j + 1) * 5 + 2, ridge});
  return cage;
}

struct RidgeSample {
  glm::dvec3 left, right;  // normals of the faces left and right of the ridge
  double z = 0.0;          // height of the ridge point
};

// The ridge point (0, −½) seen from face (1,1) at (u,v) = (1,½) and face (2,1) at (0,½).
RidgeSample SampleRidge(double sharpness) {
  auto surface = Build(RoofCage(sharpness), {});
  const SurfaceSample a = surface->EvaluateOne(surface->FacePatch(1 * 4 + 1), {1.0, 0.5});
  const SurfaceSample b = surface->EvaluateOne(surface->FacePatch(1 * 4 + 2), {0.0, 0.5});
  // Both sides reach the same point of the limit surface (1e-12 × size 6: rounding).
  EXPECT_LT(glm::length(a.P - b.P), 6e-12) << "sharpness " << sharpness;
  return {a.N, b.N, a.P.z};
}

TEST(SubdivisionSurface, SharpCreaseSplitsNormalsSmoothAndSemiSharpDoNot) {
  const RidgeSample smooth = SampleRidge(0.0);
  const RidgeSample semi = SampleRidge(2.0);
  const RidgeSample sharp = SampleRidge(10.0);  // Sdc::Crease::SHARPNESS_INFINITE
  // Infinitely sharp: the sides keep slopes near the cage's ½ and 0.3, so the normals differ
  // by about atan(½) + atan(0.3) = 0.75 rad.
  EXPECT_GT(Angle(sharp.left, sharp.right), 0.5);
  // Smooth and semi-sharp (decays to smooth after 2 levels) limit surfaces are tangent-
  // continuous across the ridge: one normal from both sides (1e-10: Bfr's patches meet with
  // rounding-level tangent agreement on a regular edge).
  EXPECT_LT(Angle(smooth.left, smooth.right), 1e-10);
  EXPECT_LT(Angle(semi.left, semi.right), 1e-10);
  // The ridge rises with sharpness. The infinitely sharp crease is the cubic B-spline of the
  // ridge vertices z = 0.05y², which is 0.05y² + 0.05·2/6 (a B-spline of a parabola's samples
  // lies f''/6 above it): 0.0291666… at y = −½. The smooth surface rounds the ridge off, and
  // semi-sharp sits strictly between.
  EXPECT_NEAR(sharp.z, 0.05 * 0.25 + 0.1 / 6.0, 1e-12);
  EXPECT_LT(smooth.z, semi.z - 1e-3);
  EXPECT_LT(semi.z, sharp.z - 1e-3);
}

// --- Loop against uniform refinement -------------------------------------------------------

// Largest distance (/ size) from Bfr's points at the dyadic parameters (i,j)/2^level of every
// face to the nearest of Far's limit points of the level-`level` vertices, and whether every
// Far point was some Bfr point's nearest.
std::pair<double, bool> LoopAgainstRefinement(const std::string& name, int level, int approxLevel) {
  const ObjCage cage = LoadCage(name);
  auto surface = Build(cage, SubdivisionOptions{.scheme = SubdivisionScheme::Loop,
                                                .approxLevelSmooth = approxLevel,
                                                .approxLevelSharp = 6});
  const FarRefinement far = RefineUniform(cage, SubdivisionScheme::Loop, level);
  const double size = Size(*surface);
  const int n = 1 << level;
  double worst = 0.0;
  std::vector<bool> hit(far.limit.size(), false);
  for (int p = 0; p < surface->NumPatches(); ++p) {
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; i + j <= n; ++j) {
        const glm::dvec3 P = surface->EvaluateOne(p, {double(i) / n, double(j) / n}).P;
        double best = 1e300;
        size_t bestIndex = 0;
        for (size_t k = 0; k < far.limit.size(); ++k) {
          const double d = glm::length(P - far.limit[k].p);
          if (d < best) best = d, bestIndex = k;
        }
        worst = std::max(worst, best / size);
        hit[bestIndex] = true;
      }
    }
  }
  return {worst, std::all_of(hit.begin(), hit.end(), [](bool b) { return b; })};
}

TEST(SubdivisionSurface, LoopLimitMatchesUniformRefinement) {
  for (const std::string name : {"loop_icosahedron", "loop_cube", "loop_triangle_edgecorner"}) {
    // Dyadic points of level ≤ the approximation level are patch corners of Bfr's patch tree,
    // exact limit points: 1e-12 × size (measured ≤ 1.4e-16; one level past the approximation
    // level the Gregory corners are off by ~1e-3, so the test does see parameter mismatches).
    const auto [error2, all2] = LoopAgainstRefinement(name, 2, 2);
    EXPECT_LT(error2, 1e-12) << name;
    EXPECT_TRUE(all2) << name;
    const auto [error3, all3] = LoopAgainstRefinement(name, 3, 3);
    EXPECT_LT(error3, 1e-12) << name;
    EXPECT_TRUE(all3) << name;
  }
}

}  // namespace
}  // namespace patchlight
