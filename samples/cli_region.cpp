// The error heat map of a region: colours per pixel, then the frame's colour bar clipped to it.
#include "samples/cli_region.h"

#include "render/post/error_map.h"

#include <algorithm>

namespace patchlight {

bool ColourErrorImage(const RenderOptions& options, RenderResult* result, std::string* error) {
  Image& image = result->image;
  if (!image.IsRegion()) return ColourErrorRender(options, result, error);
  // The colours are per pixel: the same in a region as in the frame, over the same scale
  // (Render's maximum is the frame's unless --max-error fixes the scale).
  const ErrorScale scale =
      MakeErrorScale(result->stats.maxErrorDegrees, options.maxErrorDegrees, options.errorLogScale);
  ApplyErrorMap(image, scale);
  if (!options.errorColorBar) return true;
  const std::vector<std::string> caption = ErrorCaption(options);
  const PixelRect panel =
      ErrorColorBarPanel(image.FrameWidth(), image.FrameHeight(), caption.size());
  const PixelRegion r = RegionOf(image);
  if (panel.Empty() || panel.x1 <= r.x0 || panel.x0 >= r.x1 || panel.y1 <= r.y0 || panel.y0 >= r.y1)
    return true;
  // The bar is laid out for the frame's size and drawn over the pixels under it: draw it into
  // a frame-sized copy of the region's colours (RGBA only) and take the region back.
  Image frame;
  frame.width = image.FrameWidth();
  frame.height = image.FrameHeight();
  frame.rgba.assign(size_t(frame.width) * frame.height * 4, 0.0f);
  for (int fy = r.y0; fy < r.y1; ++fy)
    std::copy_n(&image.rgba[image.FrameIndex(r.x0, fy) * 4], size_t(image.width) * 4,
                &frame.rgba[frame.FrameIndex(r.x0, fy) * 4]);
  if (!DrawErrorColorBar(frame, scale, caption, error)) return false;
  for (int fy = r.y0; fy < r.y1; ++fy)
    std::copy_n(&frame.rgba[frame.FrameIndex(r.x0, fy) * 4], size_t(image.width) * 4,
                &image.rgba[image.FrameIndex(r.x0, fy) * 4]);
  return true;
}

}  // namespace patchlight
