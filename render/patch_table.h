// patchlight — render: the scene's patches between bounding and the tile pass, REYES style.
//
// Every patch is bounded on screen before it is diced (a Bézier patch by its projected control
// points, whose hull holds it; others by BoundPatchOnScreen, their PatchBounds box) and binned by
// that bound into the tiles it may reach, nearest bound first. A tile then takes its patches in the
// draw order eager dicing had (nearest DicedPatch::z0 first, ties by scene index), dicing each only
// when the tile needs it: a patch whose bound is hidden behind the depths the tile already holds
// (PatchHidden) is skipped undiced, and one diced by an earlier tile is shared. A grid is freed
// when the last tile of its bin is done.
//
// Exactness: dicing a patch depends only on the patch and the camera, so a grid is the same
// bytes whichever tile or thread dices it; a skipped patch would have written no sample
// (rasterizer.h); and the merge below draws the remaining patches in exactly the eager order,
// so the visibility buffer (depth, (u,v), the patch behind each sample) is bit for bit the one
// of dicing everything up front and drawing it with culling off.
//
// Memory: per patch one PatchEntry (56 bytes on Linux) and 4 bytes per tile its bound reaches;
// grids only while a tile that reaches them is in flight (or, with RenderOptions::nextTile, until
// the render ends: tiles another process computes never release theirs).
//
// Threading: Acquire and Release may be called from any number of threads at once.
#pragma once

#include "render/camera.h"
#include "render/dicer.h"
#include "render/rasterizer.h"
#include "render/renderer.h"
#include "render/scene/scene.h"

#include <tbb/task_arena.h>

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <vector>

namespace patchlight {

/// One patch of the scene, before and while it is diced.
struct PatchEntry {
  int32_t object = 0, patch = 0;
  /// Raster bounds of every vertex the patch can have, grown by a pixel; the whole frame when
  /// the bound straddles the eye plane.
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  /// Bounds of every vertex depth the patch can have, as floats (zlo ≤ DicedPatch::z0).
  float zlo = 0, zhi = 0;
  std::atomic<int32_t> pending{0};   ///< tiles listed to compute whose bins hold it, not done
  std::once_flag once;               ///< dices it
  std::unique_ptr<DicedPatch> grid;  ///< null before dicing and after the last Release
  bool culled = false;               ///< CullPatch: out of the view, never diced
  bool testable = false;  ///< the whole bound in front of the eye: the hidden test applies
  bool diced = false;     ///< some tile diced it (set once, under `once`)
  bool kept = false;      ///< DicePatch's answer (false: trimmed away whole)
  std::atomic<bool> hidden{false};  ///< some tile skipped it as hidden
};

/// The image cut into tiles, and per tile the patches whose bounds may reach its samples,
/// nearest bound first (zlo, then index).
struct TileBins {
  int tileSize = 0, tilesX = 0, tilesY = 0, margin = 0;
  std::vector<std::vector<uint32_t>> bins;  // tile ty·tilesX + tx
};

/// What dicing in one thread cost.
struct DiceCounters {
  double seconds = 0.0;
  int64_t micropolygons = 0;
  int patches = 0;  ///< diced (kept or not)
};

class PatchTable {
 public:
  /// Bounds every patch of `scene` (in parallel, in `arena`); culls those out of view when
  /// dice.cull is set.
  PatchTable(const Scene& scene, const Camera& camera, const DiceOptions& dice,
             tbb::task_arena& arena);
  PatchTable(const PatchTable&) = delete;
  PatchTable& operator=(const PatchTable&) = delete;

  size_t Size() const { return count_; }
  PatchEntry& operator[](uint32_t i) { return entries_[i]; }
  const PatchEntry& operator[](uint32_t i) const { return entries_[i]; }

  /// Bins the patches into the tiles of a tileSize grid whose samples reach `margin` pixels
  /// past each tile; only tiles with listed[t] hold bins (and count in PatchEntry::pending).
  /// `spans` (when not null) gets each patch's range of tiles by its bound, listed or not
  /// (tx0 > tx1 when culled).
  TileBins Bin(int width, int height, int tileSize, int margin, const std::vector<char>& listed,
               std::vector<PatchTiles>* spans);

  /// The diced patch, dicing it on the first call (once, whatever the threads); nullptr when
  /// DicePatch dropped it. `counters` gains the cost when this call diced it; `spans` (when
  /// not null) gets its micropolygons at index i.
  const DicedPatch* Acquire(uint32_t i, DiceCounters* counters, std::vector<PatchTiles>* spans);
  /// One tile of the patch's bin is done with it; the last frees its grid.
  void Release(uint32_t i);

  /// Most grids alive at once so far.
  int64_t PeakLiveGrids() const { return peakLive_.load(); }

 private:
  const Scene& scene_;
  const Camera& camera_;
  const DiceOptions& dice_;
  tbb::task_arena& arena_;
  size_t count_ = 0;
  std::unique_ptr<PatchEntry[]> entries_;
  std::atomic<int64_t> live_{0}, peakLive_{0};
};

/// Scratch of one thread for DrawTile.
struct DrawScratch {
  struct Ready {
    float z0;
    uint32_t index;
    const DicedPatch* patch;
  };
  std::vector<Ready> heap;
};

/// The patches of tile (tx, ty), bin `bin`, in eager dicing's draw order (nearest
/// DicedPatch::z0 first, ties by index), each passed to draw(patch) once it is the nearest left:
/// a patch is taken from the bin (nearest bound first) and diced while its bound's zlo is no
/// farther than the nearest diced one's z0, so none that comes earlier is still undiced. With
/// `cull`, a patch whose bound `samples` hides (PatchHidden) is skipped undiced. Only patches
/// whose diced bounds reach the tile (the eager binning's test) are drawn. Returns the patches
/// skipped as hidden.
int DrawTile(PatchTable& table, const TileBins& bins, int tx, int ty, bool cull,
             TileSamples& samples, DrawScratch& scratch, DiceCounters* counters,
             std::vector<PatchTiles>* spans, const std::function<void(const DicedPatch&)>& draw);

}  // namespace patchlight
