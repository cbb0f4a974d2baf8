// Mesh normals: welding (whole shared edges only, poles merged), the estimators' known exact
// cases, and the renderer's lookup.
#include "surfaces/mesh_normals.h"

#include "surfaces/builtin_models.h"
#include "surfaces/model_loader.h"
#include "surfaces/normal_study.h"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <set>

namespace patchlight {
namespace {

const std::array<NormalMethod, 6> kVertexMethods = {
    NormalMethod::Uniform, NormalMethod::Area,    NormalMethod::Angle,
    NormalMethod::Max,     NormalMethod::InvEdge, NormalMethod::SqrtInvEdge};

NormalMesh Build(const PatchSet& surface, MeshOptions options) {
  NormalMesh mesh;
  std::string error;
  EXPECT_TRUE(BuildMesh(surface, options, &mesh, &error)) << error;
  return mesh;
}

// Each undirected edge and how many triangles use it; each directed edge must be used once.
std::map<std::pair<uint32_t, uint32_t>, int> EdgeUse(const NormalMesh& mesh) {
  std::map<std::pair<uint32_t, uint32_t>, int> use;
  std::set<std::pair<uint32_t, uint32_t>> directed;
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = t[k], b = t[(k + 1) % 3];
      EXPECT_TRUE(directed.insert({a, b}).second) << "directed edge used twice: inconsistent";
      ++use[{std::min(a, b), std::max(a, b)}];
    }
  }
  return use;
}

// A UV sphere (radius r, `rings` latitude bands, `segments` longitude steps) with one vertex
// per pole, its points optionally moved along the sphere by a seeded random amount.
void UvSphere(int rings, int segments, double r, double wobble, std::vector<glm::dvec3>* pos,
              std::vector<std::array<uint32_t, 3>>* tris) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> d(-wobble, wobble);
  const double pi = std::numbers::pi;
  pos->push_back({0, 0, r});
  for (int i = 1; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      const double theta = pi * (i + d(rng)) / rings, phi = 2 * pi * (j + d(rng)) / segments;
      pos->push_back(r * glm::dvec3(std::sin(theta) * std::cos(phi),
                                    std::sin(theta) * std::sin(phi), std::cos(theta)));
    }
  pos->push_back({0, 0, -r});
  auto at = [&](int i, int j) { return uint32_t(1 + (i - 1) * segments + (j % segments)); };
  const uint32_t south = uint32_t(pos->size() - 1);
  for (int j = 0; j < segments; ++j) {
    tris->push_back({0, at(1, j), at(1, j + 1)});
    for (int i = 1; i + 1 < rings; ++i) {
      tris->push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      tris->push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
    tris->push_back({at(rings - 1, j), south, at(rings - 1, j + 1)});
  }
}

TEST(MeshNormalsTest, MethodNamesRoundTrip) {
  EXPECT_EQ(AllNormalMethods().size(), 7u);
  for (NormalMethod m : AllNormalMethods()) EXPECT_EQ(ParseNormalMethod(NormalMethodName(m)), m);
  EXPECT_FALSE(ParseNormalMethod("gouraud"));
}

// Max 1999: the weights e1×e2/(|e1|²|e2|²) are exact when a vertex's neighbours lie on a sphere
// through it, for any such mesh. The other weights are not, which keeps the test honest.
TEST(MeshNormalsTest, MaxIsExactOnAWeldedUvSphere) {
  for (double wobble : {0.0, 0.3}) {
    std::vector<glm::dvec3> pos;
    std::vector<std::array<uint32_t, 3>> tris;
    UvSphere(12, 20, 2.5, wobble, &pos, &tris);
    const auto max = ComputeVertexNormals(pos, tris, NormalMethod::Max);
    const auto area = ComputeVertexNormals(pos, tris, NormalMethod::Area);
    double worstArea = 0.0;
    for (size_t v = 0; v < pos.size(); ++v) {
      const glm::dvec3 exact = glm::normalize(pos[v]);
      // kExactDegrees = 1e-9°: rounding in ~20 summed terms of size 1/h² is ~1e-14°.
      EXPECT_LE(AngleDegrees(max[v], exact), kExactDegrees) << "vertex " << v;
      worstArea = std::max(worstArea, AngleDegrees(area[v], exact));
    }
    if (wobble > 0.0) {
      EXPECT_GT(worstArea, 1e-3);  // an irregular mesh: area weights are off
    }
  }
}

TEST(MeshNormalsTest, RationalSphereWeldsClosedWithOneVertexPerPole) {
  auto sphere = MakeRationalSphere();
  for (double jitter : {0.0, 0.2}) {
    const NormalMesh mesh = Build(*sphere, {.level = 12, .jitter = jitter, .seed = 3});
    // Closed and watertight: every undirected edge has exactly two triangles, χ = V − E + F = 2.
    const auto use = EdgeUse(mesh);
    for (const auto& [edge, count] : use) EXPECT_EQ(count, 2);
    EXPECT_EQ(mesh.NumVertices() - int(use.size()) + mesh.NumTriangles(), 2);
    int degenerate = 0;
    for (int v = 0; v < mesh.NumVertices(); ++v) {
      EXPECT_FALSE(mesh.vertexFlags[v] & kVertexBoundary) << "vertex " << v;
      if (mesh.vertexFlags[v] & kVertexDegenerate) {
        ++degenerate;
        EXPECT_NEAR(std::abs(mesh.positions[v].z), 1.0, 1e-12);  // a pole
      }
    }
    EXPECT_EQ(degenerate, 2);
    NormalMesh withMax = mesh;
    ComputeMeshNormals(withMax, NormalMethod::Max);
    for (int v = 0; v < mesh.NumVertices(); ++v)
      EXPECT_LE(AngleDegrees(withMax.vertexNormals[v], SphereNormal(mesh.positions[v])),
                kExactDegrees)
          << "vertex " << v << " at z = " << mesh.positions[v].z;
    for (const glm::dvec3& n : mesh.triangleNormals) EXPECT_NEAR(glm::length(n), 1.0, 1e-12);
  }
}

// The teapot's handle and spout cut into the body without sharing edges: whole-edge welding
// must leave them apart, though their ends touch it.
TEST(MeshNormalsTest, TeapotWeldsOnlySharedEdges) {
  std::string error;
  auto teapot = BuiltinModel("builtin:teapot", &error);
  ASSERT_TRUE(teapot) << error;
  const NormalMesh mesh = Build(*teapot, {.level = 8});
  const auto use = EdgeUse(mesh);
  for (const auto& [edge, count] : use) EXPECT_LE(count, 2);
  // Coincident but unwelded vertices exist, and where a handle or spout vertex sits on the body
  // the exact normals disagree, so merging them would have been wrong.
  int touching = 0;
  double widest = 0.0;
  for (int a = 0; a < mesh.NumVertices(); ++a) {
    const int pa = mesh.vertexRefs[a].patch;
    if (pa < 12 || pa > 19) continue;  // handle 12-15, spout 16-19
    for (int b = 0; b < mesh.NumVertices(); ++b) {
      const int pb = mesh.vertexRefs[b].patch;
      if (pb < 4 || pb > 11) continue;  // body 4-11
      if (glm::length(mesh.positions[a] - mesh.positions[b]) > 1e-9) continue;
      ++touching;
      widest = std::max(widest, AngleDegrees(mesh.exactNormals[a], mesh.exactNormals[b]));
    }
  }
  EXPECT_GT(touching, 0);
  EXPECT_GT(widest, 100.0);
  // Lid and bottom poles are one vertex each.
  int lidTop = 0, bottom = 0;
  for (int v = 0; v < mesh.NumVertices(); ++v) {
    if (glm::length(mesh.positions[v] - glm::dvec3(0, 0, 3.15)) < 1e-9) ++lidTop;
    if (glm::length(mesh.positions[v]) < 1e-9) ++bottom;
  }
  EXPECT_EQ(lidTop, 1);
  EXPECT_EQ(bottom, 1);
}

// The lid's cusp (0,0,3.15) is a pole of four knob patches: with the zero-area triangles
// dropped, its fan is 4-fold symmetric and every estimator gives the exact normal (0,0,1).
// So is the bottom's pole (0,0,0) with (0,0,−1).
TEST(MeshNormalsTest, TeapotPolesAreExactForEveryMethod) {
  std::string error;
  auto teapot = BuiltinModel("builtin:teapot", &error);
  ASSERT_TRUE(teapot) << error;
  for (int level : {4, 9, 16}) {
    NormalMesh mesh = Build(*teapot, {.level = level});
    for (const auto& [point, normal] : {std::pair{glm::dvec3(0, 0, 3.15), glm::dvec3(0, 0, 1)},
                                        std::pair{glm::dvec3(0, 0, 0), glm::dvec3(0, 0, -1)}}) {
      int pole = -1;
      for (int v = 0; v < mesh.NumVertices(); ++v)
        if (glm::length(mesh.positions[v] - point) < 1e-9) pole = v;
      ASSERT_GE(pole, 0);
      EXPECT_TRUE(mesh.vertexFlags[pole] & kVertexDegenerate);
      EXPECT_FALSE(mesh.vertexFlags[pole] & kVertexBoundary);
      EXPECT_LE(AngleDegrees(mesh.exactNormals[pole], normal), kExactDegrees);
      for (NormalMethod m : kVertexMethods) {
        ComputeMeshNormals(mesh, m);
        EXPECT_LE(AngleDegrees(mesh.vertexNormals[pole], normal), kExactDegrees)
            << NormalMethodName(m) << " at level " << level;
      }
    }
  }
}

// Triangle domains (Loop): the icosahedron's limit surface welds into a closed mesh.
TEST(MeshNormalsTest, LoopSurfaceWeldsClosed) {
  std::string error;
  LoadedModel model =
      LoadModel(std::string(PATCHLIGHT_TEST_DATA_DIR) + "/subdiv/loop_icosahedron.obj", {}, &error);
  ASSERT_TRUE(model.surface) << error;
  const NormalMesh mesh = Build(*model.surface, {.level = 6, .jitter = 0.2});
  const auto use = EdgeUse(mesh);
  for (const auto& [edge, count] : use) EXPECT_EQ(count, 2);
  EXPECT_EQ(mesh.NumVertices() - int(use.size()) + mesh.NumTriangles(), 2);
  EXPECT_EQ(mesh.NumTriangles(), 20 * 6 * 6);
}

// Locate returns a triangle of the asked patch whose (u,v) corners reproduce the point.
TEST(MeshNormalsTest, LocateFindsTheCoveringTriangle) {
  auto torus = MakeRationalTorus();
  NormalMesh mesh = Build(*torus, {.level = 7, .jitter = 0.2, .seed = 11});
  ComputeMeshNormals(mesh, NormalMethod::Angle);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int k = 0; k < 2000; ++k) {
    const int patch = int(rng() % uint32_t(mesh.numPatches));
    const glm::dvec2 uv(unit(rng), unit(rng));
    const auto hit = mesh.Locate(patch, uv);
    ASSERT_TRUE(hit);
    EXPECT_EQ(mesh.trianglePatch[hit->triangle], patch);
    const auto& c = mesh.triangleUV[hit->triangle];
    const glm::dvec3 b = hit->barycentric;
    // 1e-12: barycentric weights from a 2×2 solve on coordinates of size 1.
    EXPECT_GE(std::min({b[0], b[1], b[2]}), -1e-12);
    const glm::dvec2 back = b[0] * c[0] + b[1] * c[1] + b[2] * c[2];
    EXPECT_NEAR(back.x, uv.x, 1e-12);
    EXPECT_NEAR(back.y, uv.y, 1e-12);
    EXPECT_NEAR(glm::length(mesh.ShadingNormal(hit->triangle, b)), 1.0, 1e-12);
  }
}

TEST(MeshNormalsTest, ImpossibleOptionsAreRejected) {
  auto sphere = MakeRationalSphere();
  NormalMesh mesh;
  std::string error;
  EXPECT_FALSE(BuildMesh(*sphere, {.level = 0}, &mesh, &error));
  EXPECT_NE(error.find("level 0"), std::string::npos) << error;
  EXPECT_FALSE(BuildMesh(*sphere, {.level = 4, .jitter = 0.3}, &mesh, &error));
  EXPECT_NE(error.find("jitter"), std::string::npos) << error;
}

}  // namespace
}  // namespace patchlight
