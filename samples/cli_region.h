// patchlight render --region: what the command line does differently for a region (the
// renderer itself renders it: RenderOptions::region).
#pragma once

#include "render/image_region.h"
#include "render/options.h"
#include "render/renderer.h"

#include <string>

namespace patchlight {

/// The error mode's heat map and colour bar of a render, whole frame or region: for a region,
/// the colour bar is drawn where it lies in the frame (at the frame's right edge), so the
/// region's pixels equal the whole render's. ColourErrorRender's contract otherwise.
bool ColourErrorImage(const RenderOptions& options, RenderResult* result, std::string* error);

}  // namespace patchlight
