// Dicing: screen-space rates per edge, the stitched parameter-space grid, projection.
#include "render/dicer.h"

#include "render/scene/scene.h"

#include "surfaces/tessellation.h"
#include "surfaces/trim_patch_set.h"

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_map>

namespace patchlight {
namespace {

// Segments per boundary curve when measuring its projected length. Parameters j/8 are exact
// and symmetric (1 − j/8 is again exact), so a neighbour walking the edge the other way
// evaluates the very same parameters.
constexpr int kEdgeSegments = 8;
constexpr uint32_t kChunkTriangles = 32;

glm::dvec3 ToWorld(const glm::dmat4& m, const glm::dvec3& p) {
  return glm::dvec3(m * glm::dvec4(p, 1.0));
}

// Parameter of point j on edge e (tessellation.h order), as the patch sees it.
glm::dvec2 EdgeParam(PatchDomain domain, int e, int j) {
  const double s = double(j) / kEdgeSegments, r = double(kEdgeSegments - j) / kEdgeSegments;
  if (domain == PatchDomain::Quad) {
    switch (e) {
      case 0:
        return {s, 0.0};
      case 1:
        return {1.0, s};
      case 2:
        return {r, 1.0};
      default:
        return {0.0, r};
    }
  }
  switch (e) {
    case 0:
      return {s, 0.0};
    case 1:
      return {r, s};
    default:
      return {0.0, r};
  }
}

// How much of the patch's own (s,t) the patch-level trim cull grows its square by: enough for
// the keep-side band of a curve just beyond the patch boundary unless the patch is under a
// pixel across (where the band is capped by the micropolygon's size anyway).
constexpr double kPatchTrimGrowth = 1.0 / 16;

// The trim class of every diced triangle (dicer.h): those wholly outside are dropped, those
// wholly inside drawn as untrimmed ones, and straddling ones get their keep-side band in face
// units. Sets out->trim and out->trimBand only when some triangle straddles.
void ClassifyTriangles(const PatchTrim& trim, const DiceOptions& options, DicedPatch* out) {
  std::vector<std::array<uint32_t, 3>> kept;
  std::vector<float> band;
  kept.reserve(out->triangles.size());
  band.reserve(out->triangles.size());
  bool anyMixed = false;
  for (const std::array<uint32_t, 3>& tri : out->triangles) {
    std::array<glm::dvec2, 3> f, r;
    bool front = true;
    for (int k = 0; k < 3; ++k) {
      const DicedVertex& v = out->vertices[tri[k]];
      // The float (u,v) the rasterizer interpolates, mapped into the face.
      f[k] = trim.faceFromPatch.Apply(glm::dvec2(v.u, v.v));
      r[k] = glm::dvec2(v.x, v.y);
      front = front && v.z > options.nearDepth;
    }
    const glm::dvec2 lo = glm::min(f[0], glm::min(f[1], f[2]));
    const glm::dvec2 hi = glm::max(f[0], glm::max(f[1], f[2]));
    double delta = 0.0;
    if (front && options.trimBand > 0.0) {
      // The Jacobian of face (U,V) with respect to raster (x,y) over the triangle, from its
      // barycentric gradients ∇w_B = (c_y, −c_x)/2A and ∇w_C = (−b_y, b_x)/2A.
      const glm::dvec2 b = r[1] - r[0], c = r[2] - r[0];
      const double area2 = b.x * c.y - c.x * b.y;
      if (std::abs(area2) > 1e-12) {
        const glm::dvec2 gB(c.y / area2, -c.x / area2), gC(-b.y / area2, b.x / area2);
        const glm::dvec2 gU = (f[1].x - f[0].x) * gB + (f[2].x - f[0].x) * gC;
        const glm::dvec2 gV = (f[1].y - f[0].y) * gB + (f[2].y - f[0].y) * gC;
        // Largest singular value of the 2×2 Jacobian: √((F + √(F² − 4D²))/2), F its squared
        // Frobenius norm and D its determinant. A raster step of trimBand px moves (U,V) by at
        // most trimBand·σmax in any direction.
        const double F = glm::dot(gU, gU) + glm::dot(gV, gV);
        const double D = gU.x * gV.y - gU.y * gV.x;
        const double sigma = std::sqrt(0.5 * (F + std::sqrt(std::max(0.0, F * F - 4.0 * D * D))));
        delta = std::min(options.trimBand * sigma, 0.5 * glm::length(hi - lo));
      }
    }
    // Dropped only when no sample can be kept: the box grown by the band and by the
    // rasterizer's barycentric slack (samples up to 2e-4 of the micropolygon outside it
    // interpolate (u,v) that far outside its box; 1e-3 here) lies outside. Drawn untested when
    // the box itself lies inside: a slack sample strays outside by under 1e-3 of a
    // micropolygon, far less than the band the test would keep it by.
    const glm::dvec2 pad = glm::dvec2(delta) + 1e-3 * (hi - lo);
    TrimRegion region = trim.domain->ClassifyBox(ParamBox{.min = lo - pad, .max = hi + pad});
    if (region == TrimRegion::Out) continue;
    if (region == TrimRegion::Mixed &&
        trim.domain->ClassifyBox(ParamBox{.min = lo, .max = hi}) == TrimRegion::In)
      region = TrimRegion::In;
    kept.push_back(tri);
    band.push_back(region == TrimRegion::In ? -1.0f : float(delta));
    anyMixed = anyMixed || region == TrimRegion::Mixed;
  }
  out->triangles = std::move(kept);
  if (anyMixed) {
    out->trim = &trim;
    out->trimBand = std::move(band);
  }
}

// True when ChooseRates would give every edge and inner rate 1 whatever the surface inside the
// bound: a patch far smaller than a pixel, diced at the minimum without measuring it. Every
// point of the patch projects into the bound's rectangle (all of it in front of the eye, with
// room for rounding), so on each measured polyline of 9 points a segment is at most the
// rectangle's diagonal d and a second difference at most 2d: the length's rate
// ceil(8d / shadingRate) and the flatness rate ceil(8·sqrt(2d / (8·flatness))) are both 1 once
// 8d ≤ shadingRate / 2 and d ≤ flatness / 32 (half of what they need, against rounding).
bool MinimumRatesSuffice(const PatchScreenBound& b, const DiceOptions& options) {
  if (options.uniformRate > 0 || options.maxRate < 1 || b.empty || b.inFront < 8) return false;
  if (!(b.zmin > 2.0 * options.nearDepth)) return false;
  const double d = std::hypot(b.x1 - b.x0, b.y1 - b.y0);
  if (!(8.0 * d <= 0.5 * options.shadingRate)) return false;
  return options.flatness <= 0.0 || d <= options.flatness / 32.0;
}

}  // namespace

int EdgeRate(std::span<const glm::dvec3> raster, const DiceOptions& options) {
  const size_t n = raster.size();
  if (n < 2) return 1;
  for (const glm::dvec3& p : raster)
    if (!(p.z > options.nearDepth)) return options.maxRate;
  // Length of the polyline, summed as pairs (segment i, segment n−2−i) so that the sum is
  // bit-identical when the polyline is reversed.
  const size_t segs = n - 1;
  double length = 0.0;
  for (size_t i = 0; i < (segs + 1) / 2; ++i) {
    const size_t k = segs - 1 - i;
    const double a = glm::length(glm::dvec2(raster[i + 1]) - glm::dvec2(raster[i]));
    if (k == i) {
      length += a;
    } else {
      const double b = glm::length(glm::dvec2(raster[k + 1]) - glm::dvec2(raster[k]));
      length += std::min(a, b) + std::max(a, b);
    }
  }
  double rate = std::ceil(length / std::max(options.shadingRate, 1e-6));
  // Flatness: the curve's second difference at spacing h = 1/segs is Δ² ≈ C''·h², and a chord
  // of parameter length 1/n strays C''/(8n²) = Δ²·segs²/(8n²) from the curve, so n segments
  // keep within `flatness` pixels once n ≥ segs·sqrt(|Δ²|max / (8·flatness)). (a + c) − 2b is
  // the same in either direction (a + c commutes exactly), so the rate stays symmetric.
  if (options.flatness > 0.0) {
    double bend = 0.0;
    for (size_t i = 1; i + 1 < n; ++i) {
      const glm::dvec2 d =
          (glm::dvec2(raster[i - 1]) + glm::dvec2(raster[i + 1])) - 2.0 * glm::dvec2(raster[i]);
      bend = std::max(bend, glm::length(d));
    }
    rate = std::max(rate, std::ceil(double(segs) * std::sqrt(bend / (8.0 * options.flatness))));
  }
  if (!(rate >= 1.0)) return 1;  // collapsed edge (length 0), or NaN from a broken evaluator
  return int(std::min(rate, double(options.maxRate)));
}

void ChooseRates(const PatchSet& surface, int patch, const glm::dmat4& worldFromObject,
                 const Camera& camera, const DiceOptions& options, std::array<int, 4>* edgeRates,
                 std::array<int, 2>* innerRates) {
  const PatchDomain domain = surface.Domain(patch);
  const int numEdges = domain == PatchDomain::Quad ? 4 : 3;
  if (options.uniformRate > 0) {
    const int r = std::clamp(options.uniformRate, 1, std::max(1, options.maxRate));
    *edgeRates = {r, r, r, numEdges == 4 ? r : 0};
    *innerRates = {r, r};
    return;
  }
  constexpr int kPts = kEdgeSegments + 1;
  // Boundary curves, then (quads) the mid isolines v = ½ and u = ½ for the inner rates.
  const int numCurves = numEdges + (domain == PatchDomain::Quad ? 2 : 0);
  std::array<glm::dvec2, 6 * kPts> uv;
  for (int e = 0; e < numEdges; ++e)
    for (int j = 0; j < kPts; ++j) uv[e * kPts + j] = EdgeParam(domain, e, j);
  if (domain == PatchDomain::Quad) {
    for (int j = 0; j < kPts; ++j) {
      const double s = double(j) / kEdgeSegments;
      uv[4 * kPts + j] = {s, 0.5};
      uv[5 * kPts + j] = {0.5, s};
    }
  }
  std::array<glm::dvec3, 6 * kPts> points;
  const size_t count = size_t(numCurves) * kPts;
  surface.EvaluatePositions(patch, std::span<const glm::dvec2>(uv.data(), count),
                            std::span<glm::dvec3>(points.data(), count));
  std::array<glm::dvec3, 6 * kPts> raster;
  for (size_t k = 0; k < count; ++k)
    raster[k] = camera.RasterFromWorld(ToWorld(worldFromObject, points[k]));
  std::array<int, 6> rates{};
  for (int c = 0; c < numCurves; ++c)
    rates[c] = EdgeRate(std::span<const glm::dvec3>(&raster[c * kPts], kPts), options);
  *edgeRates = {rates[0], rates[1], rates[2], numEdges == 4 ? rates[3] : 0};
  if (domain == PatchDomain::Quad) {
    *innerRates = {std::max({rates[0], rates[2], rates[4]}),
                   std::max({rates[1], rates[3], rates[5]})};
  } else {
    const int n = std::max({rates[0], rates[1], rates[2]});
    *innerRates = {n, n};
  }
}

PatchScreenBound BoundPatchOnScreen(const PatchSet& surface, int patch,
                                    const glm::dmat4& worldFromObject, const Camera& camera,
                                    const DiceOptions& options) {
  PatchScreenBound s;
  const Bounds3 b = surface.PatchBounds(patch);
  if (b.Empty()) return s;
  s.empty = false;
  s.x0 = s.y0 = s.zmin = 1e300;
  s.x1 = s.y1 = s.zmax = -1e300;
  for (int k = 0; k < 8; ++k) {
    const glm::dvec3 q((k & 1) ? b.max.x : b.min.x, (k & 2) ? b.max.y : b.min.y,
                       (k & 4) ? b.max.z : b.min.z);
    const glm::dvec3 r = camera.RasterFromWorld(ToWorld(worldFromObject, q));
    s.zmin = std::min(s.zmin, r.z), s.zmax = std::max(s.zmax, r.z);
    if (r.z > options.nearDepth) {
      ++s.inFront;
      s.x0 = std::min(s.x0, r.x), s.x1 = std::max(s.x1, r.x);
      s.y0 = std::min(s.y0, r.y), s.y1 = std::max(s.y1, r.y);
    }
  }
  return s;
}

bool CullBound(const PatchScreenBound& s, const Camera& camera, const DiceOptions& options) {
  if (s.empty || s.inFront == 0) return true;
  if (s.inFront < 8) return false;  // straddles the eye plane: x, y bounds mean nothing
  const double m = options.margin;
  return s.x1 < -m || s.y1 < -m || s.x0 > camera.Width() + m || s.y0 > camera.Height() + m;
}

bool CullPatch(const PatchSet& surface, int patch, const glm::dmat4& worldFromObject,
               const Camera& camera, const DiceOptions& options) {
  return CullBound(BoundPatchOnScreen(surface, patch, worldFromObject, camera, options), camera,
                   options);
}

bool DicePatch(const PatchSet& surface, int object, int patch, const glm::dmat4& worldFromObject,
               const Camera& camera, const DiceOptions& options, DicedPatch* out) {
  *out = DicedPatch{};
  out->object = object;
  out->patch = patch;
  const PatchScreenBound bound =
      BoundPatchOnScreen(surface, patch, worldFromObject, camera, options);
  if (options.cull && CullBound(bound, camera, options)) return false;
  // Trimmed away whole: not diced (whatever options.cull says: this is what the surface is,
  // not a visibility shortcut). Wholly inside: diced and drawn as an untrimmed patch.
  const PatchTrim* trim = surface.Trim(patch);
  if (trim) {
    const TrimRegion grown = trim->ClassifyBox(
        ParamBox{.min = glm::dvec2(-kPatchTrimGrowth), .max = glm::dvec2(1.0 + kPatchTrimGrowth)});
    if (grown == TrimRegion::Out) return false;
    if (trim->ClassifyBox(ParamBox{.min = glm::dvec2(0.0), .max = glm::dvec2(1.0)}) ==
        TrimRegion::In)
      trim = nullptr;
  }
  if (MinimumRatesSuffice(bound, options)) {
    const bool quad = surface.Domain(patch) == PatchDomain::Quad;
    out->edgeRates = {1, 1, 1, quad ? 1 : 0};
    out->innerRates = {1, 1};
  } else {
    ChooseRates(surface, patch, worldFromObject, camera, options, &out->edgeRates,
                &out->innerRates);
  }
  const PatchDomain domain = surface.Domain(patch);
  Tessellation tess = TessellateDomain(domain, out->edgeRates, out->innerRates);

  // Batched evaluation of positions (all dicing needs) in blocks of kEvalBlock points, each
  // projected while still in cache (one grid-sized array would be fresh memory per patch:
  // page faults that cost more than the evaluation).
  constexpr size_t kEvalBlock = 256;
  std::array<glm::dvec3, kEvalBlock> block;
  out->vertices.resize(tess.uv.size());
  float x0 = 1e30f, y0 = 1e30f, x1 = -1e30f, y1 = -1e30f;
  for (size_t k = 0; k < tess.uv.size(); ++k) {
    if (k % kEvalBlock == 0) {
      const size_t n = std::min(kEvalBlock, tess.uv.size() - k);
      surface.EvaluatePositions(patch, std::span(tess.uv).subspan(k, n), std::span(block).first(n));
    }
    const glm::dvec3 r = camera.RasterFromWorld(ToWorld(worldFromObject, block[k % kEvalBlock]));
    DicedVertex& v = out->vertices[k];
    const bool front = r.z > options.nearDepth && std::isfinite(r.x) && std::isfinite(r.y);
    v.x = front ? float(r.x) : 0.0f;
    v.y = front ? float(r.y) : 0.0f;
    v.z = front ? float(r.z) : -1.0f;
    v.u = float(tess.uv[k].x);
    v.v = float(tess.uv[k].y);
    if (front) {
      x0 = std::min(x0, v.x), x1 = std::max(x1, v.x);
      y0 = std::min(y0, v.y), y1 = std::max(y1, v.y);
    }
  }
  out->x0 = x0, out->y0 = y0, out->x1 = x1, out->y1 = y1;
  out->triangles = std::move(tess.triangles);
  if (trim) ClassifyTriangles(*trim, options, out);

  // Chunks of consecutive triangles (the tessellation emits them row by row, so a chunk is a
  // compact strip) with raster bounds over their in-front vertices.
  const uint32_t numTris = uint32_t(out->triangles.size());
  for (uint32_t first = 0; first < numTris; first += kChunkTriangles) {
    MicropolygonChunk c;
    c.first = first;
    c.count = std::min(kChunkTriangles, numTris - first);
    c.x0 = c.y0 = c.z0 = 1e30f;
    c.x1 = c.y1 = c.z1 = -1e30f;
    for (uint32_t t = first; t < first + c.count; ++t) {
      for (uint32_t idx : out->triangles[t]) {
        const DicedVertex& v = out->vertices[idx];
        if (v.z <= 0.0f) continue;
        c.x0 = std::min(c.x0, v.x), c.x1 = std::max(c.x1, v.x);
        c.y0 = std::min(c.y0, v.y), c.y1 = std::max(c.y1, v.y);
        c.z0 = std::min(c.z0, v.z), c.z1 = std::max(c.z1, v.z);
      }
      if (out->trim && out->trimBand[t] >= 0.0f) c.trimmed = true;
    }
    if (c.x0 <= c.x1) out->chunks.push_back(c);
  }
  // Nearest chunk first, so that occlusion culling (rasterizer.h) can skip the patch's own
  // far side behind its near side; stable, so the order is fixed.
  std::stable_sort(
      out->chunks.begin(), out->chunks.end(),
      [](const MicropolygonChunk& a, const MicropolygonChunk& b) { return a.z0 < b.z0; });
  out->z0 = out->chunks.empty() ? 1e30f : out->chunks.front().z0;
  return true;
}

Bounds3 SceneWorldBounds(const Scene& scene) {
  // Each distinct model's bounds once (a PatchSet bounds all its patches on every call; 100,000
  // instances of one model would bound it 100,000 times).
  std::unordered_map<const PatchSet*, Bounds3> modelBounds;
  Bounds3 world;
  for (const SceneObject& obj : scene.objects) {
    const auto [it, added] = modelBounds.try_emplace(obj.surface.get());
    if (added) it->second = obj.surface->Bounds();
    const Bounds3& b = it->second;
    if (b.Empty()) continue;
    for (int k = 0; k < 8; ++k) {
      const glm::dvec3 q((k & 1) ? b.max.x : b.min.x, (k & 2) ? b.max.y : b.min.y,
                         (k & 4) ? b.max.z : b.min.z);
      world.Extend(glm::dvec3(obj.worldFromObject * glm::dvec4(q, 1.0)));
    }
  }
  return world;
}

DiceOptions RenderDiceOptions(const Bounds3& world, const glm::dvec3& eye, double shadingRate,
                              int strata, int filterMargin) {
  DiceOptions dice;
  dice.shadingRate = shadingRate;
  dice.flatness = kFlatnessPerSampleSpacing / std::max(strata, 1);
  dice.trimBand = 2.5 * dice.flatness;
  dice.margin = filterMargin + 1.0;
  const double sceneScale = glm::length(eye - world.Center()) + glm::length(world.Diagonal());
  dice.nearDepth = 1e-6 * std::max(sceneScale, 1e-12);
  return dice;
}

}  // namespace patchlight
