// The pipeline: validate, set up (frame), bound every patch and bin it into tiles, the tile pass
// in parallel (dice what the tile needs, rasterize, shade, filter), then the depth range; the
// heat map is a later step.
#include "render/renderer.h"

#include "render/aov.h"
#include "render/camera.h"
#include "render/dicer.h"
#include "render/film.h"
#include "render/limits.h"
#include "render/patch_table.h"
#include "render/post/error_map.h"  // ErrorColorBarStripWidth: framing clear of the bar
#include "render/rasterizer.h"
#include "render/sample_shading.h"
#include "render/scene/framing.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <glm/geometric.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include <time.h>

namespace patchlight {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// The calling thread's CPU time, seconds (0 without a per-thread CPU clock): the cost map's
// measure of a tile's work that the machine's other load does not inflate.
double ThreadCpuSeconds() {
#if defined(CLOCK_THREAD_CPUTIME_ID)
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
#else
  return 0.0;
#endif
}

bool Validate(const Scene& scene, const RenderOptions& o, std::string* error) {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (o.width < 1 || o.height < 1 || o.width > kMaxImageSide || o.height > kMaxImageSide)
    return fail("image size " + std::to_string(o.width) + "x" + std::to_string(o.height) +
                ": expected 1.." + std::to_string(kMaxImageSide) + " pixels on each side");
  if (o.samplesPerPixel < 1 || o.samplesPerPixel > kMaxSamplesPerPixel)
    return fail("samples per pixel " + std::to_string(o.samplesPerPixel) + ": expected 1.." +
                std::to_string(kMaxSamplesPerPixel));
  if (!(o.shadingRate > 0.0) || !std::isfinite(o.shadingRate))
    return fail("shading rate: expected a positive number of pixels");
  if (o.tileSize < 1) return fail("tile size: expected at least 1 pixel");
  if (o.threads < 0) return fail("threads: expected 0 (all cores) or more");
  if (!std::isfinite(o.filterWidth) || o.filterWidth < 0.0f)
    return fail("filter width: expected 0 (the filter's own) or a positive number of pixels");
  if (!(o.maxErrorDegrees >= 0.0) || !std::isfinite(o.maxErrorDegrees))
    return fail("max error: expected 0 (the largest visible) or a positive number of degrees");
  if (o.region) {
    const PixelRegion& r = *o.region;
    if (r.x0 < 0 || r.y0 < 0 || r.x1 > o.width || r.y1 > o.height || r.x1 <= r.x0 || r.y1 <= r.y0)
      return fail("region " + std::to_string(r.x0) + "," + std::to_string(r.y0) + "," +
                  std::to_string(r.x1) + "," + std::to_string(r.y1) +
                  ": expected X0,Y0,X1,Y1 with 0 <= X0 < X1 <= " + std::to_string(o.width) +
                  " and 0 <= Y0 < Y1 <= " + std::to_string(o.height));
  }
  if (scene.materials.empty()) return fail("scene has no materials");
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const SceneObject& obj = scene.objects[i];
    if (!obj.surface) return fail("object " + std::to_string(i) + " has no surface");
    if (obj.material < 0 || size_t(obj.material) >= scene.materials.size())
      return fail("object " + std::to_string(i) + ": material index " +
                  std::to_string(obj.material) + " out of range (" +
                  std::to_string(scene.materials.size()) + " materials)");
  }
  return ShadingModeSupported(o.mode, error) && AovsSupported(o, error);
}

// Per-thread buffers, reused from tile to tile.
struct TileWorkspace {
  TileSamples samples;
  ShadingScratch scratch;
  FilmScratch film;
  std::vector<glm::vec3> colour;
  std::vector<const DicedPatch*> patches;
  AovScratch aov;
  DrawScratch draw;
  DiceCounters dice;
  double raster = 0.0, shade = 0.0, filter = 0.0;
  int64_t overlaps = 0, shaded = 0;
  float minDepth = std::numeric_limits<float>::infinity();
  float maxDepth = -std::numeric_limits<float>::infinity();
};

}  // namespace

std::string DescribeRender(const RenderOptions& o) {
  std::ostringstream s;
  const int strata = o.Strata();
  s << "patchlight render: mode " << RenderModeName(o.mode) << ", " << o.width << "x" << o.height
    << ", " << strata * strata << " samples/pixel, filter " << o.filter;
  if (o.filterWidth > 0.0f) s << " width " << o.filterWidth;
  s << ", shading rate " << o.shadingRate << " px, shaded per "
    << (ShadesPerPixel(o.mode, o.shade) ? "pixel" : "sample");
  if (o.exactHits && (o.mode == RenderMode::Phong || o.mode == RenderMode::Normals))
    s << ", exact hits";
  s << ", seed " << o.seed;
  if (ModeShadesMesh(o.mode)) {
    const auto external = std::find_if(o.externalMeshes.begin(), o.externalMeshes.end(),
                                       [](const auto& m) { return m != nullptr; });
    if (external != o.externalMeshes.end())
      s << ", mesh normals " << (*external)->Label();
    else
      s << ", mesh normals " << NormalMethodName(o.meshNormals) << " at level " << o.meshLevel;
  }
  return s.str();
}

CameraDesc FrameScene(const Scene& scene, const RenderOptions& o) {
  // The Error mode's colour bar takes a strip at the right: frame into the middle, between it
  // and a strip as wide at the left. With the same vertical field of view, a point inside the
  // view of aspect (W − 2S)/H lands within (W − 2S)/2 pixels of the image's centre column.
  const int strip = o.mode == RenderMode::Error && o.errorColorBar
                        ? ErrorColorBarStripWidth(o.width, o.height)
                        : 0;
  return FrameSceneSurfaces(scene, double(o.width - 2 * strip) / o.height);
}

namespace {

// What the render resolved before dicing: the camera, lights, filter and sampling.
struct Setup {
  CameraDesc cameraDesc;
  std::optional<Camera> camera;
  std::vector<Light> lights;
  ShadingSetup shading;
  FilterTable filter;
  int strata = 1;  // per pixel edge
  int margin = 0;  // filter margin, pixels
  DiceOptions dice;
  float nearDepth = 0.0f;
};

bool SetUp(const Scene& scene, const RenderOptions& options, Setup* s, std::string* error) {
  if (!FilterTable::Create(options.filter, options.filterWidth, &s->filter, error)) return false;
  const int width = options.width, height = options.height;
  const Bounds3 bounds = SceneWorldBounds(scene);
  s->cameraDesc = scene.autoCamera ? FrameScene(scene, options) : scene.camera;
  s->camera.emplace(s->cameraDesc, width, height);
  s->lights = scene.lights;
  if (s->lights.empty() && scene.autoLights) s->lights = DefaultLights(s->cameraDesc, bounds);
  if (!MakeShadingSetup(scene, *s->camera, options, s->lights, &s->shading, error)) return false;

  s->strata = options.Strata();
  s->margin = s->filter.Margin();
  s->dice = RenderDiceOptions(bounds, s->cameraDesc.eye, options.shadingRate, s->strata, s->margin);
  s->nearDepth = float(s->dice.nearDepth);
  return true;
}

// The tile grid, bins still empty (PatchTable::Bin fills them). Memory per tile stays bounded
// whatever tileSize asks for: at most kMaxTileSamples samples (≈ 20 MB of buffers per thread);
// images do not depend on the tile size.
TileBins TileGrid(const Setup& s, const RenderOptions& options) {
  constexpr int kMaxTileSamples = 1 << 18;
  const int width = options.width, height = options.height, margin = s.margin;
  const int maxTile =
      std::max(8, int(std::sqrt(double(kMaxTileSamples) / (s.strata * s.strata))) - 2 * margin);
  TileBins t;
  t.tileSize = std::min({options.tileSize, std::max(width, height), maxTile});
  t.tilesX = (width + t.tileSize - 1) / t.tileSize;
  t.tilesY = (height + t.tileSize - 1) / t.tileSize;
  t.margin = margin;
  return t;
}

// The smallest and largest value the shading pass saw over visible samples: depth in the
// Depth mode, the angle in the Error mode (ShadeSamples).
struct ValueRange {
  float min = std::numeric_limits<float>::infinity();
  float max = -std::numeric_limits<float>::infinity();
};

// The pixels a render writes: options.region, or the whole frame.
PixelRegion OutputRegion(const RenderOptions& options) {
  return options.region.value_or(PixelRegion{0, 0, options.width, options.height});
}

// Whether the pixels depend on a value range over the whole frame's visible samples (Depth
// normalizes to it; Error's colour scale tops at it unless --max-error fixes the scale): then
// a region still rasterizes and shades every tile of the frame for that range, and filters
// only its own.
bool NeedsFrameRange(const RenderOptions& options) {
  return options.mode == RenderMode::Depth ||
         (options.mode == RenderMode::Error && options.maxErrorDegrees == 0.0);
}

// The tiles of the frame's grid the pass computes: those meeting the output region, or every
// tile when the pixels need the whole frame's range (NeedsFrameRange). The grid itself is the
// frame's whatever the region, so each pixel sees the same samples and patches.
std::vector<int> TilesToRender(const RenderOptions& options, const TileBins& tiles) {
  const PixelRegion out = OutputRegion(options);
  const bool all = NeedsFrameRange(options);
  std::vector<int> list;
  for (int ty = 0; ty < tiles.tilesY; ++ty)
    for (int tx = 0; tx < tiles.tilesX; ++tx) {
      const int x0 = tx * tiles.tileSize, y0 = ty * tiles.tileSize;
      const bool meets = x0 < out.x1 && x0 + tiles.tileSize > out.x0 && y0 < out.y1 &&
                         y0 + tiles.tileSize > out.y0;
      if (meets || all) list.push_back(ty * tiles.tilesX + tx);
    }
  return list;
}

// Rasterize, shade and filter every tile in parallel into `image` (allocated here, AOVs too):
// the tiles TilesToRender lists, each filtering only its pixels inside the output region.
ValueRange TilePass(const Scene& scene, const RenderOptions& options, const Setup& s,
                    PatchTable& table, const TileBins& tiles, const std::vector<int>& tileList,
                    tbb::task_arena& arena, Image* imageOut, RenderStats* stats) {
  const int width = options.width, height = options.height, margin = s.margin;
  const int tileSize = tiles.tileSize, tilesX = tiles.tilesX;
  const PixelRegion out = OutputRegion(options);
  Image& image = *imageOut;
  image.width = out.Width();
  image.height = out.Height();
  if (options.region) {
    image.x = out.x0;
    image.y = out.y0;
    image.fullWidth = width;
    image.fullHeight = height;
  }
  const size_t pixels = size_t(image.width) * image.height;
  // Zero, and untouched until the tiles write it (render/pixel_allocator.h).
  image.rgba = PixelBuffer(pixels * 4);
  const AovSetup aovSetup = MakeAovSetup(scene, options, s.shading, &image);
  const int tileCount = int(tileList.size());
  tbb::enumerable_thread_specific<TileWorkspace> workspaces;
  std::atomic<int> tilesDone{0};
  if (options.recordCosts) stats->tileCosts.assign(size_t(tilesX) * tiles.tilesY, TileCost{});
  const Clock::time_point tTiles = Clock::now();
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, tileCount, 1), [&](const auto& range) {
      TileWorkspace& ws = workspaces.local();
      for (int k = range.begin(); k != range.end(); ++k) {
        // A share of the listed tiles (RenderOptions::nextTile): each slot computes the source's
        // next tile, if it has one left; as many slots as tiles.
        const int i = options.nextTile ? options.nextTile(tileCount) : k;
        if (i < 0 || i >= tileCount) continue;
        const int t = tileList[size_t(i)];
        const int tx = t % tilesX, ty = t / tilesX;
        const int x0 = tx * tileSize, y0 = ty * tileSize;
        const int x1 = std::min(width, x0 + tileSize), y1 = std::min(height, y0 + tileSize);
        SampleRegion region;
        region.x0 = x0 - margin;
        region.y0 = y0 - margin;
        region.width = (x1 - x0) + 2 * margin;
        region.height = (y1 - y0) + 2 * margin;
        region.strata = s.strata;

        // The tile's pixels inside the output region (empty for a tile computed only for the
        // frame's range).
        const int ox0 = std::max(x0, out.x0), oy0 = std::max(y0, out.y0);
        const int ox1 = std::min(x1, out.x1), oy1 = std::min(y1, out.y1);
        const bool owns = ox0 < ox1 && oy0 < oy1;
        const std::vector<uint32_t>& bin = tiles.bins[t];
        // No patch reaches this tile: its pixels stay background (0), unless AOVs need their
        // no-hit values written.
        if (bin.empty() && options.aovs.empty()) {
          if (owns && options.tileDone) options.tileDone({t, ox0, oy0, ox1, oy1});
          if (options.progress) options.progress(++tilesDone, tileCount);
          continue;
        }
        const Clock::time_point a = Clock::now();
        const double cpuA = options.recordCosts ? ThreadCpuSeconds() : 0.0;
        ws.samples.Reset(region, options.seed, options.mode == RenderMode::Wireframe);
        ws.samples.occlusionCulling = s.dice.cull;
        ws.patches.clear();
        int64_t overlaps = 0;
        // The bin's patches, diced as they are needed, nearest first; the tile's patch list
        // (the samples' ids) holds those drawn, in draw order.
        const double diceBefore = ws.dice.seconds;
        DrawTile(table, tiles, tx, ty, s.dice.cull, ws.samples, ws.draw, &ws.dice,
                 options.recordCosts ? &stats->patchTiles : nullptr, [&](const DicedPatch& d) {
                   const uint32_t id = uint32_t(ws.patches.size());
                   ws.patches.push_back(&d);
                   overlaps += RasterizePatch(d, id, s.nearDepth, ws.samples);
                 });
        const double diced = ws.dice.seconds - diceBefore;
        const Clock::time_point b = Clock::now();
        const int64_t shaded = ShadeSamples(ws.samples, ws.patches, s.shading, ws.scratch,
                                            ws.colour, x0, y0, x1, y1, &ws.minDepth, &ws.maxDepth);
        // AOVs (render/aov.h): one representative sample per pixel; counted as shading.
        if (owns)
          WriteTileAovs(ws.samples, ws.patches, aovSetup, ws.aov, ox0, oy0, ox1, oy1, &image);
        const Clock::time_point c = Clock::now();
        if (owns)
          ResolvePixels(ws.samples, ws.colour, s.filter, ox0, oy0, ox1, oy1, ws.film, &image);
        const Clock::time_point d = Clock::now();
        if (options.recordCosts)
          stats->tileCosts[t] = {Seconds(a, d), ThreadCpuSeconds() - cpuA, shaded, overlaps, diced};
        // Done with the bin: the last tile of a patch's bin frees its grid.
        for (const uint32_t i : bin) table.Release(i);
        ws.overlaps += overlaps;
        ws.shaded += shaded;
        ws.raster += Seconds(a, b) - diced;
        ws.shade += Seconds(b, c);
        ws.filter += Seconds(c, d);
        if (owns && options.tileDone) options.tileDone({t, ox0, oy0, ox1, oy1});
        if (options.progress) options.progress(++tilesDone, tileCount);
      }
    });
  });
  stats->tilesSeconds = Seconds(tTiles, Clock::now());

  ValueRange range;
  for (const TileWorkspace& ws : workspaces) {
    stats->rasterSeconds += ws.raster;
    stats->shadeSeconds += ws.shade;
    stats->filterSeconds += ws.filter;
    stats->micropolygonTileOverlaps += ws.overlaps;
    stats->samplesShaded += ws.shaded;
    stats->diceSeconds += ws.dice.seconds;
    stats->micropolygons += ws.dice.micropolygons;
    stats->patchesDiced += ws.dice.patches;
    range.min = std::min(range.min, ws.minDepth);
    range.max = std::max(range.max, ws.maxDepth);
  }
  return range;
}

}  // namespace

// Depth: the film filtered raw depth·coverage; the map d → (d − dmin)/(dmax − dmin) is affine,
// so applying it to premultiplied pixels is exact: c' = (c − α·dmin)/(dmax − dmin). It stays in
// Render (the mode is "depth normalized to the visible range", and only the tile pass sees
// every visible sample's depth); the raw depth is the Z AOV.
void NormalizeDepth(float minDepth, float maxDepth, Image* image) {
  const float range = maxDepth > minDepth ? maxDepth - minDepth : 0.0f;
  const float inv = range > 0.0f ? 1.0f / range : 0.0f;
  for (size_t p = 0; p < image->rgba.size(); p += 4) {
    float* px = &image->rgba[p];
    const float alpha = px[3];
    for (int c = 0; c < 3; ++c) {
      const float v = range > 0.0f ? (px[c] - alpha * minDepth) * inv : 0.0f;
      px[c] = std::clamp(v, 0.0f, std::max(alpha, 0.0f));
    }
  }
}

RenderResult Render(const Scene& scene, const RenderOptions& options, std::string* error) {
  const Clock::time_point tStart = Clock::now();
  if (!Validate(scene, options, error)) return RenderResult{};
  // Every parallel step on options.threads, the framing's evaluation in SetUp too.
  tbb::task_arena arena(options.threads > 0 ? options.threads : tbb::task_arena::automatic);
  Setup setup;
  bool setUp = false;
  arena.execute([&] { setUp = SetUp(scene, options, &setup, error); });
  if (!setUp) return RenderResult{};

  RenderResult result;
  RenderStats& stats = result.stats;
  stats.threads = arena.max_concurrency();
  stats.samplesPerPixel = setup.strata * setup.strata;

  // Bound and bin every patch; the tile pass dices them as its tiles need them.
  const Clock::time_point tBound = Clock::now();
  PatchTable table(scene, *setup.camera, setup.dice, arena);
  const TileBins grid = TileGrid(setup, options);
  const std::vector<int> tileList = TilesToRender(options, grid);
  std::vector<char> listed(size_t(grid.tilesX) * grid.tilesY, 0);
  for (const int t : tileList) listed[size_t(t)] = 1;
  const TileBins tiles = table.Bin(options.width, options.height, grid.tileSize, grid.margin,
                                   listed, options.recordCosts ? &stats.patchTiles : nullptr);
  stats.patches = int(table.Size());
  stats.boundSeconds = Seconds(tBound, Clock::now());
  stats.tiles = tiles.tilesX * tiles.tilesY;
  stats.tileSize = tiles.tileSize;
  stats.tilesX = tiles.tilesX;
  const ValueRange range =
      TilePass(scene, options, setup, table, tiles, tileList, arena, &result.image, &stats);
  for (uint32_t i = 0; i < table.Size(); ++i) {
    const PatchEntry& e = table[i];
    if (e.culled || (e.diced && !e.kept)) ++stats.patchesCulled;
    if (!e.diced && e.hidden.load(std::memory_order_relaxed)) ++stats.patchesHidden;
  }
  stats.peakLiveGrids = table.PeakLiveGrids();

  if (options.mode == RenderMode::Depth) {
    stats.depthMin = range.min;
    stats.depthMax = range.max;
    if (!options.nextTile) NormalizeDepth(range.min, range.max, &result.image);
  }
  // Error: the pixels keep the filtered angle·coverage (data); render/post/error_map.h colours
  // them over [0, this maximum] (or a fixed one).
  if (options.mode == RenderMode::Error)
    stats.maxErrorDegrees = std::isfinite(range.max) ? std::max(0.0f, range.max) : 0.0;

  result.camera = setup.cameraDesc;
  result.lights = std::move(setup.lights);
  stats.samples = int64_t(result.image.width) * result.image.height * setup.strata * setup.strata;
  stats.totalSeconds = Seconds(tStart, Clock::now());
  return result;
}

}  // namespace patchlight
