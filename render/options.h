// patchlight — render: how to render, as one aggregate of plain values with their defaults.
#pragma once

#include "render/limits.h"
#include "surfaces/mesh_normal_source.h"
#include "surfaces/mesh_normals.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace patchlight {

/// What a render shows: the lecture notes' steps, then the data views.
enum class RenderMode {
  Phong,      ///< lighting with the exact normal (the default; RenderOptions::shade says where)
  PhongMesh,  ///< per-sample lighting with interpolated mesh-derived vertex normals
  Gouraud,    ///< lighting at grid vertices, interpolated
  Facet,      ///< each mesh triangle lit with its own face normal
  Flat,       ///< constant colour fill
  Wireframe,  ///< patch boundaries and isoparametric lines
  Normals,    ///< N as RGB: 0.5 + 0.5·N
  UV,         ///< (u, v, 0)
  Depth,      ///< camera-space depth, normalized to the visible range
  Patch,      ///< a distinct colour per patch
  /// The angle between the mesh-derived normal (RenderOptions::meshNormals at meshLevel) and
  /// the exact normal, degrees, through a perceptual colour map, with a colour bar.
  Error,
};

/// Every mode's name, in RenderMode order: the one table behind the command line's --mode,
/// scene files' "mode", the help text and an image's description and metadata.
inline constexpr std::array<std::string_view, 11> kRenderModeNames = {
    "phong",   "phong-mesh", "gouraud", "facet", "flat", "wireframe",
    "normals", "uv",         "depth",   "patch", "error"};
static_assert(kRenderModeNames.size() == size_t(RenderMode::Error) + 1,
              "one name per RenderMode, in enum order");

/// Every mode name, in RenderMode order (for --help and messages).
inline std::span<const std::string_view> RenderModeNames() {
  return kRenderModeNames;
}
/// The name of `mode`.
inline std::string_view RenderModeName(RenderMode mode) {
  return size_t(mode) < kRenderModeNames.size() ? kRenderModeNames[size_t(mode)] : "unknown";
}
/// The render mode called `name` ("phong", "phong-mesh", ...; exact, lower case), or nullopt.
inline std::optional<RenderMode> ParseRenderMode(std::string_view name) {
  for (size_t i = 0; i < kRenderModeNames.size(); ++i)
    if (kRenderModeNames[i] == name) return RenderMode(i);
  return std::nullopt;
}

/// How often the shading pass evaluates the surface and the lights.
enum class ShadeFrequency {
  /// Once per pixel and visible patch, at the mean (u,v) of the patch's covered samples in that
  /// pixel (what multisampling does); every one of those samples takes that colour.
  PerPixel,
  /// Once per sample, at the sample's own (u,v), the default: every visible sample lit with the
  /// exact normal there. Batched (render/shading_points.h), it costs at most 1.25× PerPixel
  /// (docs/performance.md); PerPixel agrees with it within the bounds tests/render_test.cpp
  /// states.
  PerSample,
};

/// Per-pixel data channels written next to RGBA into an EXR (render/aov.h says what each
/// holds, and the rule that picks one representative sample per pixel).
enum class Aov { Z, N, P, UV, Patch, Error };

/// Pixels x ∈ [x0, x1), y ∈ [y0, y1) of the frame (pbrt-v4's pixel bounds: max exclusive, so
/// regions that share an edge value abut with neither gap nor overlap).
struct PixelRegion {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  int Width() const { return x1 - x0; }
  int Height() const { return y1 - y0; }
  bool operator==(const PixelRegion&) const = default;
};

/// A tile of the render's grid: pixels x in [x0, x1), y in [y0, y1); index = ty·tilesX + tx.
struct TileRect {
  int index = 0;
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

struct RenderOptions {
  RenderMode mode = RenderMode::Phong;
  int width = 1920;  ///< 1..kMaxImageSide (render/limits.h), as is height
  int height = 1080;
  int samplesPerPixel = 16;  ///< 1..kMaxSamplesPerPixel, rounded to a square number of strata
  uint32_t seed = 0;         ///< seeds the sample jitter: same seed, same image
  std::string filter = "gaussian";  ///< a render/filters.h name (OpenImageIO 2.4's Filter2D family)
  float filterWidth = 0.0f;         ///< pixels; 0 means the filter's recommended width
  double shadingRate = 4.0;         ///< longest micropolygon edge, pixels (see DiceOptions)
  int tileSize = 32;  ///< pixels per tile edge (capped so that a tile holds ≤ 2^18 samples)
  int threads = 0;    ///< 0: all cores
  /// Fill RenderStats::tileCosts and patchTiles (bench/tile_costs.cpp: the cost map that the
  /// scaling figures are computed from). Off: they stay empty.
  bool recordCosts = false;
  ShadeFrequency shade = ShadeFrequency::PerSample;
  /// Phong and Normals modes: move each shading point's (u,v) by Newton steps onto the surface
  /// point that projects exactly onto its samples' (mean) position (render/exact_hits.h).
  bool exactHits = false;
  /// The mesh modes (facet, gouraud, phong-mesh, error) shade from a NormalMesh of each object:
  /// meshLevel × meshLevel cells per patch, vertex normals by meshNormals. Visibility still
  /// comes from the fine dicing; only the normal (or Gouraud's colour) comes from the mesh.
  NormalMethod meshNormals = NormalMethod::Area;
  int meshLevel = 8;  ///< 1..kMaxRenderMeshLevel
  /// Per object (by index; missing or null: none), a mesh that replaces the NormalMesh in the
  /// facet, phong-mesh and error modes, e.g. OpenCASCADE's own mesh of a CAD file
  /// (surfaces/cad_mesh.h); meshNormals and meshLevel do not apply to such an object.
  std::vector<std::shared_ptr<const MeshNormalSource>> externalMeshes{};
  /// Error mode: the colour map spans [0, maxErrorDegrees]; 0 means the largest visible error.
  double maxErrorDegrees = 0.0;
  bool errorLogScale = false;  ///< Error mode: a logarithmic colour scale (3 decades)
  bool errorColorBar = true;   ///< Error mode: draw the labelled colour bar into the image
  /// Called after each finished tile with (tiles done, tiles in all), from the worker threads
  /// (at the same time from several: it must be thread-safe, and quick). Empty: not called.
  std::function<void(int done, int total)> progress{};
  /// A share of the tiles only (a frame rendered by several processes): called from the worker
  /// threads (at the same time from several: thread-safe) with the number of tiles to compute
  /// (those meeting the region, or every tile), it returns the position in that list of the
  /// next tile this render computes, or -1 when it has none left. Tiles never
  /// returned keep 0 pixels and no-hit AOVs, and the Depth mode is left unnormalized
  /// (NormalizeDepth over every share's RenderStats::depthMin/depthMax, render/renderer.h).
  /// Empty: every tile.
  std::function<int(int tiles)> nextTile{};
  /// Called from the worker threads after each tile computed, once its pixels and AOVs are in
  /// the image (thread-safe, as progress), with the tile's pixels inside the region, in frame
  /// coordinates; not called for a tile computed only for the frame's value range. Empty: not
  /// called.
  std::function<void(const TileRect& tile)> tileDone{};
  /// AOVs to compute (Image::aovChannels), in this order; empty: none.
  std::vector<Aov> aovs{};
  /// Render only these pixels of the width × height frame (non-empty, inside it); the image
  /// returned is the region, with its offset and the frame's size (Image::x, fullWidth). Its
  /// pixels equal the frame's, bit for bit: camera, dicing, culling, tiles and filter margins
  /// are the whole frame's. Unset: the whole frame.
  std::optional<PixelRegion> region{};

  /// Strata per pixel edge: samplesPerPixel rounded to the nearest square, strata² samples.
  int Strata() const { return std::max(1, int(std::lround(std::sqrt(double(samplesPerPixel))))); }
};

}  // namespace patchlight
