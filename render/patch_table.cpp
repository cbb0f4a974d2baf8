// The patch table: bounds before dicing, bins by bound, dicing on first need, freeing after the
// last tile, and the per-tile merge that keeps eager dicing's draw order.
#include "render/patch_table.h"

#include "surfaces/bezier_patch.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace patchlight {
namespace {

using Clock = std::chrono::steady_clock;

// floor(v / tileSize) as an int, clamped first so that raster coordinates far outside the
// image (points near the eye plane) stay in int's range; the same value as the unclamped
// expression wherever that one is defined.
int TileFloor(float v, int tileSize) {
  return int(std::floor(std::clamp(v / float(tileSize), -1e9f, 1e9f)));
}

// The float just below (above) double d, or d itself when exact: rounding that never moves a
// bound inwards.
float FloatBelow(double d) {
  const float f = float(d);
  return double(f) > d ? std::nextafter(f, -std::numeric_limits<float>::infinity()) : f;
}
float FloatAbove(double d) {
  const float f = float(d);
  return double(f) < d ? std::nextafter(f, std::numeric_limits<float>::infinity()) : f;
}

// Fills `e` from the patch's screen bound. The raster rectangle grows by a pixel and the depth
// range by 1e-6 of its size plus the near limit (which scales with the scene): a diced vertex is
// an interior point of the box whose projection is computed by other additions than the
// corners', so its rounding differs by far less than that, and its float coordinates round by
// under 1e-4 px (x < 2^10) or 1e-7 relative.
void BoundEntry(const PatchScreenBound& b, const Camera& camera, const DiceOptions& dice,
                PatchEntry* e) {
  e->culled = dice.cull && CullBound(b, camera, dice);
  const bool finite = std::isfinite(b.x0) && std::isfinite(b.x1) && std::isfinite(b.y0) &&
                      std::isfinite(b.y1) && std::isfinite(b.zmin) && std::isfinite(b.zmax);
  e->testable = !b.empty && b.inFront == 8 && finite;
  if (e->testable) {
    e->x0 = FloatBelow(b.x0 - 1.0);
    e->y0 = FloatBelow(b.y0 - 1.0);
    e->x1 = FloatAbove(b.x1 + 1.0);
    e->y1 = FloatAbove(b.y1 + 1.0);
  } else {
    e->x0 = e->y0 = -1e30f;
    e->x1 = e->y1 = 1e30f;
  }
  const double pad = 1e-6 * (std::abs(b.zmin) + std::abs(b.zmax)) + dice.nearDepth;
  e->zlo = finite ? FloatBelow(b.zmin - pad) : -std::numeric_limits<float>::infinity();
  e->zhi = finite ? FloatAbove(b.zmax + pad) : std::numeric_limits<float>::infinity();
}

// The bound of a Bézier patch from its control points rather than their box: the patch lies in
// the points' convex hull (weights are positive), depth is affine, and a convex set in front of
// the eye projects into the hull of its points' projections, so this holds every point of the
// patch as the box's corners do, and is tighter (the box's corners lie outside the hull). The
// counts follow PatchScreenBound's use: inFront 8 when every point is in front, 0 when none.
PatchScreenBound BoundHull(const BezierPatch& patch, const glm::dmat4& worldFromObject,
                           const Camera& camera, const DiceOptions& dice) {
  PatchScreenBound s;
  s.empty = false;
  s.x0 = s.y0 = s.zmin = 1e300;
  s.x1 = s.y1 = s.zmax = -1e300;
  int front = 0;
  for (const glm::dvec3& p : patch.Points()) {
    const glm::dvec3 r = camera.RasterFromWorld(glm::dvec3(worldFromObject * glm::dvec4(p, 1.0)));
    s.zmin = std::min(s.zmin, r.z), s.zmax = std::max(s.zmax, r.z);
    if (r.z > dice.nearDepth) {
      ++front;
      s.x0 = std::min(s.x0, r.x), s.x1 = std::max(s.x1, r.x);
      s.y0 = std::min(s.y0, r.y), s.y1 = std::max(s.y1, r.y);
    }
  }
  const int n = int(patch.Points().size());
  s.inFront = front == n ? 8 : front == 0 ? 0 : 1;
  return s;
}

}  // namespace

PatchTable::PatchTable(const Scene& scene, const Camera& camera, const DiceOptions& dice,
                       tbb::task_arena& arena)
    : scene_(scene), camera_(camera), dice_(dice), arena_(arena) {
  std::vector<size_t> first(scene.objects.size() + 1, 0);
  for (size_t o = 0; o < scene.objects.size(); ++o)
    first[o + 1] = first[o] + size_t(scene.objects[o].surface->NumPatches());
  count_ = first.back();
  entries_ = std::make_unique<PatchEntry[]>(count_);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, scene.objects.size()), [&](const auto& r) {
      for (size_t o = r.begin(); o != r.end(); ++o) {
        const SceneObject& obj = scene.objects[o];
        const auto* bezier = dynamic_cast<const BezierPatchSet*>(obj.surface.get());
        for (size_t p = 0; p < first[o + 1] - first[o]; ++p) {
          PatchEntry& e = entries_[first[o] + p];
          e.object = int32_t(o);
          e.patch = int32_t(p);
          BoundEntry(
              bezier ? BoundHull(bezier->Patch(int(p)), obj.worldFromObject, camera, dice)
                     : BoundPatchOnScreen(*obj.surface, int(p), obj.worldFromObject, camera, dice),
              camera, dice, &e);
        }
      }
    });
  });
}

TileBins PatchTable::Bin(int width, int height, int tileSize, int margin,
                         const std::vector<char>& listed, std::vector<PatchTiles>* spans) {
  TileBins t;
  t.tileSize = tileSize;
  t.margin = margin;
  t.tilesX = (width + tileSize - 1) / tileSize;
  t.tilesY = (height + tileSize - 1) / tileSize;
  t.bins.resize(size_t(t.tilesX) * t.tilesY);
  if (spans) spans->assign(count_, PatchTiles{});
  // Nearest bound first, ties by index: a total order, so the sort's result is fixed.
  std::vector<uint32_t> order;
  order.reserve(count_);
  for (uint32_t i = 0; i < count_; ++i)
    if (!entries_[i].culled) order.push_back(i);
  arena_.execute([&] {
    tbb::parallel_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
      const float za = entries_[a].zlo, zb = entries_[b].zlo;
      return za < zb || (za == zb && a < b);
    });
  });
  for (const uint32_t i : order) {
    PatchEntry& e = entries_[i];
    // Tile t's samples cover pixels [t·T − M, (t+1)·T + M).
    const int tx0 = std::max(0, TileFloor(e.x0 - float(margin), tileSize));
    const int ty0 = std::max(0, TileFloor(e.y0 - float(margin), tileSize));
    const int tx1 = std::min(t.tilesX - 1, TileFloor(e.x1 + float(margin), tileSize));
    const int ty1 = std::min(t.tilesY - 1, TileFloor(e.y1 + float(margin), tileSize));
    if (spans) (*spans)[i] = {tx0, ty0, tx1, ty1, 0};
    int pending = 0;
    for (int ty = ty0; ty <= ty1; ++ty)
      for (int tx = tx0; tx <= tx1; ++tx) {
        const size_t k = size_t(ty) * t.tilesX + tx;
        if (!listed[k]) continue;
        t.bins[k].push_back(i);
        ++pending;
      }
    e.pending.store(pending, std::memory_order_relaxed);
  }
  return t;
}

const DicedPatch* PatchTable::Acquire(uint32_t i, DiceCounters* counters,
                                      std::vector<PatchTiles>* spans) {
  PatchEntry& e = entries_[i];
  std::call_once(e.once, [&] {
    const Clock::time_point start = Clock::now();
    auto grid = std::make_unique<DicedPatch>();
    const SceneObject& obj = scene_.objects[size_t(e.object)];
    e.kept =
        DicePatch(*obj.surface, e.object, e.patch, obj.worldFromObject, camera_, dice_, grid.get());
    e.diced = true;
    const int64_t triangles = int64_t(grid->triangles.size());
    counters->micropolygons += triangles;
    ++counters->patches;
    if (spans) (*spans)[i].micropolygons = triangles;
    if (e.kept) {
      e.grid = std::move(grid);
      const int64_t live = live_.fetch_add(1) + 1;
      int64_t peak = peakLive_.load();
      while (live > peak && !peakLive_.compare_exchange_weak(peak, live)) {
      }
    }
    counters->seconds += std::chrono::duration<double>(Clock::now() - start).count();
  });
  return e.kept ? e.grid.get() : nullptr;
}

void PatchTable::Release(uint32_t i) {
  PatchEntry& e = entries_[i];
  // The last tile of the bin: every other tile that may read the grid is done (acq_rel orders
  // their reads before the free).
  if (e.pending.fetch_sub(1, std::memory_order_acq_rel) == 1 && e.grid) {
    e.grid.reset();
    live_.fetch_sub(1);
  }
}

int DrawTile(PatchTable& table, const TileBins& bins, int tx, int ty, bool cull,
             TileSamples& samples, DrawScratch& scratch, DiceCounters* counters,
             std::vector<PatchTiles>* spans, const std::function<void(const DicedPatch&)>& draw) {
  const std::vector<uint32_t>& bin = bins.bins[size_t(ty) * bins.tilesX + tx];
  const float margin = float(bins.margin);
  // Eager dicing's binning test (the tiles a diced patch's vertex bounds reach), as it was.
  auto reaches = [&](const DicedPatch& d) {
    return std::max(0, TileFloor(d.x0 - margin, bins.tileSize)) <= tx &&
           std::max(0, TileFloor(d.y0 - margin, bins.tileSize)) <= ty &&
           std::min(bins.tilesX - 1, TileFloor(d.x1 + margin, bins.tileSize)) >= tx &&
           std::min(bins.tilesY - 1, TileFloor(d.y1 + margin, bins.tileSize)) >= ty;
  };
  // A min-heap of diced patches by (z0, index): eager dicing's FrontToBack order.
  using Ready = DrawScratch::Ready;
  auto later = [](const Ready& a, const Ready& b) {
    return a.z0 > b.z0 || (a.z0 == b.z0 && a.index > b.index);
  };
  std::vector<Ready>& heap = scratch.heap;
  heap.clear();
  int hidden = 0;
  size_t next = 0;
  for (;;) {
    // Every undiced patch with zlo ≤ the nearest diced z0 might come before it (zlo ≤ z0);
    // the others come after it (their z0 ≥ zlo > it).
    while (next < bin.size() && (heap.empty() || table[bin[next]].zlo <= heap.front().z0)) {
      const uint32_t i = bin[next++];
      PatchEntry& e = table[i];
      // The samples hold a prefix of the draw order before this patch (those drawn so far all
      // come before it), so what hides it now hides it at its turn too.
      if (cull && e.testable && PatchHidden(samples, e.x0, e.y0, e.x1, e.y1, e.zlo, e.zhi)) {
        e.hidden.store(true, std::memory_order_relaxed);
        ++hidden;
        continue;
      }
      const DicedPatch* d = table.Acquire(i, counters, spans);
      if (!d || d->chunks.empty() || !reaches(*d)) continue;
      heap.push_back({d->z0, i, d});
      std::push_heap(heap.begin(), heap.end(), later);
    }
    if (heap.empty()) break;
    std::pop_heap(heap.begin(), heap.end(), later);
    const DicedPatch* d = heap.back().patch;
    heap.pop_back();
    draw(*d);
  }
  return hidden;
}

}  // namespace patchlight
