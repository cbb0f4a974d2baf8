// The phong mode's batch lighting (see shading_points.h). The world-space kernel is compiled
// once per Highway target (foreach_target.h re-includes this file with HWY_TARGET set to each
// instruction set) and dispatched at run time. Lanes are points; each operation mirrors one of
// ShadingPointOf's (glm's mat4·vec4 is (m0·x + m1·y) + (m2·z + m3·1), mat3·vec3 is
// (m0·x + m1·y) + m2·z, dot is (x + y) + z, normalize is v·(1/√(v·v))), and a branch becomes
// a mask.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "render/shading_points.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include "render/shading_points.h"
#include "shading/phong_batch.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

HWY_BEFORE_NAMESPACE();
namespace patchlight::detail {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using D = hn::ScalableTag<float>;
using V = hn::Vec<D>;
using M = hn::Mask<D>;

HWY_INLINE V Dot(V ax, V ay, V az, V bx, V by, V bz) {
  return hn::Add(hn::Add(hn::Mul(ax, bx), hn::Mul(ay, by)), hn::Mul(az, bz));
}

// The rows (surface.h's SampleRow: P.xyz, N.xyz in object space, 1 where normalDefined) padded
// from n to whole vectors with a point at the origin facing +z, then the world-space step.
void RowsToShadingPointsImpl(float* soa, size_t n, const WorldFrame& f, float* out) {
  const D d;
  const size_t L = hn::Lanes(d);
  constexpr size_t kStride = kShadingPointsStride;
  enum { kPx = kSamplePx, kPy, kPz, kNx, kNy, kNz, kDefined, kRows };
  const size_t padded = (n + L - 1) / L * L;
  for (size_t k = n; k < padded; ++k) {
    for (int c = 0; c < kRows; ++c) soa[c * kStride + k] = c == kNz || c == kDefined ? 1.0f : 0.0f;
  }
  const glm::mat4 m(f.worldFromObject);
  const glm::mat3 nm(f.normalFromObject);
  const V zero = hn::Zero(d), one = hn::Set(d, 1.0f);
  const V backX = hn::Set(d, float(f.backward.x)), backY = hn::Set(d, float(f.backward.y)),
          backZ = hn::Set(d, float(f.backward.z));
  const V eyeX = hn::Set(d, float(f.eye.x)), eyeY = hn::Set(d, float(f.eye.y)),
          eyeZ = hn::Set(d, float(f.eye.z));
  for (size_t k = 0; k < padded; k += L) {
    auto row = [&](int c) { return hn::LoadU(d, soa + c * kStride + k); };
    const V x = row(kPx), y = row(kPy), z = row(kPz);
    // P = M·(x, y, z, 1).
    V p[3];
    for (int c = 0; c < 3; ++c)
      p[c] = hn::Add(hn::Add(hn::Mul(hn::Set(d, m[0][c]), x), hn::Mul(hn::Set(d, m[1][c]), y)),
                     hn::Add(hn::Mul(hn::Set(d, m[2][c]), z), hn::Mul(hn::Set(d, m[3][c]), one)));
    // V = (eye − P)/|eye − P|, or `backward` (orthographic, or P at the eye).
    V vx = backX, vy = backY, vz = backZ;
    if (!f.orthographic) {
      const V dx = hn::Sub(eyeX, p[0]), dy = hn::Sub(eyeY, p[1]), dz = hn::Sub(eyeZ, p[2]);
      const V len = hn::Sqrt(Dot(dx, dy, dz, dx, dy, dz));
      const M away = hn::Lt(zero, len);
      vx = hn::IfThenElse(away, hn::Div(dx, len), backX);
      vy = hn::IfThenElse(away, hn::Div(dy, len), backY);
      vz = hn::IfThenElse(away, hn::Div(dz, len), backZ);
    }
    // The exact normal (M⁻¹)ᵀ·N, defined where the surface gives one and it stays finite and
    // nonzero; normalized, or V.
    const V nx = row(kNx), ny = row(kNy), nz = row(kNz);
    V e[3];
    for (int c = 0; c < 3; ++c)
      e[c] = hn::Add(hn::Add(hn::Mul(hn::Set(d, nm[0][c]), nx), hn::Mul(hn::Set(d, nm[1][c]), ny)),
                     hn::Mul(hn::Set(d, nm[2][c]), nz));
    const V len2 = Dot(e[0], e[1], e[2], e[0], e[1], e[2]);
    const V length = hn::Sqrt(len2);
    M defined = hn::Eq(row(kDefined), one);
    defined = hn::And(defined,
                      hn::And(hn::IsFinite(e[0]), hn::And(hn::IsFinite(e[1]), hn::IsFinite(e[2]))));
    defined = hn::And(defined, hn::Lt(zero, length));
    const V inv = hn::Div(one, length);
    V N[3] = {hn::IfThenElse(defined, hn::Mul(e[0], inv), vx),
              hn::IfThenElse(defined, hn::Mul(e[1], inv), vy),
              hn::IfThenElse(defined, hn::Mul(e[2], inv), vz)};
    if (f.flipNormals)
      for (V& c : N) c = hn::IfThenElse(defined, hn::Neg(c), c);
    // Two-sided: N toward the viewer.
    const M back = hn::Lt(Dot(N[0], N[1], N[2], vx, vy, vz), zero);
    for (V& c : N) c = hn::IfThenElse(back, hn::Neg(c), c);
    const V rows[kShadingRows] = {p[0], p[1], p[2], N[0], N[1], N[2], vx, vy, vz};
    for (int c = 0; c < kShadingRows; ++c)
      hn::StoreU(rows[c], d, out + c * kShadingPointsStride + k);
  }
}

void ToShadingPointsImpl(const SurfaceSample* eval, size_t n, const WorldFrame& f, float* out) {
  HWY_ALIGN float soa[kSampleRows * kShadingPointsStride];
  for (size_t k = 0; k < n; ++k) WriteSampleRows(eval[k], soa + k, kShadingPointsStride);
  RowsToShadingPointsImpl(soa, n, f, out);
}

}  // namespace HWY_NAMESPACE
}  // namespace patchlight::detail
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace patchlight {
namespace detail {

HWY_EXPORT(ToShadingPointsImpl);
HWY_EXPORT(RowsToShadingPointsImpl);

void ToShadingPoints(const SurfaceSample* eval, std::size_t n, const WorldFrame& frame,
                     float* out) {
  HWY_DYNAMIC_DISPATCH(ToShadingPointsImpl)(eval, n, frame, out);
}

void RowsToShadingPoints(float* rows, std::size_t n, const WorldFrame& frame, float* out) {
  HWY_DYNAMIC_DISPATCH(RowsToShadingPointsImpl)(rows, n, frame, out);
}

std::vector<std::int64_t> ShadingPointsTargets() {
  return hwy::SupportedAndGeneratedTargets();
}

ShadingPoint ShadingPointOf(const SurfaceSample& s, const WorldFrame& f) {
  const glm::vec3 P = glm::vec3(glm::mat4(f.worldFromObject) * glm::vec4(glm::vec3(s.P), 1.0f));
  glm::vec3 V(f.backward);
  if (!f.orthographic) {
    const glm::vec3 d = glm::vec3(f.eye) - P;
    const float len = glm::length(d);
    if (len > 0.0f) V = d / len;
  }
  const glm::vec3 exact = glm::mat3(f.normalFromObject) * glm::vec3(s.N);
  const bool defined = s.normalDefined && std::isfinite(exact.x) && std::isfinite(exact.y) &&
                       std::isfinite(exact.z) && glm::length(exact) > 0.0f;
  glm::vec3 N = defined ? glm::normalize(exact) : V;
  if (defined && f.flipNormals) N = -N;
  if (glm::dot(N, V) < 0.0f) N = -N;
  return ShadingPoint{P, N, V};
}

}  // namespace detail

namespace {

// ShadeBatch's colours of points[0..n), batch item `first` + k, into colour[where[first + k]]
// (colour[first + k] when `where` is null), non-finite channels set to 0.
void LightPoints(const float* points, std::size_t n, const Material& m,
                 std::span<const PreparedLight> lights, glm::vec3 ambient,
                 const std::uint32_t* where, std::size_t first, glm::vec3* colour) {
  constexpr std::size_t kStride = detail::kShadingPointsStride;
  alignas(64) float rgb[3 * kStride];
  ShadeBatch(points, kStride, n, m, lights, ambient, rgb, kStride);
  // Non-finite channels to 0 row by row (a loop without branches, which the compiler
  // vectorizes), then the scatter.
  for (int row = 0; row < 3; ++row) {
    float* const c = rgb + row * kStride;
    for (std::size_t k = 0; k < n; ++k) c[k] = std::isfinite(c[k]) ? c[k] : 0.0f;
  }
  if (where) {
    for (std::size_t k = 0; k < n; ++k)
      colour[where[first + k]] = glm::vec3(rgb[k], rgb[kStride + k], rgb[2 * kStride + k]);
  } else {
    for (std::size_t k = 0; k < n; ++k)
      colour[first + k] = glm::vec3(rgb[k], rgb[kStride + k], rgb[2 * kStride + k]);
  }
}

}  // namespace

void LightPatchSamples(const PatchSet& surface, int patch, std::span<const glm::dvec2> uv,
                       const WorldFrame& frame, const Material& m,
                       std::span<const PreparedLight> lights, glm::vec3 ambient,
                       const std::uint32_t* where, glm::vec3* colour) {
  constexpr std::size_t kBatch = detail::kShadingPointsMaxBatch;
  constexpr std::size_t kStride = detail::kShadingPointsStride;
  alignas(64) float rows[kSampleRows * kStride];
  alignas(64) float points[kShadingRows * kStride];
  for (std::size_t first = 0; first < uv.size(); first += kBatch) {
    const std::size_t n = std::min(kBatch, uv.size() - first);
    surface.EvaluateRows(patch, uv.subspan(first, n), rows, kStride);
    detail::RowsToShadingPoints(rows, n, frame, points);
    LightPoints(points, n, m, lights, ambient, where, first, colour);
  }
}

void LightSamples(std::span<const SurfaceSample> eval, const WorldFrame& frame, const Material& m,
                  std::span<const PreparedLight> lights, glm::vec3 ambient,
                  const std::uint32_t* where, glm::vec3* colour) {
  constexpr std::size_t kBatch = detail::kShadingPointsMaxBatch;
  constexpr std::size_t kStride = detail::kShadingPointsStride;
  alignas(64) float points[kShadingRows * kStride];
  for (std::size_t first = 0; first < eval.size(); first += kBatch) {
    const std::size_t n = std::min(kBatch, eval.size() - first);
    detail::ToShadingPoints(eval.data() + first, n, frame, points);
    LightPoints(points, n, m, lights, ambient, where, first, colour);
  }
}

}  // namespace patchlight
#endif  // HWY_ONCE
