// patchlight — render/post: the error heat map, a step after the render. The Error render mode
// leaves, in every covered pixel, the filtered angle in degrees between the mesh-derived and the
// exact normal (data); this file turns those angles into colours through Google's perceptual
// colour map "turbo" and draws a labelled colour bar in degrees into the image.
//
// Principles: the image is linear float RGBA, premultiplied (alpha = coverage), like every
// render; the colour map's entries are display (sRGB-encoded) values, decoded to linear once
// here, so the written 8-bit PNG shows turbo's published colours. The background stays
// transparent. The colour bar sits on its own dark, mostly opaque panel, inside a strip at the
// image's right edge whose width depends only on the image size (ErrorColorBarStripWidth):
// Render frames the model clear of it when it frames the scene itself; with an explicit camera
// the strip is where the user's framing puts it, and the bar is drawn over whatever is there.
// Text uses the DejaVuSans font (fonts-dejavu-core), shrunk where a line would leave the strip.
//
// OpenImageIO: the colour map is a table of constants (render/post/turbo_table.h), so heat maps
// need no OpenImageIO; only the colour bar's text does, drawn through patchlight's OpenImageIO
// module (render/io/oiio_module.h), loaded when the first bar is drawn.
#pragma once

#include "render/image.h"
#include "render/options.h"
#include "render/renderer.h"

#include <glm/vec3.hpp>

#include <span>
#include <string>
#include <vector>

namespace patchlight {

/// How angles map to [0,1] along the colour map.
struct ErrorScale {
  double maxDegrees = 1.0;  ///< the top of the map (> 0)
  bool log = false;         ///< logarithmic over [minDegrees, maxDegrees]
  double minDegrees = 0.0;  ///< log scale: the bottom (maxDegrees / 10^kLogDecades); else 0
};

/// Decades a logarithmic scale spans below its maximum.
inline constexpr int kLogDecades = 3;

/// The scale of a render: [0, fixedMax] if fixedMax > 0, else [0, maxVisible] (1° if nothing
/// visible has an error, so a flat model maps to the bottom colour, not to a division by 0).
ErrorScale MakeErrorScale(double maxVisible, double fixedMax, bool log);

/// Where `degrees` sits along the map, in [0,1]: θ/max (linear) or
/// (log10 θ − log10 min)/(log10 max − log10 min), clamped (log: θ ≤ min gives 0).
double ErrorScalePosition(const ErrorScale& scale, double degrees);

/// The linear RGB colour of position t ∈ [0,1] along "turbo" (render/post/turbo_table.h: 256
/// entries, decoded to linear once, linear interpolation between them).
glm::vec3 ErrorColour(double t);

/// Replaces each covered pixel's angle (rgb/alpha, the film's filtered value) by its colour,
/// premultiplied again by the pixel's alpha. Uncovered pixels stay (0,0,0,0).
void ApplyErrorMap(Image& image, const ErrorScale& scale);

/// Tick values of a scale, in degrees: 4–7 round steps (1, 2 or 5 × 10^k) from 0 for a linear
/// scale; the powers of ten in [min, max] plus both ends for a log scale.
std::vector<double> ErrorScaleTicks(const ErrorScale& scale);

/// A tick label in degrees (the unit is in the bar's title): for a linear scale with tick
/// spacing `step`, the decimals the step needs ("0.25", "10"); for step 0 (log), 3 significant
/// digits ("0.1", "1e+03", "38.1").
std::string FormatDegrees(double degrees, double step);

/// A rectangle of pixels [x0, x1) × [y0, y1).
struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool Empty() const { return x1 <= x0 || y1 <= y0; }
};

/// Width in pixels of the strip at the right edge of a width × height heat map that holds its
/// colour bar; 0 when the image is too small for a legible bar (none is drawn then). A function
/// of the size alone, so that Render can frame the model clear of it before any angle is known.
int ErrorColorBarStripWidth(int width, int height);

/// The rectangle DrawErrorColorBar covers in a width × height image with `captionLines` lines
/// of caption (its panel, inside the strip, whatever the scale); empty when no bar is drawn.
PixelRect ErrorColorBarPanel(int width, int height, size_t captionLines);

/// The caption ColourErrorRender puts under the bar: {"normal error:", "<method>, level <n>"},
/// or the first external mesh's label (RenderOptions::externalMeshes) in place of the second.
std::vector<std::string> ErrorCaption(const RenderOptions& options);

/// Draws the colour bar in the bottom-right corner, inside the strip: the title ("error, deg"),
/// the gradient, ticks labelled in degrees, and the `caption` lines (e.g. "normal error:",
/// "area, level 8") under the bar. False with a one-line *error if the OpenImageIO module or
/// the font cannot be loaded; the image is then left as it was.
bool DrawErrorColorBar(Image& image, const ErrorScale& scale, std::span<const std::string> caption,
                       std::string* error);

/// The heat map of an Error-mode render, in place: angles to colours over
/// MakeErrorScale(result.stats.maxErrorDegrees, options.maxErrorDegrees, options.errorLogScale),
/// then the colour bar if options.errorColorBar, captioned with the mesh normals and level.
/// False with a one-line *error as DrawErrorColorBar; the pixels are coloured either way.
bool ColourErrorRender(const RenderOptions& options, RenderResult* result, std::string* error);

}  // namespace patchlight
