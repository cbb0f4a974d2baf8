// OpenCASCADE's tessellation of a shape, as its viewers show it: BRepMesh_IncrementalMesh at an
// absolute linear deflection (relative × the model's diagonal) and the angular deflection given,
// then per node the normal StdPrs_ToolTriangulatedShape::ComputeNormals would give (that code
// lives in the visualization toolkit, which pulls in X11 and image libraries, so its rule is
// repeated here): GeomLib::NormEstim on the face's surface at the node's (U,V), and where that
// fails (a singular point) the sum of the unit normals of the node's triangles. Normals are
// rounded to single precision, as Poly_Triangulation stores them, and the face's location is
// applied to nodes and normals. A REVERSED face gets its normals negated and its triangles
// turned (as StdPrs_ShadedShape draws them), so they face along the normals.
#include "surfaces/cad/cad_mesh_impl.h"

#include <BRepMesh_IncrementalMesh.hxx>
#include <BRepTools.hxx>
#include <BRep_Tool.hxx>
#include <GeomLib.hxx>
#include <Geom_Surface.hxx>
#include <Poly_Triangulation.hxx>
#include <Precision.hxx>
#include <TopExp_Explorer.hxx>
#include <TopLoc_Location.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Face.hxx>
#include <gp_Trsf.hxx>
#include <gp_Vec.hxx>

#include <chrono>
#include <cmath>
#include <utility>

namespace patchlight {
namespace {

glm::dvec3 ToGlm(const gp_XYZ& p) {
  return glm::dvec3(p.X(), p.Y(), p.Z());
}

// The node normals of one face's triangulation in the surface's own frame (before the face's
// location), by StdPrs_ToolTriangulatedShape::ComputeNormals' rule.
std::vector<gp_XYZ> NodeNormals(const TopoDS_Face& face, const Poly_Triangulation& tris,
                                int* fromSurface) {
  const TopoDS_Face zero = TopoDS::Face(face.Located(TopLoc_Location()));
  const Handle(Geom_Surface) surface = BRep_Tool::Surface(zero);
  const int n = tris.NbNodes();
  std::vector<gp_XYZ> normals(n);
  std::vector<bool> known(n, false);
  const double tol = Precision::Confusion();
  for (int i = 1; i <= n; ++i) {
    gp_Dir d;
    // NormEstim: 0 = from the first derivatives, 1 = from higher ones at a singular point,
    // above 1 = no normal.
    if (!surface.IsNull() && GeomLib::NormEstim(surface, tris.UVNode(i), tol, d) <= 1) {
      normals[i - 1] = d.XYZ();
      known[i - 1] = true;
      ++*fromSurface;
    }
  }
  // The fallback: the sum of the unit normals of the triangles around the node (0,0,1 if that
  // vanishes), what StdPrs does through Poly_Connect.
  std::vector<gp_XYZ> sum(n, gp_XYZ(0, 0, 0));
  for (int t = 1; t <= tris.NbTriangles(); ++t) {
    int a, b, c;
    tris.Triangle(t).Get(a, b, c);
    const gp_XYZ v1 = tris.Node(b).XYZ() - tris.Node(a).XYZ();
    const gp_XYZ v2 = tris.Node(c).XYZ() - tris.Node(b).XYZ();
    const gp_XYZ vv = v1 ^ v2;
    const double m = vv.Modulus();
    if (m < tol) continue;
    for (int k : {a, b, c}) sum[k - 1] += vv / m;
  }
  for (int i = 0; i < n; ++i) {
    if (known[i]) continue;
    const double m = sum[i].Modulus();
    normals[i] = m > tol ? sum[i] / m : gp_XYZ(0, 0, 1);
  }
  return normals;
}

// One face's triangulation in model space; false if the face has none (or no UV nodes).
bool FaceMesh(const TopoDS_Face& face, int index, CadFaceMesh& out) {
  TopLoc_Location loc;
  const Handle(Poly_Triangulation)& tris = BRep_Tool::Triangulation(face, loc);
  if (tris.IsNull() || !tris->HasUVNodes() || tris->NbTriangles() == 0) return false;
  out.face = index;
  const gp_Trsf trsf = loc.Transformation();
  const std::vector<gp_XYZ> normals = NodeNormals(face, *tris, &out.surfaceNormalNodes);
  const bool reversed = face.Orientation() == TopAbs_REVERSED;
  const int n = tris->NbNodes();
  out.positions.resize(n);
  out.normals.resize(n);
  out.uv.resize(n);
  for (int i = 1; i <= n; ++i) {
    out.positions[i - 1] = ToGlm(tris->Node(i).Transformed(trsf).XYZ());
    gp_Vec nv(normals[i - 1]);
    nv.Transform(trsf);  // the location's rotation (vectors take no translation)
    gp_XYZ nn = nv.XYZ();
    if (nn.Modulus() > 0.0) nn.Normalize();
    if (reversed) nn.Reverse();
    // Poly_Triangulation keeps normals as gp_Vec3f: the viewer shades with these floats.
    const glm::dvec3 f(float(nn.X()), float(nn.Y()), float(nn.Z()));
    out.normals[i - 1] = f / std::sqrt(f.x * f.x + f.y * f.y + f.z * f.z);
    const gp_Pnt2d uv = tris->UVNode(i);
    out.uv[i - 1] = glm::dvec2(uv.X(), uv.Y());
  }
  // A mirroring location turns the winding as a reversed face does; both together cancel.
  const bool turn = reversed != trsf.IsNegative();
  out.triangles.resize(tris->NbTriangles());
  for (int t = 1; t <= tris->NbTriangles(); ++t) {
    int a, b, c;
    tris->Triangle(t).Get(a, b, c);
    if (turn) std::swap(b, c);
    out.triangles[t - 1] = {std::uint32_t(a - 1), std::uint32_t(b - 1), std::uint32_t(c - 1)};
  }
  return true;
}

}  // namespace

bool MeshShape(const TopoDS_Shape& shape, double modelSize, const CadMeshOptions& options,
               std::vector<CadMeshData>* out, std::string* error) {
  for (double d : options.deflections) {
    if (!(d > 0.0 && std::isfinite(d))) {
      *error = "deflection " + std::to_string(d) + ": expected a positive fraction of the size";
      return false;
    }
  }
  if (!(options.angularDeflection > 0.0 && std::isfinite(options.angularDeflection))) {
    *error = "angular deflection " + std::to_string(options.angularDeflection) +
             ": expected a positive angle in radians";
    return false;
  }
  for (double d : options.deflections) {
    // A shape keeps its triangulation, and BRepMesh keeps a finer one than asked: start clean.
    BRepTools::Clean(shape);
    CadMeshData data;
    data.deflection = d;
    data.absoluteDeflection = d * modelSize;
    const auto start = std::chrono::steady_clock::now();
    BRepMesh_IncrementalMesh mesher(shape, data.absoluteDeflection, /*isRelative=*/false,
                                    options.angularDeflection, /*isInParallel=*/false);
    data.meshSeconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    int index = 0;
    for (TopExp_Explorer x(shape, TopAbs_FACE); x.More(); x.Next(), ++index) {
      CadFaceMesh face;
      if (FaceMesh(TopoDS::Face(x.Current()), index, face))
        data.faces.push_back(std::move(face));
      else
        ++data.facesWithoutMesh;
    }
    out->push_back(std::move(data));
  }
  BRepTools::Clean(shape);
  return true;
}

}  // namespace patchlight
