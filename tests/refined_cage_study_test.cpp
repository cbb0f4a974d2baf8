// The refined-cage normal study of subdivision models: RefineCage's limit normals (Far) held
// against Bfr's, the convergence of refined-cage vertex normals to the limit normals on a
// regular torus and at the extraordinary vertices of a cube, the CSV/JSON outputs, and the
// errors for impossible refinement levels.
#include "surfaces/normal_study.h"
#include "surfaces/obj_cage_reader.h"
#include "surfaces/subdivision_surface.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <glm/geometric.hpp>

#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace patchlight {
namespace {

const std::string kDataDir = std::string(PATCHLIGHT_TEST_DATA_DIR) + "/subdiv/";

std::unique_ptr<SubdivisionSurface> LoadSurface(const std::string& name, SubdivisionScheme scheme) {
  std::string error;
  std::optional<ObjCage> cage = ReadObjCageFile(kDataDir + name, error);
  EXPECT_TRUE(cage) << error;
  if (!cage) return nullptr;
  auto surface = SubdivisionSurface::Create(*cage, SubdivisionOptions{.scheme = scheme}, error);
  EXPECT_TRUE(surface) << error;
  return surface;
}

RefinedCage Refine(const SubdivisionSurface& surface, int levels) {
  RefinedCage cage;
  std::string error;
  EXPECT_TRUE(RefineCage(surface, levels, &cage, &error)) << error;
  return cage;
}

const ConvergenceOrder* Find(const StudyResult& r, NormalMethod m, StudySite s) {
  for (const ConvergenceOrder& o : r.orders)
    if (o.source == StudySource::RefinedCage && o.method == m && o.site == s) return &o;
  return nullptr;
}

StudyResult CageStudy(const SubdivisionSurface& surface, std::vector<int> levels) {
  StudyResult result;
  std::string error;
  EXPECT_TRUE(RunRefinedCageStudy(surface, levels, AllNormalMethods(), &result, &error)) << error;
  return result;
}

double BoundsDiagonal(const std::vector<glm::dvec3>& points) {
  Bounds3 b;
  for (const glm::dvec3& p : points) b.Extend(p);
  return glm::length(b.Diagonal());
}

// Far's limit (RefineCage) against Bfr's evaluation of the same limit surface. Every level-k
// vertex of a quad or Loop-triangle base face sits at a dyadic (u,v) = (i,j)/2^k of that face;
// Bfr is evaluated on that grid of every face and each vertex is matched to the grid point at
// its limit position. Returns the largest normal angle (degrees) and counts matched vertices.
struct FarBfrAgreement {
  int matched = 0;
  int withNormal = 0;
  double maxAngleDeg = 0.0;
  double maxDistance = 0.0;  // relative to the bounding-box diagonal
};
FarBfrAgreement CompareFarWithBfr(const SubdivisionSurface& surface, const RefinedCage& cage) {
  const int n = 1 << cage.refineLevel;
  std::vector<SurfaceSample> bfr;
  const bool loop = surface.Options().scheme == SubdivisionScheme::Loop;
  for (int f = 0; f < surface.NumFaces(); ++f) {
    if (surface.NumFacePatches(f) == 0 || surface.FaceHasSubFaces(f)) continue;
    std::vector<glm::dvec2> uv;
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n; ++j)
        if (!loop || i + j <= n) uv.emplace_back(double(j) / n, double(i) / n);
    std::vector<SurfaceSample> out(uv.size());
    surface.EvaluateFace(f, uv, out);
    bfr.insert(bfr.end(), out.begin(), out.end());
  }
  const double size = BoundsDiagonal(cage.limitPositions);
  FarBfrAgreement a;
  for (int v = 0; v < cage.NumVertices(); ++v) {
    double best = std::numeric_limits<double>::infinity();
    const SurfaceSample* match = nullptr;
    for (const SurfaceSample& s : bfr) {
      const double d = glm::length(s.P - cage.limitPositions[v]);
      if (d < best) best = d, match = &s;
    }
    // 1e-9 × size: both evaluate the same limit point in double (a few hundred flops, ~1e-14
    // relative); a wrong point is at least one grid step (≥ size/64 here) away.
    if (match == nullptr || best > 1e-9 * size) continue;
    ++a.matched;
    a.maxDistance = std::max(a.maxDistance, best / size);
    if (cage.vertexClasses[v] == CageVertexClass::NoLimit) continue;
    ++a.withNormal;
    a.maxAngleDeg = std::max(a.maxAngleDeg, AngleDegrees(cage.limitNormals[v], match->N));
  }
  return a;
}

TEST(RefinedCageStudyTest, FarLimitNormalsAgreeWithBfr) {
  // Bfr is exact on regular faces (bicubic B-spline) and at the corners of the sub-patches of
  // its patch tree (Gregory corners interpolate the limit point and tangent plane); with the
  // default smooth approximation level 2, every level-k ≤ 2 vertex is such a corner, so Far's
  // closed-form limit masks and Bfr agree to rounding there: 1e-10° (measured ≤ 7e-13°, i.e.
  // ~1e-14 rad, double rounding of tangents from ~100 flops; two orders of margin). Deeper, Bfr's
  // Gregory interiors are approximations: on the cube at k = 4, 288 of 1538 limit points no
  // longer match a Bfr point within 1e-9 × size, which is why Far is the study's reference.
  // The open shapes check the orientation of Far's boundary tangents.
  struct Case {
    const char* file;
    SubdivisionScheme scheme;
    int levels;
  };
  for (const Case& c : {Case{"catmark_torus.obj", SubdivisionScheme::Catmark, 3},
                        Case{"catmark_cube.obj", SubdivisionScheme::Catmark, 2},
                        Case{"catmark_edgecorner.obj", SubdivisionScheme::Catmark, 2},
                        Case{"catmark_xord_interior.obj", SubdivisionScheme::Catmark, 2},
                        Case{"loop_icosahedron.obj", SubdivisionScheme::Loop, 2}}) {
    SCOPED_TRACE(c.file);
    auto surface = LoadSurface(c.file, c.scheme);
    ASSERT_TRUE(surface);
    const RefinedCage cage = Refine(*surface, c.levels);
    const FarBfrAgreement a = CompareFarWithBfr(*surface, cage);
    EXPECT_EQ(a.matched, cage.NumVertices());  // every vertex is a limit point Bfr also finds
    EXPECT_GT(a.withNormal, 0);
    EXPECT_LT(a.maxAngleDeg, 1e-10);
    EXPECT_LT(a.maxDistance, 1e-13);  // the same limit points: measured ≤ 2e-16 × size
  }
}

TEST(RefinedCageStudyTest, RefinedCageShape) {
  auto torus = LoadSurface("catmark_torus.obj", SubdivisionScheme::Catmark);
  ASSERT_TRUE(torus);
  const RefinedCage cage = Refine(*torus, 3);
  // A closed quad torus: 32 faces ×4³, as many vertices as faces (Euler characteristic 0).
  EXPECT_EQ(cage.NumFaces(), 32 * 64);
  EXPECT_EQ(cage.NumVertices(), 32 * 64);
  EXPECT_EQ(cage.triangles.size(), 2u * 32 * 64);
  for (CageVertexClass c : cage.vertexClasses) EXPECT_EQ(c, CageVertexClass::Regular);
  // Far orders every child quad like its parent's (u,v), so cutting corner 0 to corner 2 cuts
  // every cell of a base face along the same diagonal, as NormalMesh does: then every vertex
  // of this all-regular mesh has 6 triangles (cuts radiating from face centres would give some
  // vertices 4 and others 8).
  std::vector<int> trianglesAt(cage.NumVertices(), 0);
  for (const auto& tri : cage.triangles)
    for (std::uint32_t v : tri) ++trianglesAt[v];
  for (int count : trianglesAt) EXPECT_EQ(count, 6);
  for (const glm::dvec3& n : cage.limitNormals) EXPECT_NEAR(glm::length(n), 1.0, 1e-12);

  auto cube = LoadSurface("catmark_cube.obj", SubdivisionScheme::Catmark);
  ASSERT_TRUE(cube);
  int extraordinary = 0;
  for (CageVertexClass c : Refine(*cube, 2).vertexClasses)
    extraordinary += c == CageVertexClass::Extraordinary ? 1 : 0;
  EXPECT_EQ(extraordinary, 8);  // refinement adds only valence-4 vertices
}

TEST(RefinedCageStudyTest, TorusConvergesAtOrderTwo) {
  // catmark_torus is valence 4 everywhere: every face is a bicubic B-spline patch and every
  // refined vertex is regular. The control net approaches the limit with an h² error term and
  // the vertex-normal estimators are centred differences of it, so RMS errors fall as (2^-k)²;
  // `face` normals are one-sided, order 1. Measured over k = 1..5: 1.91–2.02 for the vertex
  // methods, 1.001 for face; ±0.15 leaves room for the h⁴ term at k = 1.
  auto torus = LoadSurface("catmark_torus.obj", SubdivisionScheme::Catmark);
  ASSERT_TRUE(torus);
  const StudyResult r = CageStudy(*torus, {1, 2, 3, 4, 5});
  for (const StudyRow& row : r.rows) {
    EXPECT_EQ(row.source, StudySource::RefinedCage);
    EXPECT_EQ(row.site, StudySite::Vertex);  // no extraordinary or boundary vertex exists
  }
  for (NormalMethod m : AllNormalMethods()) {
    SCOPED_TRACE(std::string(NormalMethodName(m)));
    const ConvergenceOrder* o = Find(r, m, StudySite::Vertex);
    ASSERT_TRUE(o);
    EXPECT_EQ(o->numLevels, 5);
    ASSERT_TRUE(o->rmsOrder);
    EXPECT_NEAR(*o->rmsOrder, m == NormalMethod::Face ? 1.0 : 2.0, 0.15);
  }
  EXPECT_FALSE(Find(r, NormalMethod::Area, StudySite::Extraordinary));
  EXPECT_FALSE(Find(r, NormalMethod::Area, StudySite::Boundary));
}

TEST(RefinedCageStudyTest, CubeExtraordinaryVerticesConvergeSeparately) {
  // The 8 valence-3 vertices of catmark_cube stay extraordinary at every level and are reported
  // in their own site. Their 1-ring shrinks like λ^k, λ = 0.41015 the subdominant eigenvalue of
  // the valence-3 Catmull-Clark subdivision matrix, and the ring's normal error is first order
  // in the ring's size: order −log2 λ = 1.286 per halving. Measured over k = 2..6: 1.31–1.40
  // by method; ±0.15 covers the next eigenvalue's transient at small k.
  auto cube = LoadSurface("catmark_cube.obj", SubdivisionScheme::Catmark);
  ASSERT_TRUE(cube);
  const StudyResult r = CageStudy(*cube, {2, 3, 4, 5, 6});
  const double lambda =
      (5.0 + std::cos(2.0 * M_PI / 3.0) +
       std::cos(M_PI / 3.0) * std::sqrt(2.0 * (9.0 + std::cos(2.0 * M_PI / 3.0)))) /
      16.0;
  for (NormalMethod m : AllNormalMethods()) {
    SCOPED_TRACE(std::string(NormalMethodName(m)));
    const ConvergenceOrder* o = Find(r, m, StudySite::Extraordinary);
    ASSERT_TRUE(o);
    ASSERT_TRUE(o->rmsOrder);
    EXPECT_NEAR(*o->rmsOrder, -std::log2(lambda), 0.15);
    double previous = std::numeric_limits<double>::infinity();
    for (const StudyRow& row : r.rows) {
      if (row.method != m || row.site != StudySite::Extraordinary) continue;
      // Vertex count per site: the EVs only, never mixed into `vertex`. For `face`, one count
      // per triangle corner: 3 quads at each EV, each cut along its (u,v) diagonal, which
      // passes through the EV in the faces where it is base corner 0 or 2 (2 of 4 corners of
      // each of the 6 faces): 8·3 + 6·2 = 36.
      EXPECT_EQ(row.stats.count, m == NormalMethod::Face ? 36 : 8);
      EXPECT_LT(row.stats.maxDeg, previous);  // converges: smaller at every level
      previous = row.stats.maxDeg;
    }
  }
  // The regular vertices: 6·4^k faces, 6·4^k + 2 vertices, 8 of them extraordinary.
  for (const StudyRow& row : r.rows) {
    if (row.method == NormalMethod::Area && row.site == StudySite::Vertex) {
      EXPECT_EQ(row.stats.count, 6 * (row.level * row.level) + 2 - 8);
    }
  }
}

TEST(RefinedCageStudyTest, CsvAndJsonAgreeWithoutNaN) {
  // An open, creased shape so the boundary site appears too, plus the regular torus.
  StudyResult r;
  std::string error;
  auto dart = LoadSurface("catmark_dart_edgecorner.obj", SubdivisionScheme::Catmark);
  auto xord = LoadSurface("catmark_xord_interior.obj", SubdivisionScheme::Catmark);
  ASSERT_TRUE(dart && xord);
  ASSERT_TRUE(RunRefinedCageStudy(*dart, std::vector<int>{1, 2, 3}, AllNormalMethods(), &r, &error))
      << error;
  bool boundary = false, extraordinary = false;
  for (const StudyRow& row : r.rows) {
    boundary = boundary || row.site == StudySite::Boundary;
    extraordinary = extraordinary || row.site == StudySite::Extraordinary;
  }
  StudyResult r2;
  ASSERT_TRUE(
      RunRefinedCageStudy(*xord, std::vector<int>{1, 2, 3}, AllNormalMethods(), &r2, &error))
      << error;
  for (const StudyRow& row : r2.rows)
    extraordinary = extraordinary || row.site == StudySite::Extraordinary;
  EXPECT_TRUE(boundary);
  EXPECT_TRUE(extraordinary);

  for (const StudyResult* result : {&r, &r2}) {
    const std::string csv = StudyCsv(*result, "m.obj");
    const StudyOptions options;
    const nlohmann::json json = nlohmann::json::parse(StudyJson(*result, "m.obj", options));
    EXPECT_EQ(csv.find("nan"), std::string::npos);
    std::istringstream lines(csv);
    std::string line;
    std::getline(lines, line);
    EXPECT_EQ(line, "model,level,method,site,count,max_deg,rms_deg,mean_deg,p99_deg");
    std::size_t k = 0;
    while (std::getline(lines, line)) {
      ASSERT_LT(k, json["rows"].size());
      const nlohmann::json& row = json["rows"][k++];
      std::vector<std::string> field;
      std::istringstream cells(line);
      for (std::string cell; std::getline(cells, cell, ',');) field.push_back(cell);
      ASSERT_EQ(field.size(), 9u);
      EXPECT_EQ(std::stoi(field[1]), row["level"].get<int>());
      EXPECT_EQ(field[2], row["method"].get<std::string>());
      EXPECT_EQ(field[2].rfind("refined:", 0), 0u);  // never confused with limit rows
      EXPECT_EQ(field[3], row["site"].get<std::string>());
      EXPECT_EQ(std::stoll(field[4]), row["count"].get<long long>());
      const char* keys[] = {"max_deg", "rms_deg", "mean_deg", "p99_deg"};
      for (int c = 0; c < 4; ++c) {
        const double value = std::stod(field[5 + c]);
        EXPECT_TRUE(std::isfinite(value));
        EXPECT_EQ(value, row[keys[c]].get<double>());  // 17 digits: exact round trip
      }
    }
    EXPECT_EQ(k, json["rows"].size());
    for (const nlohmann::json& o : json["orders"])
      EXPECT_EQ(o["method"].get<std::string>().rfind("refined:", 0), 0u);
  }
}

TEST(RefinedCageStudyTest, ImpossibleLevelsAreClearErrors) {
  auto cube = LoadSurface("catmark_cube.obj", SubdivisionScheme::Catmark);
  ASSERT_TRUE(cube);
  RefinedCage cage;
  std::string error;
  EXPECT_FALSE(RefineCage(*cube, -1, &cage, &error));
  EXPECT_NE(error.find("out of range, expected 0..10"), std::string::npos) << error;
  EXPECT_FALSE(RefineCage(*cube, kMaxRefineLevel + 1, &cage, &error));
  EXPECT_NE(error.find("catmark_cube.obj"), std::string::npos) << error;
  // 6·4^9 = 1.6M faces is allowed; 6·4^10 = 6.3M is above the 4M limit.
  EXPECT_FALSE(RefineCage(*cube, 10, &cage, &error));
  EXPECT_NE(error.find("6291456 faces, above the limit of 4194304"), std::string::npos) << error;

  auto bilinear = LoadSurface("bilinear_cube.obj", SubdivisionScheme::Bilinear);
  ASSERT_TRUE(bilinear);
  EXPECT_FALSE(RefineCage(*bilinear, 1, &cage, &error));
  EXPECT_NE(error.find("smooth scheme"), std::string::npos) << error;

  // Level 0 of a cage with triangles under Catmull-Clark has no exact limit masks; level 1
  // (all quads) does.
  auto pyramid = LoadSurface("catmark_pyramid.obj", SubdivisionScheme::Catmark);
  ASSERT_TRUE(pyramid);
  EXPECT_FALSE(RefineCage(*pyramid, 0, &cage, &error));
  EXPECT_NE(error.find("refine at least once"), std::string::npos) << error;
  EXPECT_TRUE(RefineCage(*pyramid, 1, &cage, &error)) << error;

  StudyResult result;
  EXPECT_FALSE(RunRefinedCageStudy(*cube, std::vector<int>{}, AllNormalMethods(), &result, &error));
  EXPECT_NE(error.find("no refinement levels"), std::string::npos) << error;
  EXPECT_TRUE(result.rows.empty());
}

}  // namespace
}  // namespace patchlight
