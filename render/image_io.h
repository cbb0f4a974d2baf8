// patchlight — render: image files, through OpenImageIO (only this file and film.cpp see it).
//
// Formats by extension (case-insensitive): .exr linear float RGBA, premultiplied (the EXR
// convention); .png and .tif/.tiff 8-bit, sRGB-encoded, with unassociated alpha (colour
// divided by coverage before encoding, as those formats expect).
//
// Error contract: false plus a one-line message naming the path. A write goes to a temporary
// file in the target folder that is renamed into place only when complete, so a failed write
// never leaves a partial file and never replaces a good one.
#pragma once

#include "render/scene.h"

#include <string>

namespace patchlight {

struct ImageMetadata {
  std::string software = "patchlight 0.1.0";  ///< "Software"
  std::string description;                    ///< "ImageDescription", e.g. DescribeRender()
};

/// Writes `image` (linear, premultiplied RGBA) to `path`; see the contract above.
bool WriteImage(const std::string& path, const Image& image, const ImageMetadata& metadata,
                std::string* error);

/// Reads the first 4 channels (missing ones: 0, alpha 1) of any image OpenImageIO reads, as
/// stored: no colour conversion and no (un)premultiplication (8-bit k reads as k/255). Meant
/// for tests and comparisons; `description` (may be null) receives ImageDescription.
bool ReadImage(const std::string& path, Image* image, std::string* error,
               std::string* description = nullptr);

}  // namespace patchlight
