// patchlight tests: what the subdivision-surface tests share (tests/subdivision_surface_test.cpp,
// tests/subdivision_surface_faces_test.cpp): building surfaces from cages and test shapes, and Far
// as the independent oracle (uniform refinement and limit masks), as in OpenSubdiv's own
// bfr_evaluate regression test; the library itself evaluates through Bfr.
#pragma once

#include "surfaces/subdivision_cage.h"
#include "surfaces/subdivision_surface.h"
#include "tests/subdiv_test_data.h"

#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyRefiner.h>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace patchlight::subdiv_oracle {

namespace Far = OpenSubdiv::Far;

inline SubdivisionScheme SchemeOf(const std::string& name) {
  if (name.rfind("loop_", 0) == 0) return SubdivisionScheme::Loop;
  if (name.rfind("bilinear_", 0) == 0) return SubdivisionScheme::Bilinear;
  return SubdivisionScheme::Catmark;
}

inline std::unique_ptr<SubdivisionSurface> Build(const ObjCage& cage, SubdivisionOptions options) {
  std::string error;
  auto surface = SubdivisionSurface::Create(cage, options, error);
  EXPECT_TRUE(surface) << error;
  return surface;
}

inline std::unique_ptr<SubdivisionSurface> Load(const std::string& name) {
  return Build(LoadCage(name), SubdivisionOptions{.scheme = SchemeOf(name)});
}

inline double Size(const PatchSet& s) {
  return glm::length(s.Bounds().Diagonal());
}

// --- Far oracle ----------------------------------------------------------------------------

struct FarPoint {
  glm::dvec3 p{0.0};
  void Clear() { p = glm::dvec3(0.0); }
  void AddWithWeight(const FarPoint& src, double w) { p += w * src.p; }
};

// Uniform refinement to `level` (≥ 1) of the cage's refiner (detail::CreateRefiner, the one
// SubdivisionSurface builds from): the refined points of every level, and Far's limit positions
// and tangents (PrimvarRefiner::Limit) of the last level's vertices.
struct FarRefinement {
  std::unique_ptr<Far::TopologyRefiner> refiner;
  std::vector<std::vector<FarPoint>> points;  // per level
  std::vector<FarPoint> limit, tan1, tan2;    // last level
};

inline FarRefinement RefineUniform(const ObjCage& cage, SubdivisionScheme scheme, int level) {
  FarRefinement r;
  r.refiner = detail::CreateRefiner(cage, scheme);
  Far::TopologyRefiner::UniformOptions options(level);
  options.fullTopologyInLastLevel = true;  // Limit needs the last level's full topology
  r.refiner->RefineUniform(options);
  r.points.resize(level + 1);
  for (const glm::dvec3& p : cage.positions) r.points[0].push_back({p});
  Far::PrimvarRefinerReal<double> primvar(*r.refiner);
  for (int l = 1; l <= level; ++l) {
    r.points[l].resize(r.refiner->GetLevel(l).GetNumVertices());
    primvar.Interpolate(l, r.points[l - 1], r.points[l]);
  }
  const size_t n = r.points[level].size();
  r.limit.resize(n);
  r.tan1.resize(n);
  r.tan2.resize(n);
  primvar.Limit(r.points[level], r.limit, r.tan1, r.tan2);
  return r;
}

// The index at `level` of base vertex v (its vertex-child chain).
inline int Descendant(const Far::TopologyRefiner& refiner, int v, int level) {
  for (int l = 0; l < level; ++l) v = refiner.GetLevel(l).GetVertexChildVertex(v);
  return v;
}

// The patch and (u,v) of corner k of a face of `faceSize` vertices: a single quad or triangle
// patch has it at Bfr's vertex coordinate, sub-face k starts there at its own (0,0), and
// quadrant k of a split quad has it at its own corner k.
inline std::pair<int, glm::dvec2> CornerPatch(const SubdivisionSurface& s, int face, int k,
                                              int faceSize) {
  static constexpr glm::dvec2 kQuad[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  static constexpr glm::dvec2 kTri[3] = {{0, 0}, {1, 0}, {0, 1}};
  const int count = s.NumFacePatches(face);
  if (faceSize == 4 && count == 4) return {s.FacePatch(face, k), kQuad[k]};
  if (count > 1) return {s.FacePatch(face, k), glm::dvec2(0.0)};
  const int patch = s.FacePatch(face, 0);
  return {patch, s.Domain(patch) == PatchDomain::Triangle ? kTri[k] : kQuad[k]};
}

}  // namespace patchlight::subdiv_oracle
