// Regular interior Catmull-Clark faces evaluated as bicubic Bézier patches
// (SubdivisionOptions::regularFacesAsBezier) against Bfr evaluating every face: which faces
// take the Bézier path, counted from the cage alone, and agreement of everything Evaluate
// returns, on every Catmull-Clark shape of the test data (creases, corners, holes,
// boundaries, extraordinary vertices, the car).
#include "surfaces/subdivision_surface.h"
#include "tests/subdiv_test_data.h"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <algorithm>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

namespace patchlight {
namespace {

std::unique_ptr<SubdivisionSurface> Build(const ObjCage& cage, bool bezier) {
  std::string error;
  // Only the regular interior faces change path (the other quads' pieces have their own test,
  // subdivision_pieces_test.cpp).
  auto s = SubdivisionSurface::Create(
      cage, SubdivisionOptions{.regularFacesAsBezier = bezier, .otherQuadsAsPieces = false}, error);
  EXPECT_TRUE(s) << error;
  return s;
}

// The faces that are uniform bicubic B-spline patches of their 1-ring under the smooth interior
// rule only, from the cage's lists (no OpenSubdiv): quads whose four vertices each have four
// edges, all shared by two faces, four incident faces, all non-hole quads, no corner tag and no
// crease tag on an incident edge.
int CountRegularInteriorFaces(const ObjCage& cage) {
  std::vector<int> offset(cage.NumFaces() + 1, 0);
  for (int f = 0; f < cage.NumFaces(); ++f) offset[f + 1] = offset[f] + cage.faceSizes[f];
  std::map<std::pair<int, int>, int> edgeUses;
  std::vector<std::vector<int>> vertexFaces(cage.NumVertices());
  for (int f = 0; f < cage.NumFaces(); ++f) {
    for (int k = 0; k < cage.faceSizes[f]; ++k) {
      const int a = cage.faceIndices[offset[f] + k];
      const int b = cage.faceIndices[offset[f] + (k + 1) % cage.faceSizes[f]];
      ++edgeUses[{std::min(a, b), std::max(a, b)}];
      vertexFaces[a].push_back(f);
    }
  }
  const std::set<int> holes(cage.holes.begin(), cage.holes.end());
  std::set<int> tagged;
  for (const CageCorner& c : cage.corners)
    if (c.sharpness > 0.0) tagged.insert(c.vertex);
  for (const CageCrease& c : cage.creases)
    if (c.sharpness > 0.0) tagged.insert({c.v0, c.v1});
  std::vector<int> edges(cage.NumVertices(), 0);
  std::vector<bool> boundary(cage.NumVertices(), false);
  for (const auto& [e, uses] : edgeUses) {
    ++edges[e.first], ++edges[e.second];
    if (uses != 2) boundary[e.first] = boundary[e.second] = true;
  }
  int count = 0;
  for (int f = 0; f < cage.NumFaces(); ++f) {
    if (cage.faceSizes[f] != 4 || holes.count(f)) continue;
    bool regular = true;
    for (int k = 0; k < 4; ++k) {
      const int v = cage.faceIndices[offset[f] + k];
      regular = regular && !boundary[v] && !tagged.count(v) && edges[v] == 4 &&
                vertexFaces[v].size() == 4;
      for (int g : vertexFaces[v]) regular = regular && cage.faceSizes[g] == 4 && !holes.count(g);
    }
    count += regular ? 1 : 0;
  }
  return count;
}

TEST(SubdivisionBezierTest, RegularInteriorFacesTakeTheBezierPathAndNoOthers) {
  int total = 0;
  for (const std::string& name : kCatmarkShapes) {
    const ObjCage cage = LoadCage(name);
    auto fast = Build(cage, true);
    auto bfr = Build(cage, false);
    ASSERT_TRUE(fast && bfr) << name;
    EXPECT_EQ(fast->Info().bezierFaces, CountRegularInteriorFaces(cage)) << name;
    EXPECT_EQ(bfr->Info().bezierFaces, 0) << name;
    total += fast->Info().bezierFaces;
  }
  // The path is taken at all: the torus is all regular, and a third of the car's faces are.
  EXPECT_GT(total, 500);
  const ObjCage torus = LoadCage("catmark_torus");
  EXPECT_EQ(Build(torus, true)->Info().bezierFaces, torus.NumFaces());
}

double Size(const PatchSet& s) {
  return glm::length(s.Bounds().Diagonal());
}

TEST(SubdivisionBezierTest, BezierFacesAgreeWithBfr) {
  // Both evaluate the same bicubic polynomial in double precision (the Bézier net converted
  // from the B-spline points once, ~10 flops per point; then ~300 flops per evaluation on each
  // side), so they differ by rounding: 1e-12 of the model's size for P and the first
  // derivatives, 1e-12 for unit normals (as the B-spline-to-Bézier oracle of
  // subdivision_surface_test.cpp), 1e-10 of the size for second derivatives (≈ 6·control
  // differences, summed with more cancellation). Points include the patch edges and corners.
  std::mt19937 rng(41);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<glm::dvec2> uv;
  for (double t : {0.0, 0.5, 1.0})
    uv.push_back({t, 0.0}), uv.push_back({t, 1.0}), uv.push_back({0.0, t}), uv.push_back({1.0, t});
  while (uv.size() < 40) uv.push_back({unit(rng), unit(rng)});
  for (const std::string& name : kCatmarkShapes) {
    const ObjCage cage = LoadCage(name);
    auto fast = Build(cage, true);
    auto bfr = Build(cage, false);
    ASSERT_TRUE(fast && bfr) << name;
    ASSERT_EQ(fast->NumPatches(), bfr->NumPatches());
    const double size = Size(*bfr);
    std::vector<SurfaceSample> a(uv.size()), b(uv.size());
    std::vector<SurfaceSample> scratch(uv.size());
    std::vector<SecondDerivatives> a2(uv.size()), b2(uv.size());
    for (int patch = 0; patch < fast->NumPatches(); ++patch) {
      fast->Evaluate(patch, uv, a);
      bfr->Evaluate(patch, uv, b);
      fast->Evaluate(patch, uv, scratch, a2);
      bfr->Evaluate(patch, uv, scratch, b2);
      for (size_t k = 0; k < uv.size(); ++k) {
        ASSERT_LT(glm::length(a[k].P - b[k].P), 1e-12 * size) << name << " patch " << patch;
        ASSERT_LT(glm::length(a[k].dPdu - b[k].dPdu), 1e-12 * size) << name << " " << patch;
        ASSERT_LT(glm::length(a[k].dPdv - b[k].dPdv), 1e-12 * size) << name << " " << patch;
        ASSERT_EQ(a[k].normalDefined, b[k].normalDefined) << name << " " << patch;
        ASSERT_LT(glm::length(a[k].N - b[k].N), 1e-12) << name << " " << patch;
        ASSERT_LT(glm::length(a2[k].d2Pduu - b2[k].d2Pduu), 1e-10 * size) << name;
        ASSERT_LT(glm::length(a2[k].d2Pduv - b2[k].d2Pduv), 1e-10 * size) << name;
        ASSERT_LT(glm::length(a2[k].d2Pdvv - b2[k].d2Pdvv), 1e-10 * size) << name;
      }
    }
    // The whole-face evaluation takes the same path.
    for (int face = 0; face < cage.NumFaces(); ++face) {
      if (fast->NumFacePatches(face) == 0 || fast->FaceHasSubFaces(face)) continue;
      fast->EvaluateFace(face, uv, a);
      bfr->EvaluateFace(face, uv, b);
      for (size_t k = 0; k < uv.size(); ++k)
        ASSERT_LT(glm::length(a[k].P - b[k].P), 1e-12 * size) << name << " face " << face;
    }
  }
}

}  // namespace
}  // namespace patchlight
