// B-spline / NURBS surfaces: de Boor evaluation, and exact conversion to Bézier patches by
// Boehm knot insertion. Everything runs on homogeneous points h = (w·P, w), where both
// algorithms are linear, so they are exact for rational surfaces too.
#include "surfaces/bspline.h"

#include <glm/vec4.hpp>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <utility>

namespace patchlight {
namespace {

// The knot span of t: the largest k in [p, n−1] with T_k ≤ t and T_k < T_{k+1}. At the domain's
// right end t = T_n it is the last non-empty span, so evaluation there is the limit from the
// left. Requires T_p ≤ t ≤ T_n and T_p < T_n.
int FindSpan(const std::vector<double>& T, int p, int n, double t) {
  int k = static_cast<int>(std::upper_bound(T.begin(), T.end(), t) - T.begin()) - 1;
  k = std::clamp(k, p, n - 1);
  while (k > p && !(T[k] < T[k + 1])) --k;
  return k;
}

// de Boor's algorithm on the p+1 control points of span k (local[j] = c_{k−p+j}), in place on
// a copy:
// d_j ← (1 − α)·d_{j−1} + α·d_j with α = (t − T_i)/(T_{i+p+1−r} − T_i), i = j + k − p.
// Returns C(t); *derivative receives C'(t) = p·(d_p − d_{p−1})/(T_{k+1} − T_k), taken from the
// column before the last (the derivative curve's de Boor result).
glm::dvec4 DeBoor(const std::vector<double>& T, int p, int k, const glm::dvec4* local, double t,
                  glm::dvec4* derivative) {
  glm::dvec4 d[kMaxBezierDegree + 1];
  for (int j = 0; j <= p; ++j) d[j] = local[j];
  for (int r = 1; r <= p; ++r) {
    if (r == p && derivative)
      *derivative = static_cast<double>(p) * (d[p] - d[p - 1]) / (T[k + 1] - T[k]);
    for (int j = p; j >= r; --j) {
      const int i = j + k - p;
      const double alpha = (t - T[i]) / (T[i + p + 1 - r] - T[i]);
      d[j] = (1.0 - alpha) * d[j - 1] + alpha * d[j];
    }
  }
  return d[p];
}

std::vector<glm::dvec4> Homogeneous(const BSplineSurface& s) {
  std::vector<glm::dvec4> h(s.points.size());
  for (size_t k = 0; k < h.size(); ++k) {
    const double w = s.weights.empty() ? 1.0 : s.weights[k];
    h[k] = glm::dvec4(w * s.points[k], w);
  }
  return h;
}

// Boehm's knot insertion of t into every row of a rows×cols net (one curve of degree p per
// row, knot vector T): with T_k ≤ t < T_{k+1},
//   Q_j = P_j                              for j ≤ k − p,
//   Q_j = (1 − α_j)·P_{j−1} + α_j·P_j       for k − p + 1 ≤ j ≤ k, α_j = (t − T_j)/(T_{j+p} − T_j),
//   Q_j = P_{j−1}                          for j ≥ k + 1.
void InsertKnotInRows(std::vector<double>& T, int p, std::vector<glm::dvec4>& net, int rows,
                      int& cols, double t) {
  int k = static_cast<int>(std::upper_bound(T.begin(), T.end(), t) - T.begin()) - 1;
  // At the right end of the domain (t = T_n of an unclamped vector) that span is past the last
  // control point (the formula would read P_n); use the span that ends at t instead,
  // T_k < t ≤ T_{k+1}, for which Boehm's formula holds as well.
  if (k >= cols) k = static_cast<int>(std::lower_bound(T.begin(), T.end(), t) - T.begin()) - 1;
  assert(k >= p && k < cols);
  std::vector<glm::dvec4> out(static_cast<size_t>(rows) * (cols + 1));
  for (int i = 0; i < rows; ++i) {
    const glm::dvec4* P = &net[static_cast<size_t>(i) * cols];
    glm::dvec4* Q = &out[static_cast<size_t>(i) * (cols + 1)];
    for (int j = 0; j <= cols; ++j) {
      if (j <= k - p) {
        Q[j] = P[j];
      } else if (j <= k) {
        const double alpha = (t - T[j]) / (T[j + p] - T[j]);
        Q[j] = (1.0 - alpha) * P[j - 1] + alpha * P[j];
      } else {
        Q[j] = P[j - 1];
      }
    }
  }
  T.insert(T.begin() + k + 1, t);
  net = std::move(out);
  ++cols;
}

std::vector<glm::dvec4> Transpose(const std::vector<glm::dvec4>& net, int rows, int cols) {
  std::vector<glm::dvec4> out(net.size());
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) out[static_cast<size_t>(j) * rows + i] = net[i * cols + j];
  return out;
}

// Raises t to multiplicity ≥ p in the rows' knot vector.
void RaiseMultiplicity(std::vector<double>& T, int p, std::vector<glm::dvec4>& net, int rows,
                       int& cols, double t) {
  while (std::count(T.begin(), T.end(), t) < p) InsertKnotInRows(T, p, net, rows, cols, t);
}

// The values to raise to multiplicity p: the range ends and every knot strictly inside.
std::vector<double> BreakValues(const std::vector<double>& T, double lo, double hi) {
  std::vector<double> values{lo, hi};
  for (double t : T)
    if (t > lo && t < hi) values.push_back(t);
  std::sort(values.begin(), values.end());
  values.erase(std::unique(values.begin(), values.end()), values.end());
  return values;
}

// For each span [a,b] between consecutive break values, the index k of its first control
// point plus p: the last knot equal to a (after refinement a and b have multiplicity ≥ p, so
// the p+1 points k−p..k are the span's Bézier points).
std::vector<std::pair<int, ParameterRect>> Spans(const std::vector<double>& T,
                                                 const std::vector<double>& values) {
  std::vector<std::pair<int, ParameterRect>> spans;
  for (size_t s = 0; s + 1 < values.size(); ++s) {
    const int k = static_cast<int>(std::upper_bound(T.begin(), T.end(), values[s]) - T.begin()) - 1;
    spans.push_back({k, ParameterRect{.u0 = values[s], .u1 = values[s + 1]}});
  }
  return spans;
}

std::string Describe(const char* dir, const std::vector<double>& T, int n, int p) {
  if (static_cast<int>(T.size()) != n + p + 1)
    return std::string(dir) + " knot vector has " + std::to_string(T.size()) +
           " values, expected " + std::to_string(n + p + 1) + " (" + std::to_string(n) +
           " points + degree " + std::to_string(p) + " + 1)";
  for (size_t k = 0; k < T.size(); ++k) {
    if (!std::isfinite(T[k])) return std::string(dir) + " knot vector has a non-finite value";
    if (k > 0 && T[k] < T[k - 1])
      return std::string(dir) + " knot vector decreases at value " + std::to_string(k + 1) +
             ", expected non-decreasing knots";
  }
  for (double t : T)
    if (std::count(T.begin(), T.end(), t) > p + 1)
      return std::string(dir) + " knot value " + std::to_string(t) + " is repeated " +
             std::to_string(std::count(T.begin(), T.end(), t)) + " times, expected at most " +
             "degree + 1 = " + std::to_string(p + 1);
  if (!std::isfinite(T.back() - T.front()))
    return std::string(dir) + " knot vector spans more than a double can hold";
  if (!(T[p] < T[n]))
    return std::string(dir) + " knot vector has an empty domain (value " + std::to_string(p + 1) +
           " equals value " + std::to_string(n + 1) + ")";
  return {};
}

}  // namespace

std::string CheckBSplineSurface(const BSplineSurface& s) {
  if (s.degreeU < 1 || s.degreeU > kMaxBezierDegree || s.degreeV < 1 ||
      s.degreeV > kMaxBezierDegree)
    return "degree " + std::to_string(s.degreeU) + " " + std::to_string(s.degreeV) +
           " out of range 1.." + std::to_string(kMaxBezierDegree);
  if (s.numU < s.degreeU + 1 || s.numV < s.degreeV + 1)
    return "a " + std::to_string(s.numU) + "×" + std::to_string(s.numV) +
           " control net is too small for degree " + std::to_string(s.degreeU) + " " +
           std::to_string(s.degreeV) + " (expected at least degree + 1 points per direction)";
  if (s.points.size() != static_cast<size_t>(s.numU) * s.numV)
    return "expected " + std::to_string(s.numU * s.numV) + " control points, got " +
           std::to_string(s.points.size());
  if (!s.weights.empty()) {
    if (s.weights.size() != s.points.size()) return "expected one weight per control point";
    for (size_t k = 0; k < s.weights.size(); ++k)
      if (!(s.weights[k] > 0.0) || !std::isfinite(s.weights[k]))
        return "control point " + std::to_string(k + 1) + " has weight " +
               std::to_string(s.weights[k]) + ", expected a finite weight > 0";
  }
  if (std::string why = Describe("u", s.knotsU, s.numU, s.degreeU); !why.empty()) return why;
  return Describe("v", s.knotsV, s.numV, s.degreeV);
}

BSplinePoint EvaluateBSpline(const BSplineSurface& s, double u, double v) {
  assert(CheckBSplineSurface(s).empty());
  u = std::clamp(u, s.UMin(), s.UMax());
  v = std::clamp(v, s.VMin(), s.VMax());
  const int p = s.degreeU;
  const int q = s.degreeV;
  const int ku = FindSpan(s.knotsU, p, s.numU, u);
  const int kv = FindSpan(s.knotsV, q, s.numV, v);

  // Along u in each row that reaches this span: C_i(u) and C_i'(u), homogeneous.
  glm::dvec4 rowPoint[kMaxBezierDegree + 1];
  glm::dvec4 rowDeriv[kMaxBezierDegree + 1];
  glm::dvec4 row[kMaxBezierDegree + 1];
  for (int r = 0; r <= q; ++r) {
    const int i = kv - q + r;
    for (int j = 0; j <= p; ++j) {
      const int col = ku - p + j;
      const double w = s.Weight(i, col);
      row[j] = glm::dvec4(w * s.Point(i, col), w);
    }
    rowPoint[r] = DeBoor(s.knotsU, p, ku, row, u, &rowDeriv[r]);
  }

  // Along v over those rows: S and S_v from the points, S_u from the u-derivatives.
  glm::dvec4 Sv;
  const glm::dvec4 S = DeBoor(s.knotsV, q, kv, rowPoint, v, &Sv);
  const glm::dvec4 Su = DeBoor(s.knotsV, q, kv, rowDeriv, v, nullptr);

  // Quotient rule: P = s/w, dP = (s' − P·w')/w.
  BSplinePoint out;
  out.P = glm::dvec3(S) / S.w;
  out.dPdu = (glm::dvec3(Su) - out.P * Su.w) / S.w;
  out.dPdv = (glm::dvec3(Sv) - out.P * Sv.w) / S.w;
  return out;
}

BezierConversion BSplineToBezier(const BSplineSurface& s, double uMin, double uMax, double vMin,
                                 double vMax) {
  assert(CheckBSplineSurface(s).empty());
  assert(s.UMin() <= uMin && uMin < uMax && uMax <= s.UMax());
  assert(s.VMin() <= vMin && vMin < vMax && vMax <= s.VMax());
  const int p = s.degreeU;
  const int q = s.degreeV;

  // Refine along u (each row is a curve), then along v (each column, via a transpose).
  std::vector<glm::dvec4> net = Homogeneous(s);
  std::vector<double> Tu = s.knotsU;
  std::vector<double> Tv = s.knotsV;
  int cols = s.numU;
  int rows = s.numV;
  const std::vector<double> uValues = BreakValues(Tu, uMin, uMax);
  const std::vector<double> vValues = BreakValues(Tv, vMin, vMax);
  for (double t : uValues) RaiseMultiplicity(Tu, p, net, rows, cols, t);
  net = Transpose(net, rows, cols);
  for (double t : vValues) RaiseMultiplicity(Tv, q, net, cols, rows, t);
  net = Transpose(net, cols, rows);

  // One patch per (v span, u span): the (q+1)×(p+1) block ending at (kv, ku).
  BezierConversion result;
  const auto uSpans = Spans(Tu, uValues);
  const auto vSpans = Spans(Tv, vValues);
  for (const auto& [kv, vRect] : vSpans) {
    for (const auto& [ku, uRect] : uSpans) {
      std::vector<glm::dvec3> points;
      std::vector<double> weights;
      points.reserve(static_cast<size_t>(p + 1) * (q + 1));
      for (int a = 0; a <= q; ++a) {
        for (int b = 0; b <= p; ++b) {
          const glm::dvec4& h = net[static_cast<size_t>(kv - q + a) * cols + (ku - p + b)];
          points.push_back(glm::dvec3(h) / h.w);
          if (s.IsRational()) weights.push_back(h.w);
        }
      }
      result.patches.emplace_back(p, q, std::move(points), std::move(weights));
      result.spans.push_back(
          ParameterRect{.u0 = uRect.u0, .u1 = uRect.u1, .v0 = vRect.u0, .v1 = vRect.u1});
    }
  }
  return result;
}

BezierConversion BSplineToBezier(const BSplineSurface& s) {
  return BSplineToBezier(s, s.UMin(), s.UMax(), s.VMin(), s.VMax());
}

}  // namespace patchlight
