// The CAD reader against OpenCASCADE itself: every converted patch at random (s,t) against
// OpenCASCADE's evaluation of the original surface at the mapped (U,V), and every face's trim
// domain against BRepClass_FaceClassifier. The test links OpenCASCADE directly (only the
// program must not).
//
// Tolerances: positions and first derivatives (per unit of the patch's own s, t) within
// 1e-9 × the model's diagonal, normals within 1e-8 rad (where the surface's normal is defined:
// |dS/dU × dS/dV| ≥ 1e-6 |dS/dU||dS/dV|), classification exact at every point farther than
// 1e-7 of the face's UV diagonal from its boundary.
#include "surfaces/cad_reader.h"
#include "tests/cad_test_data.h"

#include "surfaces/bezier_patch.h"
#include "surfaces/model_loader.h"

#include <BRepClass_FaceClassifier.hxx>
#include <BRepTools.hxx>
#include <BRep_Builder.hxx>
#include <BRep_TVertex.hxx>
#include <BRep_Tool.hxx>
#include <Geom2dAPI_ProjectPointOnCurve.hxx>
#include <Geom2d_Curve.hxx>
#include <Geom_Surface.hxx>
#include <STEPControl_Reader.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <gp_Vec.hxx>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

namespace patchlight {
namespace {

// OpenCASCADE's own reading of the same file, faces in the same (TopExp_Explorer) order.
std::vector<TopoDS_Face> OcctFaces(const std::string& path) {
  TopoDS_Shape shape;
  if (path.ends_with(".brep")) {
    BRep_Builder b;
    EXPECT_TRUE(BRepTools::Read(shape, path.c_str(), b));
  } else {
    STEPControl_Reader r;
    EXPECT_EQ(r.ReadFile(path.c_str()), IFSelect_RetDone);
    r.TransferRoots();
    shape = r.OneShape();
  }
  std::vector<TopoDS_Face> faces;
  for (TopExp_Explorer x(shape, TopAbs_FACE); x.More(); x.Next())
    faces.push_back(TopoDS::Face(x.Current()));
  return faces;
}

CadModel Read(const char* name) {
  std::string error;
  std::optional<CadModel> m = ReadCadFile(CadTestPart(name), CadReadOptions{}, &error);
  EXPECT_TRUE(m) << error;
  return m ? std::move(*m) : CadModel{};
}

glm::dvec3 G(const gp_XYZ& v) {
  return glm::dvec3(v.X(), v.Y(), v.Z());
}

struct Oracle {
  glm::dvec3 P{0.0}, N{0.0};
  glm::dvec3 dPdU{0.0}, dPdV{0.0};  // native first derivatives (D1), located
  bool normalDefined = false;
};

// The original surface of `face` at native (U,V), moved by its location, with the face's
// orientation on the normal.
Oracle Evaluate(const TopoDS_Face& face, glm::dvec2 uv) {
  TopLoc_Location loc;
  const Handle(Geom_Surface)& s = BRep_Tool::Surface(face, loc);
  gp_Pnt p;
  gp_Vec du, dv;
  s->D1(uv.x, uv.y, p, du, dv);
  const gp_Trsf t = loc.Transformation();
  p.Transform(t);
  du.Transform(t);
  dv.Transform(t);
  const gp_Vec n = du.Crossed(dv);
  Oracle o;
  o.P = G(p.XYZ());
  o.dPdU = G(du.XYZ());
  o.dPdV = G(dv.XYZ());
  o.normalDefined = n.Magnitude() >= 1e-6 * du.Magnitude() * dv.Magnitude() && n.Magnitude() > 0;
  if (o.normalDefined)
    o.N = G(n.XYZ()) / n.Magnitude() * (face.Orientation() == TopAbs_REVERSED ? -1.0 : 1.0);
  return o;
}

double Angle(glm::dvec3 a, glm::dvec3 b) {
  return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

// Every patch at `n` random (s,t) of its face's trimmed domain (points the face's trims cut
// away are drawn again) against OpenCASCADE at the mapped (U,V): positions, normals and first
// derivatives.
//
// Derivatives: the patch is B(s,t) = S(U(s), V(t)) with the separable AxisMap of the patch, so
// by the chain rule dB/ds = dS/dU · U'(s) and dB/dt = dS/dV · V'(t), with OpenCASCADE's D1 for
// dS/dU, dS/dV and AxisMap::Derivative for U', V' (a REVERSED face's patch is mirrored in s
// and its map reversed, so the rule holds unchanged). A derivative is a length per unit of s:
// it is the degree times differences of control points, each carrying the position error, so
// its error is bounded like a position's, relative to the model's diagonal: 1e-9 (measured
// ≈ 1e-14). The error relative to the derivative's own length is printed, not asserted: at a
// pole dS/dU vanishes and any relative error is rounding over zero.
void CheckAgainstOcct(const char* name, int n) {
  const CadModel m = Read(name);
  ASSERT_TRUE(m.surface);
  const std::vector<TopoDS_Face> faces = OcctFaces(CadTestPart(name));
  ASSERT_EQ(static_cast<int>(faces.size()), m.numFaces);
  EXPECT_TRUE(m.failures.empty()) << m.failures.front().reason;
  // Both parts convert exactly: an approximated face would mean a missing exact map.
  EXPECT_EQ(m.NumApproximated(), 0);
  const double diag = glm::length(m.bounds.Diagonal());
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double worstP = 0.0, worstN = 0.0, worstD = 0.0, worstRelD = 0.0;
  int normals = 0, points = 0;
  std::vector<int> perFace(m.faces.size(), 0);
  for (int p = 0; p < m.surface->NumPatches(); ++p) {
    const CadFaceSummary& f = m.faces[m.patchFace[p]];
    const PatchTrim* trim = m.surface->Trim(p);
    ASSERT_NE(trim, nullptr);
    for (int k = 0, tries = 0; k < n && tries < 20 * n; ++tries) {
      const glm::dvec2 st(unit(rng), unit(rng));
      if (!trim->Contains(st)) continue;
      ++k;
      ++points;
      ++perFace[m.patchFace[p]];
      const SurfaceSample b = m.surface->EvaluateOne(p, st);
      const Oracle o = Evaluate(faces[f.index], trim->faceFromPatch.Apply(st));
      const std::string where = std::string(name) + " patch " + std::to_string(p) + " (face " +
                                std::to_string(f.index) + ", " + f.surfaceType +
                                (f.reversed ? ", reversed" : "") + ") at (" + std::to_string(st.x) +
                                ", " + std::to_string(st.y) + ")";
      const double dp = glm::length(b.P - o.P) / diag;
      worstP = std::max(worstP, dp);
      EXPECT_LE(dp, 1e-9) << where;
      const glm::dvec2 chain = trim->faceFromPatch.Derivative(st);
      const glm::dvec3 wantU = o.dPdU * chain.x, wantV = o.dPdV * chain.y;
      const double du = glm::length(b.dPdu - wantU) / diag, dv = glm::length(b.dPdv - wantV) / diag;
      worstD = std::max({worstD, du, dv});
      EXPECT_LE(du, 1e-9) << where << ": dP/ds";
      EXPECT_LE(dv, 1e-9) << where << ": dP/dt";
      if (glm::length(wantU) > 1e-6 * diag)
        worstRelD = std::max(worstRelD, du * diag / glm::length(wantU));
      if (glm::length(wantV) > 1e-6 * diag)
        worstRelD = std::max(worstRelD, dv * diag / glm::length(wantV));
      if (o.normalDefined && b.normalDefined) {
        const double a = Angle(b.N, o.N);
        worstN = std::max(worstN, a);
        ++normals;
        EXPECT_LE(a, 1e-8) << where;
      }
    }
  }
  // Every face was sampled inside its trims, and most samples had a normal to compare.
  for (size_t f = 0; f < m.faces.size(); ++f)
    EXPECT_GT(perFace[f], 0) << name << " face " << m.faces[f].index << " never sampled";
  EXPECT_GT(normals, points / 2);
  std::printf(
      "%s: %d patches, %d points in the trims, worst position error %.2e of the diagonal, "
      "derivative %.2e of the diagonal (%.2e of its length), normal %.2e rad\n",
      name, m.surface->NumPatches(), points, worstP, worstD, worstRelD, worstN);
}

TEST(CadReader, ScrewStepMatchesOpenCascade) {
  CheckAgainstOcct("screw.step", 200);
}
TEST(CadReader, BottleBrepMatchesOpenCascade) {
  CheckAgainstOcct("bottle.brep", 100);
}
TEST(CadReader, HammerFaceMatchesOpenCascade) {
  CheckAgainstOcct("hammer_face21.brep", 200);
}

// Distance in (U,V) from uv to the face's boundary: the nearest point of every edge's pcurve
// (its ends, and the feet of perpendiculars by Geom2dAPI_ProjectPointOnCurve). A seam edge
// occurs twice in the face's edges, once per pcurve, so both copies are measured.
double BoundaryDistance(const TopoDS_Face& fwd, glm::dvec2 uv) {
  const gp_Pnt2d q(uv.x, uv.y);
  double best = std::numeric_limits<double>::infinity();
  for (TopExp_Explorer x(fwd, TopAbs_EDGE); x.More(); x.Next()) {
    double first = 0.0, last = 0.0;
    const Handle(Geom2d_Curve) c =
        BRep_Tool::CurveOnSurface(TopoDS::Edge(x.Current()), fwd, first, last);
    if (c.IsNull()) continue;
    best = std::min({best, q.Distance(c->Value(first)), q.Distance(c->Value(last))});
    Geom2dAPI_ProjectPointOnCurve feet(q, c, first, last);
    for (int k = 1; k <= feet.NbPoints(); ++k) best = std::min(best, feet.Distance(k));
  }
  return best;
}

// Random (U,V) of every face's bounds, and near its boundary, farther than 1e-7 of the face's UV
// diagonal from its boundary (the distance measured independently, above): patchlight's exact trim
// test and OpenCASCADE's classifier (at that tolerance) must both be sure, and agree, at every one.
void CheckClassification(const char* name, int n) {
  const CadModel m = Read(name);
  ASSERT_TRUE(m.surface);
  const std::vector<TopoDS_Face> faces = OcctFaces(CadTestPart(name));
  ASSERT_EQ(m.faces.size(), faces.size());  // every face of the part is classified
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int tested = 0, inside = 0, near = 0;
  for (const CadFaceSummary& f : m.faces) {
    const TrimDomain& domain = *m.surface->Trim(f.firstPatch)->domain;
    const TopoDS_Face fwd = TopoDS::Face(faces[f.index].Oriented(TopAbs_FORWARD));
    const glm::dvec2 lo = f.domain.min, size = f.domain.max - f.domain.min;
    const double tol = 1e-7 * glm::length(size);
    std::vector<TopoDS_Edge> edges;
    for (TopExp_Explorer x(fwd, TopAbs_EDGE); x.More(); x.Next())
      edges.push_back(TopoDS::Edge(x.Current()));
    for (int k = 0; k < n; ++k) {
      glm::dvec2 uv = lo + size * glm::dvec2(unit(rng), unit(rng));
      // A third of the points near the boundary, where a trim test goes wrong if it does:
      // off a random point of a random pcurve, across it, by 10^-6.5 … 10^-3 of the diagonal.
      if (k % 3 == 0 && !edges.empty()) {
        double first = 0.0, last = 0.0;
        const Handle(Geom2d_Curve) c =
            BRep_Tool::CurveOnSurface(edges[rng() % edges.size()], fwd, first, last);
        gp_Pnt2d on;
        gp_Vec2d d;
        c->D1(first + (last - first) * unit(rng), on, d);
        if (d.Magnitude() > 0) {
          const double off = std::pow(10.0, -6.5 + 3.5 * unit(rng)) * glm::length(size);
          const glm::dvec2 across = glm::dvec2(-d.Y(), d.X()) / d.Magnitude();
          uv = glm::dvec2(on.X(), on.Y()) + (unit(rng) < 0.5 ? off : -off) * across;
        }
      }
      if (BoundaryDistance(fwd, uv) <= tol) {
        ++near;
        continue;
      }
      BRepClass_FaceClassifier c(fwd, gp_Pnt2d(uv.x, uv.y), tol);
      ++tested;
      inside += c.State() == TopAbs_IN;
      const std::string where = std::string(name) + " face " + std::to_string(f.index) + " (" +
                                f.surfaceType + ") at (" + std::to_string(uv.x) + ", " +
                                std::to_string(uv.y) + ")";
      EXPECT_NE(c.State(), TopAbs_ON) << where;
      EXPECT_EQ(domain.Contains(uv), c.State() == TopAbs_IN) << where;
    }
  }
  // Both answers occur, so the test can fail either way.
  EXPECT_GT(inside, tested / 10);
  EXPECT_LT(inside, tested);
  std::printf("%s: %d points classified (%d inside), %d within 1e-7 of the boundary skipped\n",
              name, tested, inside, near);
}

TEST(CadReader, ScrewTrimsAgreeWithOpenCascadeClassifier) {
  CheckClassification("screw.step", 300);
}
TEST(CadReader, BottleTrimsAgreeWithOpenCascadeClassifier) {
  CheckClassification("bottle.brep", 100);
}
TEST(CadReader, HammerFaceTrimsAgreeWithOpenCascadeClassifier) {
  CheckClassification("hammer_face21.brep", 600);
}

// Face 21 of Debian's hammer.iges (tests/data/cad/README.md): its loop's pcurves meet only
// within their vertices' tolerance, 9.3e-8 apart in a (U,V) box 0.037 across (2.5e-6 of it,
// above the relative joint tolerance). The vertex tolerance (9.2e-5 mm, over |dS/dU| ≈ 1e3 mm
// per unit) closes the loop; the same face with its vertex tolerances cut to 1e-9 mm must fail.
TEST(CadReader, LoopClosesWithinItsVertexTolerance) {
  const CadModel m = Read("hammer_face21.brep");
  ASSERT_TRUE(m.surface);
  ASSERT_EQ(m.numFaces, 1);
  EXPECT_TRUE(m.failures.empty());
  EXPECT_GT(m.maxJointGap, kCadJointTolerance);  // the relative rule alone would refuse it

  TopoDS_Shape face;
  BRep_Builder b;
  ASSERT_TRUE(BRepTools::Read(face, CadTestPart("hammer_face21.brep").c_str(), b));
  for (TopExp_Explorer x(face, TopAbs_VERTEX); x.More(); x.Next())
    Handle(BRep_TVertex)::DownCast(x.Current().TShape())->Tolerance(1e-9);
  std::filesystem::create_directories(PATCHLIGHT_TEST_OUTPUT_DIR);
  const std::string tight = std::string(PATCHLIGHT_TEST_OUTPUT_DIR) + "/hammer_face21_tight.brep";
  ASSERT_TRUE(BRepTools::Write(face, tight.c_str()));
  std::string error;
  EXPECT_FALSE(ReadCadFile(tight, {}, &error));
  EXPECT_NE(error.find("loop does not close"), std::string::npos) << error;
}

// The bottle's thread is a cylinder face over 1.96 turns: its patches must cover the whole U
// range (OpenCASCADE's conversion alone covers it modulo 2π) and match the surface there.
TEST(CadReader, BottleThreadFaceCoversMoreThanOneTurn) {
  const CadModel m = Read("bottle.brep");
  ASSERT_TRUE(m.surface);
  const CadFaceSummary* thread = nullptr;
  for (const CadFaceSummary& f : m.faces)
    if (f.surfaceType == "cylinder" && f.domain.max.x - f.domain.min.x > 2 * std::numbers::pi + 1)
      thread = &f;
  ASSERT_NE(thread, nullptr);
  EXPECT_NEAR((thread->domain.max.x - thread->domain.min.x) / (2 * std::numbers::pi), 1.96, 0.01);
  double lo = 1e300, hi = -1e300;
  for (int p = thread->firstPatch; p < thread->firstPatch + thread->numPatches; ++p) {
    const ParamMap& map = m.surface->Trim(p)->faceFromPatch;
    lo = std::min({lo, map.u.Apply(0), map.u.Apply(1)});
    hi = std::max({hi, map.u.Apply(0), map.u.Apply(1)});
  }
  EXPECT_DOUBLE_EQ(lo, thread->domain.min.x);
  EXPECT_DOUBLE_EQ(hi, thread->domain.max.x);
  // Half of the face lies in its second turn: points there are in the domain and on the surface.
  const std::vector<TopoDS_Face> faces = OcctFaces(CadTestPart("bottle.brep"));
  const double diag = glm::length(m.bounds.Diagonal());
  int checked = 0;
  for (int p = thread->firstPatch; p < thread->firstPatch + thread->numPatches; ++p) {
    const ParamMap& map = m.surface->Trim(p)->faceFromPatch;
    if (std::min(map.u.Apply(0), map.u.Apply(1)) < thread->domain.min.x + 2 * std::numbers::pi)
      continue;
    const glm::dvec2 st(0.5, 0.5);
    const Oracle o = Evaluate(faces[thread->index], map.Apply(st));
    EXPECT_LE(glm::length(m.surface->EvaluateOne(p, st).P - o.P), 1e-9 * diag);
    ++checked;
  }
  EXPECT_GT(checked, 0);
}

// A sphere's pole: the patch edge collapses and its normal is the limit, the sphere's axis
// direction the face's orientation says, which OpenCASCADE gives just off the pole.
TEST(CadReader, SpherePoleHasTheLimitNormal) {
  const CadModel m = Read("bottle.brep");
  ASSERT_TRUE(m.surface);
  const std::vector<TopoDS_Face> faces = OcctFaces(CadTestPart("bottle.brep"));
  const auto& set = static_cast<const BezierPatchSet&>(*m.surface->Base());
  int poles = 0;
  for (int p = 0; p < m.surface->NumPatches(); ++p) {
    const CadFaceSummary& f = m.faces[m.patchFace[p]];
    if (f.surfaceType != "sphere") continue;
    const BezierPatch& patch = set.Patch(p);
    for (auto [edge, t] : {std::pair{QuadEdge::V0, 0.0}, std::pair{QuadEdge::V1, 1.0}}) {
      if (!patch.EdgeCollapsed(edge)) continue;
      ++poles;
      const ParamMap& map = m.surface->Trim(p)->faceFromPatch;
      const SurfaceSample at = m.surface->EvaluateOne(p, {0.3, t});
      ASSERT_TRUE(at.normalDefined);
      glm::dvec2 uv = map.Apply({0.3, t});
      uv.y += (t == 0.0 ? 1.0 : -1.0) * 1e-7 * (map.v.Apply(1) > map.v.Apply(0) ? 1 : -1);
      const Oracle o = Evaluate(faces[f.index], uv);
      ASSERT_TRUE(o.normalDefined);
      EXPECT_LE(Angle(at.N, o.N), 1e-6) << "patch " << p;
    }
  }
  EXPECT_GT(poles, 0);
}

// The screw's cylinder is closed: its seam is walked twice and points on both sides of it
// belong to the face.
TEST(CadReader, ScrewSeamIsKeptTwice) {
  const CadModel m = Read("screw.step");
  ASSERT_TRUE(m.surface);
  int seamFaces = 0;
  for (const CadFaceSummary& f : m.faces) {
    if (f.numSeamEdges == 0) continue;
    ++seamFaces;
    EXPECT_EQ(f.numSeamEdges % 2, 0) << "face " << f.index;
    const TrimDomain& d = *m.surface->Trim(f.firstPatch)->domain;
    const double vMid = 0.5 * (f.domain.min.y + f.domain.max.y);
    const double eps = 1e-6 * (f.domain.max.x - f.domain.min.x);
    // Near both copies of the seam, at mid-height of a face that covers the full turn.
    if (f.domain.max.x - f.domain.min.x >= 2 * std::numbers::pi - 1e-9) {
      EXPECT_TRUE(d.Contains({f.domain.min.x + eps, vMid})) << "face " << f.index;
      EXPECT_TRUE(d.Contains({f.domain.max.x - eps, vMid})) << "face " << f.index;
    }
  }
  EXPECT_GT(seamFaces, 0);
}

// A REVERSED face's normal is the opposite of dS/dU × dS/dV of its surface.
TEST(CadReader, ReversedFacesFlipTheirNormal) {
  const CadModel m = Read("screw.step");
  ASSERT_TRUE(m.surface);
  const std::vector<TopoDS_Face> faces = OcctFaces(CadTestPart("screw.step"));
  int reversed = 0;
  for (int p = 0; p < m.surface->NumPatches(); ++p) {
    const CadFaceSummary& f = m.faces[m.patchFace[p]];
    if (!f.reversed) continue;
    ++reversed;
    ASSERT_EQ(faces[f.index].Orientation(), TopAbs_REVERSED);
    TopLoc_Location loc;
    const Handle(Geom_Surface)& s = BRep_Tool::Surface(faces[f.index], loc);
    const glm::dvec2 uv = m.surface->Trim(p)->faceFromPatch.Apply({0.4, 0.6});
    gp_Pnt pt;
    gp_Vec du, dv;
    s->D1(uv.x, uv.y, pt, du, dv);
    gp_Vec n = du.Crossed(dv);
    n.Transform(loc.Transformation());
    EXPECT_LT(glm::dot(m.surface->EvaluateOne(p, {0.4, 0.6}).N, G(n.XYZ())), 0.0);
  }
  EXPECT_GT(reversed, 0);
}

// The program's door: LoadModel opens CAD files by extension.
TEST(CadReader, LoadModelOpensStep) {
  std::string error;
  const LoadedModel m = LoadModel(CadTestPart("screw.step"), {}, &error);
  ASSERT_TRUE(m.surface) << error;
  EXPECT_NE(m.kind.find("STEP, 10 faces"), std::string::npos) << m.kind;
  EXPECT_NE(dynamic_cast<const TrimmedPatchSet*>(m.surface.get()), nullptr);
}

TEST(CadReader, UnreadableFileIsOneLineNamingIt) {
  const std::string path = std::string(PATCHLIGHT_TEST_OUTPUT_DIR) + "/garbage.step";
  std::filesystem::create_directories(PATCHLIGHT_TEST_OUTPUT_DIR);
  {
    std::FILE* f = std::fopen(path.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs("this is not ISO-10303-21\n", f);
    std::fclose(f);
  }
  std::string error;
  EXPECT_FALSE(ReadCadFile(path, {}, &error));
  EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  EXPECT_EQ(error.rfind(path + ": ", 0), 0u) << error;
}

}  // namespace
}  // namespace patchlight
