// Test helpers: a whole frame's visibility buffer without tiles, shading or filtering, and the
// world-space ray through a raster point, for tests that check every sample's coverage.
#pragma once

#include "render/camera.h"
#include "render/dicer.h"
#include "render/rasterizer.h"

#include <glm/geometric.hpp>

#include <cstdint>
#include <vector>

namespace patchlight {

// Dices every patch of `surface` and rasterizes them, nearest first, into one buffer covering
// the whole image: the renderer's visibility pass without tiles, shading or filtering.
inline TileSamples RasterizeFrame(const PatchSet& surface, const Camera& camera,
                                  const DiceOptions& dice, int strata, int* culled = nullptr) {
  std::vector<DicedPatch> diced(size_t(surface.NumPatches()));
  int notDiced = 0;
  for (int p = 0; p < surface.NumPatches(); ++p)
    if (!DicePatch(surface, 0, p, glm::dmat4(1.0), camera, dice, &diced[size_t(p)])) ++notDiced;
  if (culled) *culled = notDiced;
  TileSamples ts;
  ts.Reset(
      SampleRegion{
          .x0 = 0, .y0 = 0, .width = camera.Width(), .height = camera.Height(), .strata = strata},
      1);
  for (const uint32_t i : FrontToBack(diced))
    RasterizePatch(diced[i], uint32_t(diced[i].patch), float(dice.nearDepth), ts);
  return ts;
}

// The world-space ray through raster point (x, y) (perspective cameras).
inline glm::dvec3 RayDirection(const Camera& cam, double x, double y) {
  const double s = cam.PixelsPerUnit();
  const glm::dvec3 dirCam((x - 0.5 * cam.Width()) / s, -(y - 0.5 * cam.Height()) / s, -1.0);
  return glm::normalize(glm::dvec3(cam.worldFromCamera() * glm::dvec4(dirCam, 0)));
}

}  // namespace patchlight
