// patchlight — render: the image a render returns.
//
// Linear float RGB, premultiplied by alpha; alpha is coverage; rows top to bottom. An image may
// be a region of a larger frame (render --region, docs/outputs.md): then (x, y) is its top-left
// pixel in the frame and fullWidth × fullHeight the frame's size, the data window and display
// window of OpenEXR.
#pragma once

#include "render/pixel_allocator.h"

#include <cstddef>
#include <string>
#include <vector>

namespace patchlight {

/// Floats of an image (render/pixel_allocator.h).
using PixelBuffer = std::vector<float, PixelAllocator<float>>;

/// A linear float RGBA image, premultiplied by alpha (alpha = coverage), rows top to bottom.
struct Image {
  int width = 0;
  int height = 0;
  /// width·height·4. Its allocator (render/pixel_allocator.h) leaves a fresh buffer's pages
  /// untouched: sized, it reads 0 and costs nothing until written.
  PixelBuffer rgba;
  /// AOV channel names (render/aov.h), empty unless RenderOptions::aovs asked for some.
  std::vector<std::string> aovChannels{};
  /// AOV values, interleaved per pixel: aov[(y·width + x)·aovChannels.size() + c].
  std::vector<float> aov{};

  /// The frame this image is a region of: its top-left pixel (x, y) in the frame, and the
  /// frame's size; fullWidth/fullHeight 0 mean the image is the whole frame.
  int x = 0, y = 0;
  int fullWidth = 0, fullHeight = 0;

  /// The pixel at (px, py) of this image, (0, 0) its top-left corner whatever (x, y).
  float* Pixel(int px, int py) { return &rgba[(size_t(py) * width + px) * 4]; }
  const float* Pixel(int px, int py) const { return &rgba[(size_t(py) * width + px) * 4]; }
  /// The index (row-major, in pixels) of frame pixel (fx, fy), which must lie in the region.
  size_t FrameIndex(int fx, int fy) const { return size_t(fy - y) * width + size_t(fx - x); }
  int FrameWidth() const { return fullWidth > 0 ? fullWidth : width; }
  int FrameHeight() const { return fullHeight > 0 ? fullHeight : height; }
  /// True when the image is not the whole frame (an offset or a larger frame).
  bool IsRegion() const {
    return x != 0 || y != 0 || FrameWidth() != width || FrameHeight() != height;
  }
};

}  // namespace patchlight
