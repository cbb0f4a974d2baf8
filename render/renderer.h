// patchlight — render: the whole pipeline, scene in, data out.
//
//   validate → set up (camera: the scene's, or framed once; lights; filter) → bound every patch
//   on screen before dicing and bin it into the tiles its bound reaches → per tile, in parallel
//   (oneTBB): take the tile's patches nearest first, skip those whose bound the tile's samples
//   already hide, dice the others on first need (rates from projected size; a grid is shared
//   by the tiles it reaches and freed after the last: render/patch_table.h), rasterize samples
//   with a depth test → shade each visible sample at its own (u,v) with the exact normal →
//   filter samples into the tile's pixels.
//
// Render returns data, and what it resolved on the way (the camera and lights it used, stats);
// turning data into a picture is a step after it, in render/post/ (the Error mode's heat map and
// colour bar: render/post/error_map.h). The film's pixels are what the mode computes: colours,
// N as RGB, (u,v), normalized depth, or — Error mode — the filtered angle in degrees.
//
// Principles: pixel centres at +0.5, raster y down; linear float RGBA, premultiplied, alpha =
// coverage; deterministic: the same scene, options and seed give the same image bit for bit,
// whatever the tile size's effect on scheduling and whatever the number of threads (sample
// positions hash (x, y, sample, seed); each tile is computed independently, including a margin
// of samples of the filter radius; dicing a patch depends only on the patch and the camera,
// whichever tile dices it). Memory per tile is bounded; diced grids live while a tile that
// reaches them is in flight; the scene's per-patch bookkeeping (~60 bytes a patch) and the
// output image scale with the whole frame.
//
// Error contract: for impossible options (size, samples, shading rate, an unknown filter or
// render mode) or an invalid scene (an object without a surface, a material index out of
// range) Render returns an empty result (image width 0, false as a bool) and sets *error to
// one line.
#pragma once

#include "render/image.h"
#include "render/options.h"
#include "render/scene/scene.h"
#include "shading/phong.h"

#include <cstdint>
#include <string>
#include <vector>

namespace patchlight {

/// One tile's work (RenderOptions::recordCosts): the wall time of its dice (the patches this
/// tile was the first to need), rasterize, shade and filter steps in the thread that ran it, and
/// that thread's CPU time over them (on a shared machine the wall time also holds the time the
/// thread waited for a core); all 0 for a tile this render did not compute (no patch reaches it, or
/// RenderOptions::nextTile kept it for another process).
struct TileCost {
  double seconds = 0.0;
  double cpuSeconds = 0.0;    ///< 0 where the platform has no per-thread CPU clock
  int64_t samplesShaded = 0;  ///< visible samples shaded, its margin included
  int64_t overlaps = 0;       ///< micropolygons rasterized into it
  double diceSeconds = 0.0;   ///< the part of `seconds` spent dicing
};

/// The tiles one patch's bound (before dicing) reaches, inclusive ranges (tx0 > tx1 when
/// culled or reaching none), and its micropolygons, 0 when no tile diced it
/// (RenderOptions::recordCosts): which ranks may dice it.
struct PatchTiles {
  int tx0 = 0, ty0 = 0, tx1 = -1, ty1 = -1;
  int64_t micropolygons = 0;
};

/// What a render did, for the command line to print. Stage times of the tile stages
/// (dice, raster, shade, filter) are summed over threads; bound and the tile pass are wall
/// times.
struct RenderStats {
  int patches = 0;        ///< patches in the scene
  int patchesCulled = 0;  ///< outside the view (or trimmed away whole)
  /// In view but never diced: every tile its bound reaches already held nearer depths there.
  int patchesHidden = 0;
  int patchesDiced = 0;                  ///< diced by some tile (culled ones included)
  int64_t peakLiveGrids = 0;             ///< most diced grids alive at once
  int64_t micropolygons = 0;             ///< triangles diced
  int64_t micropolygonTileOverlaps = 0;  ///< micropolygon × tile rasterizations
  int64_t samples = 0;                   ///< width × height × samples per pixel
  int64_t samplesShaded = 0;             ///< visible samples shaded (tile margins included)
  int tiles = 0;
  int threads = 0;
  int samplesPerPixel = 0;    ///< after rounding to a square
  double boundSeconds = 0.0;  ///< bounding every patch on screen and binning it into tiles
  double diceSeconds = 0.0;   ///< inside the tile pass (summed over threads)
  double rasterSeconds = 0.0;
  double shadeSeconds = 0.0;
  double filterSeconds = 0.0;
  double tilesSeconds = 0.0;  ///< wall time of the parallel tile pass
  double totalSeconds = 0.0;
  /// Error mode: the largest angle (degrees) between mesh and exact normal over the visible
  /// samples of the image's pixels; 0 in other modes.
  double maxErrorDegrees = 0.0;
  /// Depth mode: the range of visible depths the pixels are normalized to (infinity, −infinity
  /// when nothing is visible); 0 in other modes.
  float depthMin = 0.0f, depthMax = 0.0f;
  int tileSize = 0;                    ///< pixels per tile edge, after the cap on samples per tile
  int tilesX = 0;                      ///< tiles per row; tile t is (t mod tilesX, t div tilesX)
  std::vector<TileCost> tileCosts;     ///< per tile, row-major (RenderOptions::recordCosts)
  std::vector<PatchTiles> patchTiles;  ///< per patch, in scene order (recordCosts)
};

/// What a render returns: the film's pixels and AOVs, and what the render resolved, so that
/// metadata and post-processing use the same camera and lights as the image.
struct RenderResult {
  Image image;  ///< width 0 when the render failed (see the error contract)
  /// The camera used: Scene::camera, or FrameScene's when Scene::autoCamera.
  CameraDesc camera{};
  /// The lights used: Scene::lights, or DefaultLights when it has none and Scene::autoLights.
  std::vector<Light> lights{};
  RenderStats stats{};

  explicit operator bool() const { return image.width > 0; }
};

/// Renders `scene`. See the error contract above.
RenderResult Render(const Scene& scene, const RenderOptions& options, std::string* error);

/// The camera Render uses for a scene with Scene::autoCamera: FramePoints of the scene's
/// surface points (render/scene/framing.h). In the Error mode with a colour bar the model is
/// framed into the middle of the image, clear of the bar's strip at the right
/// (ErrorColorBarStripWidth, render/post/error_map.h) and of a strip as wide at the left, so the
/// bar never covers it and the model stays centred. For programs that lay given camera pieces
/// over the framing.
CameraDesc FrameScene(const Scene& scene, const RenderOptions& options);

/// The Depth mode's normalization, in place: premultiplied raw depth c to
/// (c − α·minDepth)/(maxDepth − minDepth), clamped to [0, α]. Render applies it unless
/// RenderOptions::nextTile renders a share of the tiles; then the caller does, over the range
/// of every share.
void NormalizeDepth(float minDepth, float maxDepth, Image* image);

/// One line describing the settings (mode, size, samples, filter, shading rate, seed), for an
/// image's ImageDescription.
std::string DescribeRender(const RenderOptions& options);

}  // namespace patchlight
