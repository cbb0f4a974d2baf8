#include "surfaces/bezier_patch.h"

#include "surfaces/bezier_kernels.h"
#include "surfaces/normal.h"

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <utility>

namespace patchlight {
namespace {

// Invariant check that names the failed condition (user input never reaches here: the readers
// validate it first).
#define PL_BEZIER_CHECK(cond)                                                       \
  do {                                                                              \
    if (!(cond)) {                                                                  \
      std::fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond); \
      std::abort();                                                                 \
    }                                                                               \
  } while (0)

constexpr int kMaxOrder = kMaxBezierDegree + 1;

// Bernstein basis of degree n at t, and its first and second derivatives:
//   B^n_i(t) by the triangular recurrence B^k_i = (1−t)·B^{k−1}_i + t·B^{k−1}_{i−1} (stable,
//   no binomials), then  B^n_i' = n·(B^{n−1}_{i−1} − B^{n−1}_i)  and
//   B^n_i'' = n(n−1)·(B^{n−2}_{i−2} − 2·B^{n−2}_{i−1} + B^{n−2}_i).
// Entries 0..n are written before they are read; left uninitialized on the hot path.
struct Basis {
  std::array<double, kMaxOrder> b;
  std::array<double, kMaxOrder> d1;
  std::array<double, kMaxOrder> d2;
};

void Bernstein(int n, double t, bool wantSecond, Basis& out) {
  std::array<double, kMaxOrder + 2> cur{}, lower1, lower2;
  const double s = 1.0 - t;
  cur[0] = 1.0;
  for (int k = 1; k <= n; ++k) {
    if (wantSecond && k == n - 1) lower2 = cur;  // degree n−2
    if (k == n) lower1 = cur;                    // degree n−1
    for (int i = k; i >= 0; --i) cur[i] = s * cur[i] + (i > 0 ? t * cur[i - 1] : 0.0);
  }
  for (int i = 0; i <= n; ++i) {
    out.b[i] = cur[i];
    const double a = i >= 1 ? lower1[i - 1] : 0.0;
    const double c = i <= n - 1 ? lower1[i] : 0.0;
    out.d1[i] = n * (a - c);
    if (wantSecond) {
      double d = 0.0;
      if (n >= 2) {
        const double x = i >= 2 ? lower2[i - 2] : 0.0;
        const double y = (i >= 1 && i - 1 <= n - 2) ? lower2[i - 1] : 0.0;
        const double z = i <= n - 2 ? lower2[i] : 0.0;
        d = n * (n - 1) * (x - 2.0 * y + z);
      }
      out.d2[i] = d;
    }
  }
}

// Homogeneous sums A = Σ B_i(v) B_j(u) H_ij and their partial derivatives.
struct HomogeneousJet {
  glm::dvec4 a{0.0}, au{0.0}, av{0.0}, auu{0.0}, auv{0.0}, avv{0.0};
};

double Clamp01(double t) {
  return std::isnan(t) ? 0.0 : std::clamp(t, 0.0, 1.0);
}

glm::dvec3 Xyz(const glm::dvec4& h) {
  return glm::dvec3(h.x, h.y, h.z);
}

// One de Casteljau pass over `n+1` homogeneous points at t: returns the point, and optionally
// the left ([0,t]) and right ([t,1]) control polygons.
glm::dvec4 DeCasteljau(std::vector<glm::dvec4> pts, double t, std::vector<glm::dvec4>* left,
                       std::vector<glm::dvec4>* right) {
  const int n = static_cast<int>(pts.size()) - 1;
  if (left) left->assign(n + 1, glm::dvec4(0.0));
  if (right) right->assign(n + 1, glm::dvec4(0.0));
  for (int k = 0; k <= n; ++k) {
    if (left) (*left)[k] = pts[0];
    if (right) (*right)[n - k] = pts[n - k];
    for (int i = 0; i < n - k; ++i) pts[i] = (1.0 - t) * pts[i] + t * pts[i + 1];
  }
  return pts[0];
}

}  // namespace

BezierPatch::BezierPatch(int degreeU, int degreeV, std::vector<glm::dvec3> points,
                         std::vector<double> weights)
    : degreeU_(degreeU),
      degreeV_(degreeV),
      points_(std::move(points)),
      weights_(std::move(weights)) {
  PL_BEZIER_CHECK(degreeU_ >= 1 && degreeU_ <= kMaxBezierDegree);
  PL_BEZIER_CHECK(degreeV_ >= 1 && degreeV_ <= kMaxBezierDegree);
  PL_BEZIER_CHECK(points_.size() == static_cast<size_t>((degreeU_ + 1) * (degreeV_ + 1)));
  PL_BEZIER_CHECK(weights_.empty() || weights_.size() == points_.size());
  for (double w : weights_) PL_BEZIER_CHECK(w > 0.0 && std::isfinite(w));
  Init();
}

BezierPatch::BezierPatch(int degreeU, int degreeV, const std::vector<glm::dvec4>& homogeneous,
                         bool rational)
    : degreeU_(degreeU), degreeV_(degreeV) {
  PL_BEZIER_CHECK(degreeU_ >= 1 && degreeU_ <= kMaxBezierDegree);
  PL_BEZIER_CHECK(degreeV_ >= 1 && degreeV_ <= kMaxBezierDegree);
  points_.reserve(homogeneous.size());
  for (const glm::dvec4& h : homogeneous) {
    // A polynomial net keeps w ≡ 1 implicitly: dividing by a w that rounded to 1 ± 1e-16
    // would only add noise.
    points_.push_back(rational ? Xyz(h) / h.w : Xyz(h));
    if (rational) weights_.push_back(h.w);
  }
  Init();
}

void BezierPatch::Init() {
  hom_ = Homogeneous();
  bounds_ = Bounds3{};
  for (const glm::dvec3& p : points_) bounds_.Extend(p);
  lengthScale_ = glm::length(bounds_.Diagonal());
  if (!(lengthScale_ > 0.0)) lengthScale_ = 1.0;

  // Extents along u and v: the largest bounding-box diagonal of a row (resp. a column) of the
  // net. A row's points span the u isoline's reach, so dPdu (a degree-weighted sum of their
  // differences) is commensurate with it however narrow the patch's parameter span was.
  const int nu = degreeU_, nv = degreeV_;
  double extentU = 0.0, extentV = 0.0;
  for (int i = 0; i <= nv; ++i) {
    Bounds3 row;
    for (int j = 0; j <= nu; ++j) row.Extend(Point(i, j));
    extentU = std::max(extentU, glm::length(row.Diagonal()));
  }
  for (int j = 0; j <= nu; ++j) {
    Bounds3 column;
    for (int i = 0; i <= nv; ++i) column.Extend(Point(i, j));
    extentV = std::max(extentV, glm::length(column.Diagonal()));
  }
  lengthScales_ =
      glm::dvec2(extentU > 0.0 ? extentU : lengthScale_, extentV > 0.0 ? extentV : lengthScale_);
  // Never below the coordinates' rounding (RoundingLengthScale).
  double largest = 0.0;
  for (const glm::dvec3& p : points_)
    largest = std::max({largest, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
  lengthScales_ = glm::max(lengthScales_, glm::dvec2(RoundingLengthScale(largest)));

  // Collapsed boundary edges: all control points of the edge within the degeneracy tolerance
  // of its first one, relative to the extent along the edge (the normal rule's tolerance): a
  // row edge (v = 0 or 1) against the u extent, a column edge against the v extent.
  auto edgePoint = [&](QuadEdge e, int k) -> const glm::dvec3& {
    switch (e) {
      case QuadEdge::V0:
        return Point(0, k);
      case QuadEdge::V1:
        return Point(nv, k);
      case QuadEdge::U0:
        return Point(k, 0);
      case QuadEdge::U1:
        return Point(k, nu);
    }
    return Point(0, 0);
  };
  collapsed_ = {};
  apex_ = {};
  for (int e = 0; e < 4; ++e) {
    const QuadEdge edge = static_cast<QuadEdge>(e);
    const bool row = edge == QuadEdge::V0 || edge == QuadEdge::V1;
    const int count = row ? nu + 1 : nv + 1;
    const double extent = row ? lengthScales_.x : lengthScales_.y;
    bool same = true;
    for (int k = 1; k < count; ++k) {
      if (glm::length(edgePoint(edge, k) - edgePoint(edge, 0)) > kDegenerateTolerance * extent)
        same = false;
    }
    collapsed_[e] = same;
  }

  // A collapsed edge is a pole when its limit normals agree along it, an apex otherwise.
  // Interior samples only: a corner may be degenerate for another reason. 2·degree + 3 samples
  // see any variation of the limit normal, whose direction is a rational function of the
  // parameter along the edge of degree ≤ 2·degree.
  for (int e = 0; e < 4; ++e) {
    if (!collapsed_[e]) continue;
    const QuadEdge edge = static_cast<QuadEdge>(e);
    const int samples = 2 * std::max(nu, nv) + 3;
    std::vector<glm::dvec3> normals;
    bool allDefined = true;
    for (int k = 0; k < samples; ++k) {
      const double t = (k + 0.5) / samples;
      glm::dvec2 uv;
      switch (edge) {
        case QuadEdge::V0:
          uv = {t, 0.0};
          break;
        case QuadEdge::V1:
          uv = {t, 1.0};
          break;
        case QuadEdge::U0:
          uv = {0.0, t};
          break;
        case QuadEdge::U1:
          uv = {1.0, t};
          break;
      }
      const SurfaceSample s = EvaluateAt(uv, false, nullptr);
      allDefined = allDefined && s.normalDefined;
      normals.push_back(s.N);
    }
    apex_[e] = !allDefined || !LimitNormalsAgree(normals);
  }
}

std::vector<glm::dvec4> BezierPatch::Homogeneous() const {
  std::vector<glm::dvec4> h(points_.size());
  for (size_t k = 0; k < points_.size(); ++k) {
    const double w = weights_.empty() ? 1.0 : weights_[k];
    h[k] = glm::dvec4(w * points_[k], w);
  }
  return h;
}

SurfaceSample BezierPatch::EvaluateAt(glm::dvec2 uv, bool wantSecond,
                                      SecondDerivatives* second) const {
  const double u = uv.x, v = uv.y;
  const int nu = degreeU_, nv = degreeV_;
  const bool rational = !weights_.empty();

  // Sums of the homogeneous net against the basis: rows first (in u), then down the rows (v).
  auto accumulate = [&](bool order2) {
    Basis bu, bv;
    Bernstein(nu, u, order2, bu);
    Bernstein(nv, v, order2, bv);
    // Each sum starts from its first term (not from zero, which would turn a −0 into +0);
    // the vector kernels start theirs the same way.
    HomogeneousJet jet;
    for (int i = 0; i <= nv; ++i) {
      const glm::dvec4* row = &hom_[i * (nu + 1)];
      glm::dvec4 r = bu.b[0] * row[0], ru = bu.d1[0] * row[0], ruu(0.0);
      if (order2) ruu = bu.d2[0] * row[0];
      for (int j = 1; j <= nu; ++j) {
        r += bu.b[j] * row[j];
        ru += bu.d1[j] * row[j];
        if (order2) ruu += bu.d2[j] * row[j];
      }
      if (i == 0) {
        jet.a = bv.b[i] * r;
        jet.au = bv.b[i] * ru;
        jet.av = bv.d1[i] * r;
      } else {
        jet.a += bv.b[i] * r;
        jet.au += bv.b[i] * ru;
        jet.av += bv.d1[i] * r;
      }
      if (order2) {
        if (i == 0) {
          jet.auu = bv.b[i] * ruu;
          jet.auv = bv.d1[i] * ru;
          jet.avv = bv.d2[i] * r;
        } else {
          jet.auu += bv.b[i] * ruu;
          jet.auv += bv.d1[i] * ru;
          jet.avv += bv.d2[i] * r;
        }
      }
    }
    return jet;
  };

  // Quotient rule for S = A.xyz / w (w ≡ 1 for a polynomial patch):
  //   S = a/w,  Su = (au − wu·S)/w,  Sv = (av − wv·S)/w,
  //   Suu = (auu − 2·wu·Su − wuu·S)/w,  Suv = (auv − wu·Sv − wv·Su − wuv·S)/w,
  //   Svv = (avv − 2·wv·Sv − wvv·S)/w.
  SurfaceSample s;
  SecondDerivatives d2;
  auto firstOrder = [&](const HomogeneousJet& jet) {
    if (rational) {
      const double w = jet.a.w;
      s.P = Xyz(jet.a) / w;
      s.dPdu = (Xyz(jet.au) - jet.au.w * s.P) / w;
      s.dPdv = (Xyz(jet.av) - jet.av.w * s.P) / w;
    } else {
      s.P = Xyz(jet.a);
      s.dPdu = Xyz(jet.au);
      s.dPdv = Xyz(jet.av);
    }
  };
  auto secondOrder = [&](const HomogeneousJet& jet) {
    if (rational) {
      const double w = jet.a.w, wu = jet.au.w, wv = jet.av.w;
      d2.d2Pduu = (Xyz(jet.auu) - 2.0 * wu * s.dPdu - jet.auu.w * s.P) / w;
      d2.d2Pduv = (Xyz(jet.auv) - wu * s.dPdv - wv * s.dPdu - jet.auv.w * s.P) / w;
      d2.d2Pdvv = (Xyz(jet.avv) - 2.0 * wv * s.dPdv - jet.avv.w * s.P) / w;
    } else {
      d2.d2Pduu = Xyz(jet.auu);
      d2.d2Pduv = Xyz(jet.auv);
      d2.d2Pdvv = Xyz(jet.avv);
    }
  };

  // Second derivatives only when asked for or when the normal needs them (degenerate points).
  HomogeneousJet jet = accumulate(wantSecond);
  firstOrder(jet);
  if (wantSecond) {
    secondOrder(jet);
  } else if (IsDegenerate(s.dPdu, s.dPdv, lengthScales_)) {
    jet = accumulate(true);
    secondOrder(jet);
  }
  ComputeNormal(uv, PatchDomain::Quad, s, d2, lengthScales_);

  // A cone apex has no normal: the limit depends on the direction of approach.
  if ((apex_[0] && v == 0.0) || (apex_[1] && u == 1.0) || (apex_[2] && v == 1.0) ||
      (apex_[3] && u == 0.0)) {
    s.N = glm::dvec3(0.0);
    s.normalDefined = false;
  }
  if (second) *second = d2;
  return s;
}

void BezierPatch::Evaluate(std::span<const glm::dvec2> uv, std::span<SurfaceSample> out,
                           std::span<SecondDerivatives> second) const {
  PL_BEZIER_CHECK(out.size() == uv.size());
  PL_BEZIER_CHECK(second.empty() || second.size() == uv.size());
  const bool wantSecond = !second.empty();
  if (!wantSecond) {
    EvaluateBatched(uv, out);
    return;
  }
  for (size_t k = 0; k < uv.size(); ++k) {
    const glm::dvec2 p(Clamp01(uv[k].x), Clamp01(uv[k].y));
    out[k] = EvaluateAt(p, wantSecond, wantSecond ? &second[k] : nullptr);
  }
}

detail::BezierNetView BezierPatch::NetView() const {
  return {.hom = hom_.data(),
          .degreeU = degreeU_,
          .degreeV = degreeV_,
          .rational = IsRational(),
          .lengthScales = lengthScales_,
          .apex = apex_};
}

// The render path's hot call: every point through the vector kernels, which finish the
// regular ones (bit for bit as EvaluateAt would) and hand back the rest: degenerate
// Jacobians, whose normal needs second derivatives, and points on a cone apex's edge.
void BezierPatch::EvaluateBatched(std::span<const glm::dvec2> uv,
                                  std::span<SurfaceSample> out) const {
  const detail::BezierNetView net = NetView();
  // Chunks bound the index buffer; 256 points amortize the dispatch many times over.
  constexpr size_t kChunk = detail::kBezierKernelMaxBatch;
  std::array<std::uint32_t, kChunk> fallback;
  for (size_t first = 0; first < uv.size(); first += kChunk) {
    const size_t n = std::min(kChunk, uv.size() - first);
    const size_t redo = detail::EvaluateBezierRegular(net, uv.data() + first, n, out.data() + first,
                                                      fallback.data());
    for (size_t r = 0; r < redo; ++r) {
      const size_t k = first + fallback[r];
      out[k] = EvaluateAt({Clamp01(uv[k].x), Clamp01(uv[k].y)}, false, nullptr);
    }
  }
}

void BezierPatch::EvaluateRows(std::span<const glm::dvec2> uv, float* rows,
                               std::size_t stride) const {
  const detail::BezierNetView net = NetView();
  constexpr size_t kChunk = detail::kBezierKernelMaxBatch;
  std::array<std::uint32_t, kChunk> fallback;
  for (size_t first = 0; first < uv.size(); first += kChunk) {
    const size_t n = std::min(kChunk, uv.size() - first);
    const size_t redo = detail::EvaluateBezierShadingRows(net, uv.data() + first, n, rows + first,
                                                          stride, fallback.data());
    for (size_t r = 0; r < redo; ++r) {
      const size_t k = first + fallback[r];
      WriteSampleRows(EvaluateAt({Clamp01(uv[k].x), Clamp01(uv[k].y)}, false, nullptr), rows + k,
                      stride);
    }
  }
}

void BezierPatch::EvaluatePositions(std::span<const glm::dvec2> uv,
                                    std::span<glm::dvec3> out) const {
  PL_BEZIER_CHECK(out.size() == uv.size());
  detail::EvaluateBezierPositions(NetView(), uv.data(), uv.size(), out.data());
}

SurfaceSample BezierPatch::EvaluateOne(glm::dvec2 uv, SecondDerivatives* second) const {
  const glm::dvec2 p(Clamp01(uv.x), Clamp01(uv.y));
  return EvaluateAt(p, second != nullptr, second);
}

glm::dvec3 BezierPatch::EvaluateDeCasteljau(glm::dvec2 uv) const {
  const double u = Clamp01(uv.x), v = Clamp01(uv.y);
  // Each row at u, then the column of results at v.
  std::vector<glm::dvec4> column(degreeV_ + 1);
  for (int i = 0; i <= degreeV_; ++i) {
    std::vector<glm::dvec4> row(hom_.begin() + i * (degreeU_ + 1),
                                hom_.begin() + (i + 1) * (degreeU_ + 1));
    column[i] = DeCasteljau(std::move(row), u, nullptr, nullptr);
  }
  const glm::dvec4 h = DeCasteljau(std::move(column), v, nullptr, nullptr);
  return weights_.empty() ? Xyz(h) : Xyz(h) / h.w;
}

BezierPatch BezierPatch::ElevateU() const {
  PL_BEZIER_CHECK(degreeU_ < kMaxBezierDegree);
  // Degree elevation n → n+1 per row: Q_j = (j/(n+1))·P_{j−1} + (1 − j/(n+1))·P_j.
  const int n = degreeU_;
  std::vector<glm::dvec4> q((n + 2) * (degreeV_ + 1));
  for (int i = 0; i <= degreeV_; ++i) {
    const glm::dvec4* p = &hom_[i * (n + 1)];
    glm::dvec4* r = &q[i * (n + 2)];
    r[0] = p[0];
    r[n + 1] = p[n];
    for (int j = 1; j <= n; ++j) {
      const double a = static_cast<double>(j) / (n + 1);
      r[j] = a * p[j - 1] + (1.0 - a) * p[j];
    }
  }
  return BezierPatch(n + 1, degreeV_, q, IsRational());
}

BezierPatch BezierPatch::ElevateV() const {
  PL_BEZIER_CHECK(degreeV_ < kMaxBezierDegree);
  // The same formula down each column: Q_i = (i/(n+1))·P_{i−1} + (1 − i/(n+1))·P_i.
  const int n = degreeV_, cols = degreeU_ + 1;
  std::vector<glm::dvec4> q((n + 2) * cols);
  for (int j = 0; j < cols; ++j) {
    q[j] = hom_[j];
    q[(n + 1) * cols + j] = hom_[n * cols + j];
    for (int i = 1; i <= n; ++i) {
      const double a = static_cast<double>(i) / (n + 1);
      q[i * cols + j] = a * hom_[(i - 1) * cols + j] + (1.0 - a) * hom_[i * cols + j];
    }
  }
  return BezierPatch(degreeU_, n + 1, q, IsRational());
}

std::pair<BezierPatch, BezierPatch> BezierPatch::SplitU(double t) const {
  PL_BEZIER_CHECK(t > 0.0 && t < 1.0);
  const int cols = degreeU_ + 1;
  std::vector<glm::dvec4> left(hom_.size()), right(hom_.size());
  std::vector<glm::dvec4> l, r;
  for (int i = 0; i <= degreeV_; ++i) {
    std::vector<glm::dvec4> row(hom_.begin() + i * cols, hom_.begin() + (i + 1) * cols);
    DeCasteljau(std::move(row), t, &l, &r);
    std::copy(l.begin(), l.end(), left.begin() + i * cols);
    std::copy(r.begin(), r.end(), right.begin() + i * cols);
  }
  return {BezierPatch(degreeU_, degreeV_, left, IsRational()),
          BezierPatch(degreeU_, degreeV_, right, IsRational())};
}

std::pair<BezierPatch, BezierPatch> BezierPatch::SplitV(double t) const {
  PL_BEZIER_CHECK(t > 0.0 && t < 1.0);
  const int cols = degreeU_ + 1;
  std::vector<glm::dvec4> left(hom_.size()), right(hom_.size());
  std::vector<glm::dvec4> l, r;
  for (int j = 0; j < cols; ++j) {
    std::vector<glm::dvec4> column(degreeV_ + 1);
    for (int i = 0; i <= degreeV_; ++i) column[i] = hom_[i * cols + j];
    DeCasteljau(std::move(column), t, &l, &r);
    for (int i = 0; i <= degreeV_; ++i) {
      left[i * cols + j] = l[i];
      right[i * cols + j] = r[i];
    }
  }
  return {BezierPatch(degreeU_, degreeV_, left, IsRational()),
          BezierPatch(degreeU_, degreeV_, right, IsRational())};
}

// --- BezierPatchSet ------------------------------------------------------------------------

void BezierPatchSet::Evaluate(int patch, std::span<const glm::dvec2> uv,
                              std::span<SurfaceSample> out,
                              std::span<SecondDerivatives> second) const {
  PL_BEZIER_CHECK(patch >= 0 && patch < NumPatches());
  patches_[patch].Evaluate(uv, out, second);
}

void BezierPatchSet::EvaluateRows(int patch, std::span<const glm::dvec2> uv, float* rows,
                                  std::size_t stride) const {
  PL_BEZIER_CHECK(patch >= 0 && patch < NumPatches());
  patches_[patch].EvaluateRows(uv, rows, stride);
}

void BezierPatchSet::EvaluatePositions(int patch, std::span<const glm::dvec2> uv,
                                       std::span<glm::dvec3> out) const {
  PL_BEZIER_CHECK(patch >= 0 && patch < NumPatches());
  patches_[patch].EvaluatePositions(uv, out);
}

Bounds3 BezierPatchSet::PatchBounds(int patch) const {
  PL_BEZIER_CHECK(patch >= 0 && patch < NumPatches());
  return patches_[patch].ControlBounds();
}

bool BezierPatchSet::AnyRational() const {
  return std::any_of(patches_.begin(), patches_.end(),
                     [](const BezierPatch& p) { return p.IsRational(); });
}

std::string BezierPatchSet::DegreeSummary() const {
  std::set<std::pair<int, int>> degrees;
  for (const BezierPatch& p : patches_) degrees.insert({p.DegreeU(), p.DegreeV()});
  if (degrees.empty()) return "no patches";
  auto name = [](std::pair<int, int> d) -> std::string {
    static constexpr const char* kNames[] = {"",        "bilinear",  "biquadratic",
                                             "bicubic", "biquartic", "biquintic"};
    if (d.first == d.second && d.first <= 5) return kNames[d.first];
    return "degree " + std::to_string(d.first) + "×" + std::to_string(d.second);
  };
  if (degrees.size() == 1) return name(*degrees.begin());
  std::string s = "mixed degrees (";
  bool first = true;
  for (auto d : degrees) {
    if (!first) s += ", ";
    s += std::to_string(d.first) + "×" + std::to_string(d.second);
    first = false;
  }
  return s + ")";
}

std::string BezierPatchSet::Describe() const {
  bool anyPoly = std::any_of(patches_.begin(), patches_.end(),
                             [](const BezierPatch& p) { return !p.IsRational(); });
  const bool anyRat = AnyRational();
  const char* kind = anyRat && anyPoly ? "polynomial and rational"
                     : anyRat          ? "rational"
                                       : "polynomial";
  const int n = NumPatches();
  return std::to_string(n) + (n == 1 ? " patch, " : " patches, ") + DegreeSummary() + ", " + kind;
}

}  // namespace patchlight
