// patchlight_cad.so: reading STEP, IGES and BREP files through OpenCASCADE into patchlight's
// plain types (surfaces/cad_module.h). With surfaces/cad/cad_xde_impl.cpp (STEP and IGES through
// XDE: parts, names, colours, placements) it is the only code that includes OpenCASCADE; it
// links no patchlight archive and exports one symbol, patchlight_cad_module.
//
// Per face (CAD_NOTES §2): the FORWARD copy of the face gives the domain and the wires; the
// face's own orientation only flips the normal. The surface is converted without its location
// (the pcurves live in the untransformed surface's parameters), checked against OpenCASCADE's
// evaluation of the original, and only then moved by the location.
#include "surfaces/cad/cad_xde.h"
#include "surfaces/cad_module.h"

#include "surfaces/cad/cad_mesh_impl.h"
#include "surfaces/module_entry.h"

#include <BRepBndLib.hxx>
#include <BRepTools.hxx>
#include <BRepTools_WireExplorer.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <Bnd_Box.hxx>
#include <Geom2dConvert.hxx>
#include <Geom2d_BSplineCurve.hxx>
#include <Geom2d_TrimmedCurve.hxx>
#include <GeomAbs_SurfaceType.hxx>
#include <GeomAdaptor_Curve.hxx>
#include <GeomAdaptor_Surface.hxx>
#include <GeomConvert.hxx>
#include <GeomConvert_ApproxSurface.hxx>
#include <Geom_BSplineSurface.hxx>
#include <Geom_BezierSurface.hxx>
#include <Geom_Curve.hxx>
#include <Geom_RectangularTrimmedSurface.hxx>
#include <Geom_SurfaceOfLinearExtrusion.hxx>
#include <Geom_SurfaceOfRevolution.hxx>
#include <Geom_TrimmedCurve.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_PrinterOStream.hxx>
#include <Standard_Failure.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopLoc_Location.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Shape.hxx>
#include <TopoDS_Vertex.hxx>
#include <TopoDS_Wire.hxx>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <exception>
#include <filesystem>
#include <iostream>
#include <limits>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

namespace patchlight {
namespace {

// A converted piece must reproduce the original surface within this, relative to the model's
// diagonal, at every check point; the exact conversions agree to rounding (CAD_NOTES §2.8).
constexpr double kExactCheckTolerance = 1e-10;
// Face bounds within this (relative to the knot range) of a knot are snapped onto it, so round-off
// in the file does not leave spans a few ulps wide.
constexpr double kKnotSnapTolerance = 1e-9;

std::string Lowercase(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

std::string FailureText(const Standard_Failure& f) {
  const char* m = f.GetMessageString();
  std::string text = f.DynamicType()->Name();
  if (m && *m) text += std::string(": ") + m;
  return text;
}

const char* SurfaceTypeName(GeomAbs_SurfaceType t) {
  switch (t) {
    case GeomAbs_Plane:
      return "plane";
    case GeomAbs_Cylinder:
      return "cylinder";
    case GeomAbs_Cone:
      return "cone";
    case GeomAbs_Sphere:
      return "sphere";
    case GeomAbs_Torus:
      return "torus";
    case GeomAbs_BezierSurface:
      return "bezier";
    case GeomAbs_BSplineSurface:
      return "bspline";
    case GeomAbs_SurfaceOfRevolution:
      return "revolution";
    case GeomAbs_SurfaceOfExtrusion:
      return "extrusion";
    case GeomAbs_OffsetSurface:
      return "offset";
    case GeomAbs_OtherSurface:
      break;
  }
  return "other";
}

// The basis curve of a swept surface, without trimming, to tell circles and ellipses apart.
GeomAbs_CurveType BasisCurveType(Handle(Geom_Curve) c) {
  while (auto t = Handle(Geom_TrimmedCurve)::DownCast(c)) c = t->BasisCurve();
  return GeomAdaptor_Curve(c).GetType();
}

bool IsConic(GeomAbs_CurveType t) {
  return t == GeomAbs_Circle || t == GeomAbs_Ellipse;
}

// Which axes of the converted surface run in angle-like rational quadratic spans (HalfAngle),
// predicted from the surface type; ConvertExact verifies the prediction, and tries the others.
void PredictKinds(const Handle(Geom_Surface) & s, GeomAbs_SurfaceType type, AxisMap::Kind& u,
                  AxisMap::Kind& v) {
  using K = AxisMap::Kind;
  u = v = K::Affine;
  switch (type) {
    case GeomAbs_Cylinder:
    case GeomAbs_Cone:
      u = K::HalfAngle;
      break;
    case GeomAbs_Sphere:
    case GeomAbs_Torus:
      u = v = K::HalfAngle;
      break;
    case GeomAbs_SurfaceOfRevolution:
      u = K::HalfAngle;
      if (auto r = Handle(Geom_SurfaceOfRevolution)::DownCast(s))
        if (IsConic(BasisCurveType(r->BasisCurve()))) v = K::HalfAngle;
      break;
    case GeomAbs_SurfaceOfExtrusion:
      if (auto e = Handle(Geom_SurfaceOfLinearExtrusion)::DownCast(s))
        if (IsConic(BasisCurveType(e->BasisCurve()))) u = K::HalfAngle;
      break;
    default:
      break;
  }
}

// The non-empty spans of a flat knot vector over [degree, n], as (knot0, knot1).
std::vector<std::pair<double, double>> Spans(const std::vector<double>& knots, int degree, int n) {
  std::vector<std::pair<double, double>> spans;
  for (int k = degree; k < n; ++k)
    if (knots[k + 1] > knots[k]) spans.emplace_back(knots[k], knots[k + 1]);
  return spans;
}

std::vector<CadSpanMap> SpanMaps(const std::vector<double>& knots, int degree, int n,
                                 AxisMap::Kind kind, double offset) {
  std::vector<CadSpanMap> maps;
  for (auto [k0, k1] : Spans(knots, degree, n)) {
    AxisMap m{.kind = kind, .from = k0 + offset, .to = k1 + offset};
    // A half-angle span is at most a half turn (OpenCASCADE uses ≤ 150°); wider cannot be one.
    if (kind == AxisMap::Kind::HalfAngle && k1 - k0 >= M_PI) m.kind = AxisMap::Kind::Affine;
    maps.push_back({k0, k1, m});
  }
  return maps;
}

// Patchlight's B-spline from OpenCASCADE's (non-periodic) one, moved by `trsf`.
BSplineSurface ToPatchlight(const Handle(Geom_BSplineSurface) & b, const gp_Trsf& trsf) {
  BSplineSurface s;
  s.degreeU = b->UDegree();
  s.degreeV = b->VDegree();
  s.numU = b->NbUPoles();
  s.numV = b->NbVPoles();
  const TColStd_Array1OfReal& ku = b->UKnotSequence();
  const TColStd_Array1OfReal& kv = b->VKnotSequence();
  for (int k = ku.Lower(); k <= ku.Upper(); ++k) s.knotsU.push_back(ku(k));
  for (int k = kv.Lower(); k <= kv.Upper(); ++k) s.knotsV.push_back(kv(k));
  const bool rational = b->IsURational() || b->IsVRational();
  for (int i = 1; i <= s.numV; ++i) {
    for (int j = 1; j <= s.numU; ++j) {
      const gp_Pnt p = b->Pole(j, i).Transformed(trsf);
      s.points.emplace_back(p.X(), p.Y(), p.Z());
      if (rational) s.weights.push_back(b->Weight(j, i));
    }
  }
  return s;
}

// Largest distance between the original surface at native (U,V) = map(s,t) and the converted one
// at the span parameters, over a 3×3 grid in every span pair (at most 16×16 pairs).
double MapError(const Handle(Geom_Surface) & original, const Handle(Geom_BSplineSurface) & b,
                const std::vector<CadSpanMap>& us, const std::vector<CadSpanMap>& vs) {
  double worst = 0.0;
  const size_t stepU = std::max<size_t>(1, us.size() / 16),
               stepV = std::max<size_t>(1, vs.size() / 16);
  for (size_t i = 0; i < us.size(); i += stepU) {
    for (size_t j = 0; j < vs.size(); j += stepV) {
      for (double s : {0.21, 0.5, 0.83}) {
        for (double t : {0.17, 0.5, 0.77}) {
          const gp_Pnt a = original->Value(us[i].map.Apply(s), vs[j].map.Apply(t));
          const gp_Pnt c = b->Value(us[i].knot0 + s * (us[i].knot1 - us[i].knot0),
                                    vs[j].knot0 + t * (vs[j].knot1 - vs[j].knot0));
          worst = std::max(worst, a.Distance(c));
        }
      }
    }
  }
  return worst;
}

struct FaceContext {
  Handle(Geom_Surface) basis;  // untrimmed, untransformed
  GeomAbs_SurfaceType type = GeomAbs_OtherSurface;
  gp_Trsf trsf;
  double modelSize = 1.0;
};

// The [a,b] ranges a face is converted in along one axis: one, or several period-long ones
// where a periodic range spans more than a period (each converted alone, since OpenCASCADE
// reduces a longer range modulo the period).
std::vector<std::pair<double, double>> PeriodPieces(double a, double b, bool periodic,
                                                    double period) {
  if (!periodic || b - a <= period * (1.0 + 1e-12)) return {{a, b}};
  const int n = static_cast<int>(std::ceil((b - a) / period - 1e-9));
  std::vector<std::pair<double, double>> pieces;
  for (int k = 0; k < n; ++k)
    pieces.emplace_back(a + (b - a) * k / n, k + 1 == n ? b : a + (b - a) * (k + 1) / n);
  return pieces;
}

// Snaps a and b onto knots of `knots` within the relative snap tolerance.
void SnapToKnots(const TColStd_Array1OfReal& knots, double& a, double& b) {
  const double range = knots(knots.Upper()) - knots(knots.Lower());
  const double tol = kKnotSnapTolerance * std::max(range, 1e-300);
  for (int k = knots.Lower(); k <= knots.Upper(); ++k) {
    if (std::abs(a - knots(k)) <= tol) a = knots(k);
    if (std::abs(b - knots(k)) <= tol) b = knots(k);
  }
}

// Converts one [u0,u1]×[v0,v1] piece exactly; false (with `why`) if it has no exact form here.
bool ConvertExact(const FaceContext& f, double u0, double u1, double v0, double v1,
                  CadSurfacePiece& piece, std::string& why) {
  Handle(Geom_BSplineSurface) b;
  if (f.type == GeomAbs_BSplineSurface || f.type == GeomAbs_BezierSurface) {
    b = f.type == GeomAbs_BSplineSurface ? Handle(Geom_BSplineSurface)::DownCast(f.basis->Copy())
                                         : GeomConvert::SurfaceToBSplineSurface(f.basis);
    if (b->IsUPeriodic()) b->SetUNotPeriodic();
    if (b->IsVPeriodic()) b->SetVNotPeriodic();
    SnapToKnots(b->UKnots(), u0, u1);
    SnapToKnots(b->VKnots(), v0, v1);
    double bu0, bu1, bv0, bv1;
    b->Bounds(bu0, bu1, bv0, bv1);
    if (u0 > bu0 || u1 < bu1 || v0 > bv0 || v1 < bv1) b->Segment(u0, u1, v0, v1);
  } else {
    b = GeomConvert::SurfaceToBSplineSurface(
        new Geom_RectangularTrimmedSurface(f.basis, u0, u1, v0, v1));
  }
  if (b.IsNull()) {
    why = "conversion returned nothing";
    return false;
  }
  if (b->IsUPeriodic()) b->SetUNotPeriodic();
  if (b->IsVPeriodic()) b->SetVNotPeriodic();
  if (b->UDegree() > kMaxBezierDegree || b->VDegree() > kMaxBezierDegree) {
    why = "degree " + std::to_string(b->UDegree()) + "x" + std::to_string(b->VDegree()) +
          " above " + std::to_string(kMaxBezierDegree);
    return false;
  }
  BSplineSurface s = ToPatchlight(b, gp_Trsf());
  // The knots may sit a whole number of periods from the face's range (OpenCASCADE
  // normalizes periodic ranges); the offset puts the maps back into the face's (U,V).
  const double offU = u0 - s.UMin(), offV = v0 - s.VMin();

  AxisMap::Kind ku, kv;
  PredictKinds(f.basis, f.type, ku, kv);
  using K = AxisMap::Kind;
  const K other[2] = {K::HalfAngle, K::Affine};
  const std::pair<K, K> tries[4] = {
      {ku, kv},
      {ku, kv == K::Affine ? other[0] : other[1]},
      {ku == K::Affine ? other[0] : other[1], kv},
      {ku == K::Affine ? other[0] : other[1], kv == K::Affine ? other[0] : other[1]}};
  double best = std::numeric_limits<double>::infinity();
  for (auto [tu, tv] : tries) {
    std::vector<CadSpanMap> us = SpanMaps(s.knotsU, s.degreeU, s.numU, tu, offU);
    std::vector<CadSpanMap> vs = SpanMaps(s.knotsV, s.degreeV, s.numV, tv, offV);
    const double err = MapError(f.basis, b, us, vs);
    best = std::min(best, err);
    if (err <= kExactCheckTolerance * f.modelSize) {
      piece.surface = ToPatchlight(b, f.trsf);
      piece.uSpans = std::move(us);
      piece.vSpans = std::move(vs);
      return true;
    }
  }
  std::ostringstream m;
  m << "no exact parameter map: converted surface off by " << best;
  why = m.str();
  return false;
}

// Approximates one piece by GeomConvert_ApproxSurface, which keeps the parameterization (affine
// maps); false if it does not reach the tolerance.
bool ConvertApproximate(const FaceContext& f, double u0, double u1, double v0, double v1,
                        double tolerance, CadSurfacePiece& piece, double& error, std::string& why) {
  Handle(Geom_Surface) trimmed = new Geom_RectangularTrimmedSurface(f.basis, u0, u1, v0, v1);
  GeomConvert_ApproxSurface approx(trimmed, tolerance, GeomAbs_C1, GeomAbs_C1, 9, 9, 64, 1);
  if (!approx.HasResult() || approx.MaxError() > tolerance) {
    std::ostringstream m;
    m << "approximation failed (error " << (approx.HasResult() ? approx.MaxError() : -1.0)
      << ", tolerance " << tolerance << ")";
    why = m.str();
    return false;
  }
  Handle(Geom_BSplineSurface) b = approx.Surface();
  error = approx.MaxError();
  piece.surface = ToPatchlight(b, f.trsf);
  const double offU = u0 - piece.surface.UMin(), offV = v0 - piece.surface.VMin();
  BSplineSurface& s = piece.surface;
  piece.uSpans = SpanMaps(s.knotsU, s.degreeU, s.numU, AxisMap::Kind::Affine, offU);
  piece.vSpans = SpanMaps(s.knotsV, s.degreeV, s.numV, AxisMap::Kind::Affine, offV);
  // The approximation's knots cover [u0,u1] but need not equal its parameter: map by ratio.
  const double su = (u1 - u0) / (s.UMax() - s.UMin()), sv = (v1 - v0) / (s.VMax() - s.VMin());
  for (CadSpanMap& m : piece.uSpans) {
    m.map.from = u0 + (m.knot0 - s.UMin()) * su;
    m.map.to = u0 + (m.knot1 - s.UMin()) * su;
  }
  for (CadSpanMap& m : piece.vSpans) {
    m.map.from = v0 + (m.knot0 - s.VMin()) * sv;
    m.map.to = v0 + (m.knot1 - s.VMin()) * sv;
  }
  return true;
}

// The (U,V) radius of a 3-D tolerance ball at `uv` of `surface`: tolerance / σ_min, σ_min the
// smaller singular value of the Jacobian [dS/dU dS/dV] (the square root of the smaller
// eigenvalue of its Gram matrix), since a (U,V) step of length d moves the point by at least
// σ_min·d. Where σ_min vanishes (a pole) the radius is unbounded: 0, unknown, is returned and
// the loader's relative joint tolerance applies.
double UvRadius(const Handle(Geom_Surface) & surface, const gp_Pnt2d& uv, double tolerance) {
  gp_Pnt p;
  gp_Vec du, dv;
  surface->D1(uv.X(), uv.Y(), p, du, dv);
  const double a = du.SquareMagnitude(), b = du.Dot(dv), c = dv.SquareMagnitude();
  // Smaller eigenvalue of [[a, b], [b, c]], written to avoid cancellation:
  // λ_min = det / λ_max, λ_max = (a + c)/2 + sqrt(((a − c)/2)² + b²).
  const double lmax = 0.5 * (a + c) + std::hypot(0.5 * (a - c), b);
  const double lmin = lmax > 0 ? (a * c - b * b) / lmax : 0.0;
  if (!(lmin > 1e-24 * lmax) || !std::isfinite(lmin)) return 0.0;
  return tolerance / std::sqrt(lmin);
}

// One edge's pcurve on the FORWARD face as a trim B-spline walked in the wire's direction.
bool ConvertEdge(const TopoDS_Edge& e, const TopoDS_Face& face, CadTrimEdge& out,
                 std::string& why) {
  double first = 0.0, last = 0.0;
  Handle(Geom2d_Curve) c = BRep_Tool::CurveOnSurface(e, face, first, last);
  if (c.IsNull()) {
    why = "an edge has no curve on the face";
    return false;
  }
  Handle(Geom2d_BSplineCurve) b =
      Geom2dConvert::CurveToBSplineCurve(new Geom2d_TrimmedCurve(c, first, last));
  if (b.IsNull()) {
    why = "an edge's curve on the face cannot be converted";
    return false;
  }
  if (b->IsPeriodic()) b->SetNotPeriodic();
  if (b->Degree() > kMaxTrimDegree) {
    why = "an edge's curve on the face has degree " + std::to_string(b->Degree());
    return false;
  }
  TrimBSpline& t = out.curve;
  t.degree = b->Degree();
  const TColStd_Array1OfReal& k = b->KnotSequence();
  for (int i = k.Lower(); i <= k.Upper(); ++i) t.knots.push_back(k(i));
  for (int i = 1; i <= b->NbPoles(); ++i) {
    const gp_Pnt2d p = b->Pole(i);
    t.points.emplace_back(p.X(), p.Y());
    if (b->IsRational()) t.weights.push_back(b->Weight(i));
  }
  out.t0 = b->FirstParameter();
  out.t1 = b->LastParameter();
  // Material lies left of the edge in its own direction: a REVERSED edge is walked backwards.
  if (e.Orientation() == TopAbs_REVERSED) std::swap(out.t0, out.t1);
  out.seam = BRep_Tool::IsClosed(e, face);
  out.degenerated = BRep_Tool::Degenerated(e);
  // The vertex the walk ends at (LastVertex with the edge's orientation), and its tolerance in
  // (U,V) at the pcurve's end; the face's location moves the surface rigidly or scales it.
  const TopoDS_Vertex end = TopExp::LastVertex(e, true);
  if (!end.IsNull()) {
    TopLoc_Location loc;
    const Handle(Geom_Surface)& surface = BRep_Tool::Surface(face, loc);
    const double scale = std::abs(loc.Transformation().ScaleFactor());
    const gp_Pnt2d at = c->Value(e.Orientation() == TopAbs_REVERSED ? first : last);
    if (!surface.IsNull() && scale > 0)
      out.endTolerance = 2.0 * UvRadius(surface, at, BRep_Tool::Tolerance(end) / scale);
  }
  return true;
}

bool ConvertLoops(const TopoDS_Face& face, std::vector<CadTrimLoop>& loops, std::string& why) {
  const TopoDS_Wire outer = BRepTools::OuterWire(face);
  for (TopExp_Explorer w(face, TopAbs_WIRE); w.More(); w.Next()) {
    const TopoDS_Wire wire = TopoDS::Wire(w.Current());
    CadTrimLoop loop;
    loop.outer = wire.IsSame(outer);
    for (BRepTools_WireExplorer x(wire, face); x.More(); x.Next()) {
      CadTrimEdge edge;
      if (!ConvertEdge(x.Current(), face, edge, why)) return false;
      loop.edges.push_back(std::move(edge));
    }
    if (loop.edges.empty()) {
      why = "a wire without edges";
      return false;
    }
    loops.push_back(std::move(loop));
  }
  return true;
}

void ConvertFace(const TopoDS_Face& original, int index, double modelSize,
                 const CadReadOptions& options, CadModelData& out) {
  CadFace face;
  face.index = index;
  face.reversed = original.Orientation() == TopAbs_REVERSED;
  const TopoDS_Face fwd = TopoDS::Face(original.Oriented(TopAbs_FORWARD));
  FaceContext f;
  f.modelSize = modelSize;
  TopLoc_Location loc;
  f.basis = BRep_Tool::Surface(fwd, loc);
  auto fail = [&](const std::string& why) {
    out.failures.push_back({index, face.surfaceType, why});
  };
  if (f.basis.IsNull()) {
    face.surfaceType = "none";
    return fail("the face has no surface");
  }
  while (auto t = Handle(Geom_RectangularTrimmedSurface)::DownCast(f.basis))
    f.basis = t->BasisSurface();
  f.type = GeomAdaptor_Surface(f.basis).GetType();
  f.trsf = loc.Transformation();
  face.surfaceType = SurfaceTypeName(f.type);

  double u0, u1, v0, v1;
  BRepTools::UVBounds(fwd, u0, u1, v0, v1);
  // UVBounds may overshoot a non-periodic surface's own bounds by round-off (sphere poles).
  double bu0, bu1, bv0, bv1;
  f.basis->Bounds(bu0, bu1, bv0, bv1);
  if (!f.basis->IsUPeriodic()) u0 = std::max(u0, bu0), u1 = std::min(u1, bu1);
  if (!f.basis->IsVPeriodic()) v0 = std::max(v0, bv0), v1 = std::min(v1, bv1);
  if (!(u0 < u1 && v0 < v1) || !std::isfinite(u1 - u0) || !std::isfinite(v1 - v0)) {
    std::ostringstream m;
    m << "empty or unbounded domain [" << u0 << ", " << u1 << "] x [" << v0 << ", " << v1 << "]";
    return fail(m.str());
  }
  face.domain = ParamBox{.min = {u0, v0}, .max = {u1, v1}};

  std::string why;
  if (!ConvertLoops(fwd, face.loops, why)) return fail(why);

  const bool exactKind = f.type != GeomAbs_OffsetSurface && f.type != GeomAbs_OtherSurface;
  const auto piecesU = PeriodPieces(u0, u1, f.basis->IsUPeriodic(),
                                    f.basis->IsUPeriodic() ? f.basis->UPeriod() : 0.0);
  const auto piecesV = PeriodPieces(v0, v1, f.basis->IsVPeriodic(),
                                    f.basis->IsVPeriodic() ? f.basis->VPeriod() : 0.0);
  for (auto [a, b] : piecesU) {
    for (auto [c, d] : piecesV) {
      CadSurfacePiece piece;
      bool ok = false;
      if (exactKind) {
        try {
          ok = ConvertExact(f, a, b, c, d, piece, why);
        } catch (const Standard_Failure& e) {
          why = "exact conversion failed: " + FailureText(e);
        }
      } else {
        why = "no exact rational form";
      }
      if (!ok) {
        // Approximated within the stated tolerance, and counted; never silently.
        double err = 0.0;
        std::string approxWhy;
        try {
          ok = ConvertApproximate(f, a, b, c, d, options.approximationTolerance * modelSize, piece,
                                  err, approxWhy);
        } catch (const Standard_Failure& e) {
          approxWhy = "approximation failed: " + FailureText(e);
        }
        if (!ok) return fail(why + "; " + approxWhy);
        face.approximated = true;
        face.approximationError = std::max(face.approximationError, err);
      }
      face.pieces.push_back(std::move(piece));
    }
  }
  out.faces.push_back(std::move(face));
}

// OpenCASCADE's readers print their reports on stdout; patchlight's stdout is its own output.
void SilenceMessenger() {
  static std::once_flag once;
  std::call_once(once, [] {
    Message::DefaultMessenger()->RemovePrinters(STANDARD_TYPE(Message_PrinterOStream));
  });
}

// A BREP file: one shape, no names, colours or units (one unnamed part).
bool ReadBrep(const std::string& path, TopoDS_Shape& shape, std::string& error) {
  BRep_Builder builder;
  // BRepTools::Read reports on std::cout, which is patchlight's output: the report is
  // captured (the read runs under the module's lock, before any rendering thread) and its
  // first line names what went wrong.
  std::ostringstream report;
  std::streambuf* saved = std::cout.rdbuf(report.rdbuf());
  bool ok = false;
  try {
    ok = BRepTools::Read(shape, path.c_str(), builder);
  } catch (...) {
    std::cout.rdbuf(saved);
    throw;
  }
  std::cout.rdbuf(saved);
  if (!ok || shape.IsNull()) {
    std::string first = report.str().substr(0, report.str().find('\n'));
    error = "not a readable BREP file" + (first.empty() ? "" : " (" + first + ")");
    return false;
  }
  return true;
}

// The file's faces in model order, each with its part; STEP and IGES through XDE.
bool ReadModel(const std::string& path, const std::string& ext, std::vector<cad::ModelFace>& faces,
               TopoDS_Shape& shape, CadModelData& out, std::string& error) {
  if (ext == ".step" || ext == ".stp" || ext == ".iges" || ext == ".igs")
    return cad::ReadXdeFile(path, ext == ".step" || ext == ".stp", out, faces, shape, error);
  if (ext != ".brep") {
    error = "unknown CAD format '" + ext + "'";
    return false;
  }
  out.format = "BREP";
  if (!ReadBrep(path, shape, error)) return false;
  CadPart part;
  for (TopExp_Explorer x(shape, TopAbs_FACE); x.More(); x.Next(), ++part.numFaces)
    faces.push_back({.face = TopoDS::Face(x.Current()), .part = 0, .color = std::nullopt});
  out.parts.push_back(std::move(part));
  return true;
}

// The shape's bounding box into *bounds and its diagonal (the model's size; never 0).
double ShapeSize(const TopoDS_Shape& shape, Bounds3* bounds) {
  Bnd_Box box;
  BRepBndLib::Add(shape, box);
  if (!box.IsVoid()) {
    double x0, y0, z0, x1, y1, z1;
    box.Get(x0, y0, z0, x1, y1, z1);
    bounds->Extend(glm::dvec3(x0, y0, z0));
    bounds->Extend(glm::dvec3(x1, y1, z1));
  }
  const glm::dvec3 d = bounds->Diagonal();
  return std::max(std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z), 1e-300);
}

class CadModuleImpl final : public CadModule {
 public:
  bool Read(const std::string& path, const CadReadOptions& options, CadModelData* out,
            std::string* error) const override {
    // OpenCASCADE's translators share static state (Interface_Static, the session).
    std::lock_guard<std::mutex> lock(mutex_);
    SilenceMessenger();
    *out = CadModelData{};
    out->units = "mm";
    std::string why;
    try {
      const std::string ext = Lowercase(std::filesystem::path(path).extension().string());
      TopoDS_Shape shape;
      std::vector<cad::ModelFace> faces;
      if (!ReadModel(path, ext, faces, shape, *out, why)) {
        if (error) *error = path + ": " + why;
        return false;
      }
      const double size = ShapeSize(shape, &out->bounds);
      int index = 0;
      for (const cad::ModelFace& f : faces) {
        const size_t before = out->faces.size();
        try {
          ConvertFace(f.face, index, size, options, *out);
        } catch (const Standard_Failure& e) {
          out->failures.push_back({index, "", FailureText(e)});
        }
        if (out->faces.size() > before) {
          out->faces.back().part = f.part;
          out->faces.back().color = f.color;
        }
        ++index;
      }
      out->numFaces = index;
      if (index == 0) {
        if (error) *error = path + ": the " + out->format + " file holds no faces";
        return false;
      }
      return true;
    } catch (const Standard_Failure& e) {
      why = FailureText(e);
    } catch (const std::exception& e) {
      why = e.what();
    }
    if (error) *error = path + ": OpenCASCADE failed: " + why;
    return false;
  }

  bool Mesh(const std::string& path, const CadMeshOptions& options, std::vector<CadMeshData>* out,
            std::string* error) const override {
    std::lock_guard<std::mutex> lock(mutex_);
    SilenceMessenger();
    out->clear();
    std::string why;
    try {
      const std::string ext = Lowercase(std::filesystem::path(path).extension().string());
      // The same reading as Read's: the compound of the placed parts, whose faces come in the
      // order of Read's faces.
      TopoDS_Shape shape;
      CadModelData data;
      std::vector<cad::ModelFace> faces;
      if (!ReadModel(path, ext, faces, shape, data, why)) {
        if (error) *error = path + ": " + why;
        return false;
      }
      // The size Read computes, before any triangulation could change the box.
      const double size = ShapeSize(shape, &data.bounds);
      if (MeshShape(shape, size, options, out, &why)) return true;
      out->clear();
      if (error) *error = path + ": " + why;
      return false;
    } catch (const Standard_Failure& e) {
      why = FailureText(e);
    } catch (const std::exception& e) {
      why = e.what();
    }
    out->clear();
    if (error) *error = path + ": OpenCASCADE's mesher failed: " + why;
    return false;
  }

 private:
  mutable std::mutex mutex_;
};

}  // namespace
}  // namespace patchlight

// The module's one entry point (surfaces/cad_module.h).
PATCHLIGHT_MODULE_ENTRY(patchlight_cad_module, patchlight::kCadModuleEntry, patchlight::CadModule,
                        patchlight::CadModuleImpl, patchlight::kCadModuleVersion)
