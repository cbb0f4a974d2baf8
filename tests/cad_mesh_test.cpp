// OpenCASCADE's own mesh of a CAD file (surfaces/cad_mesh.h) and the study of its normals
// (surfaces/cad_mesh_study.h), on Debian's screw.step and bottle.brep.
#include "surfaces/cad_mesh.h"
#include "surfaces/cad_mesh_study.h"

#include <BRep_Tool.hxx>
#include <STEPControl_Reader.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <algorithm>
#include <cstdlib>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace patchlight {
namespace {

// unit_tests is not next to the module: name it before the first load.
const bool kModuleNamed = [] {
  setenv(kCadModuleEnv, PATCHLIGHT_TEST_CAD_MODULE, 0);
  return true;
}();

std::string Part(const char* name) {
  return std::string(PATCHLIGHT_TEST_DATA_DIR) + "/cad/" + name;
}

CadModel Read(const std::string& path) {
  std::string error;
  std::optional<CadModel> model = ReadCadFile(path, CadReadOptions{}, &error);
  EXPECT_TRUE(model) << error;
  return model ? std::move(*model) : CadModel{};
}

std::vector<CadMeshData> Mesh(const std::string& path, std::vector<double> deflections) {
  std::string error;
  auto meshes = MeshCadFile(path, CadMeshOptions{.deflections = std::move(deflections)}, &error);
  EXPECT_TRUE(meshes) << error;
  return meshes ? std::move(*meshes) : std::vector<CadMeshData>{};
}

double Size(const CadModel& m) {
  return glm::length(m.bounds.Diagonal());
}

SurfaceSample At(const CadModel& m, const PatchPoint& p) {
  SurfaceSample s;
  m.surface->Evaluate(p.patch, std::span<const glm::dvec2>(&p.st, 1),
                      std::span<SurfaceSample>(&s, 1));
  return s;
}

// The largest edge tolerance of screw.step as OpenCASCADE reads it (model units).
double MaxEdgeTolerance(const std::string& path) {
  STEPControl_Reader r;
  EXPECT_EQ(r.ReadFile(path.c_str()), IFSelect_RetDone);
  r.TransferRoots();
  double tol = 0.0;
  for (TopExp_Explorer x(r.OneShape(), TopAbs_EDGE); x.More(); x.Next())
    tol = std::max(tol, BRep_Tool::Tolerance(TopoDS::Edge(x.Current())));
  return tol;
}

// Mesh nodes inside a face are surface points BRepMesh evaluated at their (U,V): the converted
// patch at the same (U,V) must be there too, within 1e-9 of the size (the conversion is exact to
// ~1e-14; 1e-9 is the reader's own position tolerance). Nodes on the face's edges are points of
// the edge's 3-D curve, which meets the surface at the pcurve's (U,V) only within the edge's
// tolerance: those are held to the largest edge tolerance of the file.
TEST(CadMesh, NodesLieOnTheConvertedSurface) {
  const std::string path = Part("screw.step");
  const CadModel model = Read(path);
  const double size = Size(model), edgeTol = MaxEdgeTolerance(path);
  const CadFacePatches faces(model);
  for (const CadMeshData& mesh : Mesh(path, {1e-2, 1e-3})) {
    ASSERT_FALSE(mesh.faces.empty());
    EXPECT_EQ(mesh.facesWithoutMesh, 0);
    int nodes = 0;
    for (const CadFaceMesh& m : mesh.faces) {
      const int s = faces.Summary(m.face);
      ASSERT_GE(s, 0);
      std::vector<int> uses(m.positions.size(), 0);
      std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
      for (const auto& t : m.triangles)
        for (int k = 0; k < 3; ++k)
          edges[{std::min(t[k], t[(k + 1) % 3]), std::max(t[k], t[(k + 1) % 3])}] += 1;
      std::vector<bool> boundary(m.positions.size(), false);
      for (const auto& [e, n] : edges)
        if (n == 1) boundary[e.first] = boundary[e.second] = true;
      for (size_t i = 0; i < m.positions.size(); ++i, ++nodes) {
        const double d = glm::length(m.positions[i] - At(model, faces.Locate(s, m.uv[i])).P);
        EXPECT_LE(d, boundary[i] ? edgeTol + 1e-9 * size : 1e-9 * size)
            << "face " << m.face << " node " << i << (boundary[i] ? " (boundary)" : "");
      }
    }
    EXPECT_GT(nodes, 100);
  }
}

// The render path's lookup (patch (s,t) → face (U,V) → mesh triangle) gives back, at a node's
// own (U,V), the node's normal, and inside a triangle the blend of its node normals: the same
// numbers the study compares (1e-9 absolute on unit vectors: a node shared by several triangles
// may be found in any of them, which changes nothing but round-off).
TEST(CadMesh, RenderLookupReturnsTheMeshNormals) {
  const std::string path = Part("screw.step");
  const CadModel model = Read(path);
  std::vector<CadMeshData> meshes = Mesh(path, {1e-3});
  ASSERT_EQ(meshes.size(), 1u);
  const CadMeshData data = meshes[0];
  const CadMeshNormals normals(model, std::move(meshes[0]));
  const CadFacePatches faces(model);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int checked = 0;
  for (const CadFaceMesh& m : data.faces) {
    const int s = faces.Summary(m.face);
    for (const auto& t : m.triangles) {
      const double r1 = std::sqrt(unit(rng)), r2 = unit(rng);
      const glm::dvec3 b(1.0 - r1, r1 * (1.0 - r2), r1 * r2);
      const glm::dvec2 uv = b.x * m.uv[t[0]] + b.y * m.uv[t[1]] + b.z * m.uv[t[2]];
      const PatchPoint p = faces.Locate(s, uv);
      const std::optional<glm::dvec3> n = normals.NormalAt(p.patch, p.st);
      ASSERT_TRUE(n);
      const glm::dvec3 want = glm::normalize(Blend(m.normals, t, b));
      EXPECT_LE(glm::length(*n - want), 1e-9) << "face " << m.face;
      ++checked;
    }
  }
  EXPECT_GT(checked, 500);
}

// Diagnostic: in-trim random points through the render lookup.
TEST(CadMesh, RenderLookupInsideTheTrims) {
  const std::string path = Part("screw.step");
  const CadModel model = Read(path);
  std::vector<CadMeshData> meshes = Mesh(path, {1e-3});
  const CadMeshNormals normals(model, std::move(meshes[0]));
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int p = 0; p < model.surface->NumPatches(); ++p) {
    const PatchTrim* trim = model.surface->Trim(p);
    double worst = 0.0;
    glm::dvec2 where(0.0);
    for (int k = 0; k < 20000; ++k) {
      const glm::dvec2 st(unit(rng), unit(rng));
      if (trim && !trim->Contains(st)) continue;
      const SurfaceSample s = At(model, {p, st});
      if (!s.normalDefined) continue;
      auto n = normals.NormalAt(p, st);
      if (!n) continue;
      const double e = AngleDegrees(*n, s.N);
      if (e > worst) worst = e, where = st;
    }
    std::printf("patch %d face %d (%s): worst %.4g deg at (%.6g, %.6g) -> UV (%.6g, %.6g)\n", p,
                model.faces[model.patchFace[p]].index,
                model.faces[model.patchFace[p]].surfaceType.c_str(), worst, where.x, where.y,
                trim->faceFromPatch.Apply(where).x, trim->faceFromPatch.Apply(where).y);
  }
}

}  // namespace
}  // namespace patchlight
