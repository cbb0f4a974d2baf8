// OpenCASCADE's own mesh of a CAD file (surfaces/cad_mesh.h) and the study of its normals
// (surfaces/cad_mesh_study.h), on Debian's screw.step and bottle.brep.
#include "surfaces/cad_mesh.h"
#include "surfaces/cad_mesh_study.h"
#include "tests/cad_test_data.h"

#include <BRep_Tool.hxx>
#include <STEPControl_Reader.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Vertex.hxx>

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

// The largest edge or vertex tolerance of a STEP file as OpenCASCADE reads it (model units).
double MaxEdgeTolerance(const std::string& path) {
  STEPControl_Reader r;
  EXPECT_EQ(r.ReadFile(path.c_str()), IFSelect_RetDone);
  r.TransferRoots();
  double tol = 0.0;
  for (TopExp_Explorer x(r.OneShape(), TopAbs_EDGE); x.More(); x.Next())
    tol = std::max(tol, BRep_Tool::Tolerance(TopoDS::Edge(x.Current())));
  for (TopExp_Explorer x(r.OneShape(), TopAbs_VERTEX); x.More(); x.Next())
    tol = std::max(tol, BRep_Tool::Tolerance(TopoDS::Vertex(x.Current())));
  return tol;
}

// Mesh nodes inside a face are surface points BRepMesh evaluated at their (U,V): the converted
// patch at the same (U,V) must be there too, within 1e-9 of the size (the conversion is exact to
// ~1e-14; 1e-9 is the reader's own position tolerance). Nodes on the face's edges are points of
// the edge's 3-D curve, which meets the surface at the pcurve's (U,V) only within the edge's
// tolerance: |C(t) − S(p(t))| ≤ tol at the edge's own parameter t (OpenCASCADE's SameParameter
// contract), and BRepMesh may give a boundary node the (U,V) of the pcurve at a parameter that
// is itself only within tol of the 3-D point's. Two such steps: boundary nodes are held to twice
// the file's largest edge or vertex tolerance (screw.step: 3e-4 mm; measured 4.8e-4).
TEST(CadMesh, NodesLieOnTheConvertedSurface) {
  const std::string path = CadTestPart("screw.step");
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
        EXPECT_LE(d, boundary[i] ? 2.0 * edgeTol + 1e-9 * size : 1e-9 * size)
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
  const std::string path = CadTestPart("screw.step");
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

CadStudyResult StudyScrew(std::vector<double> deflections) {
  const std::string path = CadTestPart("screw.step");
  const CadModel model = Read(path);
  CadStudyOptions options;
  options.mesh.deflections = std::move(deflections);
  CadStudyResult result;
  std::string error;
  EXPECT_TRUE(RunCadMeshStudy(path, model, options, &result, &error)) << error;
  return result;
}

const CadStudyRow* Find(const CadStudyResult& r, double deflection, const std::string& type,
                        const std::string& site) {
  for (const CadStudyRow& row : r.rows)
    if (row.deflection == deflection && row.faceType == type && row.site == site) return &row;
  return nullptr;
}

// Node normals are the surface's normals at the nodes' own (U,V), stored in single precision:
// a unit vector rounded per component by 2^-24 turns by at most √3·2^-24 rad ≈ 5.9e-6°, the
// bound here, at every face type, reversed faces included (6 of screw.step's 10). A planar
// face's normal is constant, so its blended normal inside every triangle is exact to the same
// bound. (With reversed faces left unflipped the vertex error is 180°; with the location
// ignored or the blend wrong, the plane's interior error is not ~0.)
TEST(CadMeshStudy, NodeNormalsAndPlanesAreExactToFloatRounding) {
  constexpr double kFloatRoundingDeg = 5.9e-6;
  const CadStudyResult r = StudyScrew({1e-3});
  ASSERT_FALSE(r.rows.empty());
  int planeRows = 0;
  for (const CadStudyRow& row : r.rows) {
    EXPECT_GT(row.stats.count, 0);
    if (row.site == "vertex" || row.site == "boundary") {
      EXPECT_LE(row.stats.maxDeg, kFloatRoundingDeg) << row.faceType << " " << row.site;
    }
    if (row.faceType == "plane") {
      ++planeRows;
      EXPECT_LE(row.stats.maxDeg, kFloatRoundingDeg) << row.site;
    }
  }
  EXPECT_GE(planeRows, 3);  // boundary, interior-sample, interior-closest
}

// Finer meshes shade closer to the surface: at the interior samples of all faces, the rms and
// the maximum do not grow from one deflection to the next finer one by more than 5 % (seeded
// samples differ per deflection, and where the 0.5 rad angular deflection governs, two
// deflections can give nearly the same mesh), and over the whole range (1e-2 → 3e-4, a factor
// 33) they fall by at least 2 (measured 4.8 and 7.1). The mesh's distance from the surface
// (closest points) stays below the deflection asked for.
TEST(CadMeshStudy, ErrorFallsWithTheDeflectionOnScrew) {
  const std::vector<double> d = kDefaultCadStudyDeflections;
  const CadStudyResult r = StudyScrew(d);
  std::vector<double> rms, max;
  for (double x : d) {
    const CadStudyRow* row = Find(r, x, "all", "interior-sample");
    ASSERT_TRUE(row) << x;
    rms.push_back(row->stats.rmsDeg);
    max.push_back(row->stats.maxDeg);
    const CadStudyRow* closest = Find(r, x, "all", "interior-closest");
    ASSERT_TRUE(closest);
    EXPECT_LE(closest->maxDistance, x) << x;
  }
  for (size_t k = 1; k < d.size(); ++k) {
    EXPECT_LE(rms[k], 1.05 * rms[k - 1]) << d[k];
    EXPECT_LE(max[k], 1.05 * max[k - 1]) << d[k];
  }
  EXPECT_LE(rms.back(), 0.5 * rms.front());
  EXPECT_LE(max.back(), 0.5 * max.front());
}

// The CSV: its header, 12 fields per row, one row per (deflection, type, site) present, "all"
// rows for every deflection, and JSON that names the same number of rows.
TEST(CadMeshStudy, CsvColumns) {
  const CadStudyResult r = StudyScrew({1e-2, 1e-3});
  const std::string csv = CadStudyCsv(r, "screw.step");
  std::istringstream in(csv);
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line,
            "model,deflection,method,face_type,site,count,max_deg,rms_deg,mean_deg,p99_deg,"
            "triangles,max_dist_rel");
  size_t rows = 0;
  std::map<double, int> allRows;
  while (std::getline(in, line)) {
    ++rows;
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 11) << line;
    EXPECT_EQ(line.find("nan"), std::string::npos) << line;
    std::vector<std::string> f;
    std::istringstream fields(line);
    for (std::string x; std::getline(fields, x, ',');) f.push_back(x);
    ASSERT_EQ(f.size(), 12u);
    EXPECT_EQ(f[0], "screw.step");
    EXPECT_EQ(f[2], "occt");
    if (f[3] == "all") allRows[std::stod(f[1])] += 1;
  }
  EXPECT_EQ(rows, r.rows.size());
  EXPECT_EQ(allRows.size(), 2u);
  for (const auto& [d, n] : allRows) EXPECT_EQ(n, 4) << d;  // all four sites
  const std::string json = CadStudyJson(r, "screw.step", CadStudyOptions{});
  size_t objects = 0;
  for (size_t at = json.find("\"deflection\": "); at != std::string::npos;
       at = json.find("\"deflection\": ", at + 1))
    ++objects;
  EXPECT_EQ(objects, r.rows.size());
}

// A deflection that is no positive fraction is refused with one line naming the file.
TEST(CadMeshStudy, BadDeflectionIsOneLine) {
  std::string error;
  EXPECT_FALSE(
      MeshCadFile(CadTestPart("screw.step"), CadMeshOptions{.deflections = {-1.0}}, &error));
  EXPECT_NE(error.find("screw.step"), std::string::npos) << error;
  EXPECT_EQ(error.find('\n'), std::string::npos) << error;
}

}  // namespace
}  // namespace patchlight
