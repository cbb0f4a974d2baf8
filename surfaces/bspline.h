// patchlight — surfaces: tensor-product B-spline and NURBS surfaces, evaluated by de Boor's
// algorithm and converted exactly into rational Bézier patches.
//
// Principles:
//  - Degree degreeU × degreeV (1..kMaxBezierDegree each). numU × numV control points, stored
//    row-major with u fastest (index i·numU + j: i = row, the v direction; j = column, the u
//    direction), the same convention as BezierPatch and the OBJ `surf` statement.
//  - Knot vectors are non-decreasing, of length numU + degreeU + 1 (resp. v), no value repeated
//    more than degree + 1 times. They need not be clamped: the surface's parameter domain is
//    [t_p, t_n] (p the degree, n the number of control points), which is where the basis
//    functions sum to one.
//  - Weights are empty (polynomial) or one per point, all > 0 (rational, NURBS). Points are
//    Cartesian, not premultiplied; every exact operation runs on homogeneous (w·P, w).
//  - Conversion to Bézier is exact: knot insertion (Boehm) raises every knot value inside the
//    chosen parameter range, and its two ends, to multiplicity ≥ degree; then each non-empty knot
//    span is one Bézier patch whose control points are p+1 consecutive refined points. Patch k
//    covers span [u0,u1]×[v0,v1] reparameterized to [0,1]², so derivatives differ by the span
//    lengths: dP/du_bezier = (u1 − u0)·dP/du_knot.
//  - Pure functions; nothing here keeps state.
#pragma once

#include "surfaces/bezier_patch.h"

#include <glm/vec3.hpp>

#include <string>
#include <vector>

namespace patchlight {

/// A B-spline (or, with weights, NURBS) surface.
struct BSplineSurface {
  int degreeU = 3;                 ///< degree in u, 1..kMaxBezierDegree
  int degreeV = 3;                 ///< degree in v, 1..kMaxBezierDegree
  int numU = 0;                    ///< control points per row (u direction)
  int numV = 0;                    ///< rows (v direction)
  std::vector<double> knotsU;      ///< numU + degreeU + 1 values
  std::vector<double> knotsV;      ///< numV + degreeV + 1 values
  std::vector<glm::dvec3> points;  ///< numU·numV, u fastest
  std::vector<double> weights;     ///< empty, or numU·numV values > 0

  bool IsRational() const { return !weights.empty(); }
  const glm::dvec3& Point(int i, int j) const { return points[i * numU + j]; }
  double Weight(int i, int j) const { return weights.empty() ? 1.0 : weights[i * numU + j]; }
  /// The parameter domain [t_p, t_n] in u (resp. v).
  double UMin() const { return knotsU[degreeU]; }
  double UMax() const { return knotsU[numU]; }
  double VMin() const { return knotsV[degreeV]; }
  double VMax() const { return knotsV[numV]; }
};

/// Empty if `s` satisfies the rules above; otherwise one phrase saying what is wrong, e.g.
/// "u knot vector has 7 values, expected 8 (4 points + degree 3 + 1)".
std::string CheckBSplineSurface(const BSplineSurface& s);

/// Position and first derivatives with respect to the knot parameters (u,v).
struct BSplinePoint {
  glm::dvec3 P{0.0};
  glm::dvec3 dPdu{0.0};
  glm::dvec3 dPdv{0.0};
};

/// Evaluates a valid surface at (u,v) (clamped into its domain) by de Boor's algorithm in
/// homogeneous coordinates: first along u in each of the degreeV+1 rows that matter, then along
/// v. Derivatives come from the second-to-last de Boor column (C'(t) = p·(Q1 − Q0)/(t_{k+1} −
/// t_k)) and the quotient rule. An oracle independent of the Bézier conversion.
BSplinePoint EvaluateBSpline(const BSplineSurface& s, double u, double v);

/// The knot-space rectangle one converted patch covers.
struct ParameterRect {
  double u0 = 0.0;
  double u1 = 1.0;
  double v0 = 0.0;
  double v1 = 1.0;
};

/// Bézier patches and the span each one covers, v spans outer, u spans inner.
struct BezierConversion {
  std::vector<BezierPatch> patches;
  std::vector<ParameterRect> spans;
};

/// Converts a valid surface exactly into Bézier patches over the part of its domain in
/// [uMin,uMax]×[vMin,vMax] (which must lie inside the domain, uMin < uMax, vMin < vMax).
/// Patches are rational exactly when the surface is. Knots already at multiplicity ≥ degree are
/// not touched, so a polynomial surface that is Bézier already gives back its own control
/// points bit for bit (a rational one to within the rounding of (w·P)/w).
BezierConversion BSplineToBezier(const BSplineSurface& s, double uMin, double uMax, double vMin,
                                 double vMax);
/// The same over the whole domain.
BezierConversion BSplineToBezier(const BSplineSurface& s);

}  // namespace patchlight
