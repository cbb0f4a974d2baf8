// Regions: parsing, cropping, and assembly with its checks.
#include "render/image_region.h"

#include <algorithm>
#include <charconv>
#include <cstring>
#include <vector>

namespace patchlight {

bool ParseRegion(std::string_view text, PixelRegion* region, std::string* error) {
  int v[4] = {0, 0, 0, 0};
  const char* p = text.data();
  const char* end = text.data() + text.size();
  for (int i = 0; i < 4; ++i) {
    const auto [next, ec] = std::from_chars(p, end, v[i]);
    const bool last = i == 3;
    if (ec != std::errc() || (last ? next != end : (next == end || *next != ','))) {
      if (error)
        *error = "region \"" + std::string(text) +
                 "\": expected X0,Y0,X1,Y1, four integers (pixels x in [X0,X1), y in [Y0,Y1))";
      return false;
    }
    p = last ? next : next + 1;
  }
  const PixelRegion r{v[0], v[1], v[2], v[3]};
  if (r.x1 <= r.x0 || r.y1 <= r.y0) {
    if (error)
      *error = "region \"" + std::string(text) +
               "\" is empty: expected X0 < X1 and Y0 < Y1 (the maximum is exclusive)";
    return false;
  }
  *region = r;
  return true;
}

std::string FormatRegion(const PixelRegion& r) {
  return std::to_string(r.x0) + "," + std::to_string(r.y0) + "," + std::to_string(r.x1) + "," +
         std::to_string(r.y1);
}

PixelRegion RegionOf(const Image& image) {
  return {image.x, image.y, image.x + image.width, image.y + image.height};
}

Image CropImage(const Image& image, const PixelRegion& region) {
  Image out;
  out.width = region.Width();
  out.height = region.Height();
  out.x = region.x0;
  out.y = region.y0;
  out.fullWidth = image.FrameWidth();
  out.fullHeight = image.FrameHeight();
  out.aovChannels = image.aovChannels;
  const size_t naov = image.aovChannels.size();
  out.rgba.resize(size_t(out.width) * out.height * 4);
  out.aov.resize(size_t(out.width) * out.height * naov);
  for (int fy = region.y0; fy < region.y1; ++fy) {
    const size_t from = image.FrameIndex(region.x0, fy), to = out.FrameIndex(region.x0, fy);
    std::copy_n(&image.rgba[from * 4], size_t(out.width) * 4, &out.rgba[to * 4]);
    std::copy_n(image.aov.data() + from * naov, size_t(out.width) * naov,
                out.aov.data() + to * naov);
  }
  return out;
}

namespace {

std::string Size(int w, int h) {
  return std::to_string(w) + "x" + std::to_string(h);
}

std::string JoinChannels(const std::vector<std::string>& names) {
  std::string s = "R,G,B,A";
  for (const std::string& n : names) s += "," + n;
  return s;
}

// Whether frame pixel (fx, fy) holds the same bits in both images (every channel).
bool SamePixel(const Image& a, const Image& b, int fx, int fy) {
  const size_t ia = a.FrameIndex(fx, fy), ib = b.FrameIndex(fx, fy);
  const size_t n = a.aovChannels.size();
  return std::memcmp(&a.rgba[ia * 4], &b.rgba[ib * 4], 4 * sizeof(float)) == 0 &&
         (n == 0 || std::memcmp(&a.aov[ia * n], &b.aov[ib * n], n * sizeof(float)) == 0);
}

bool Contains(const PixelRegion& r, int fx, int fy) {
  return fx >= r.x0 && fx < r.x1 && fy >= r.y0 && fy < r.y1;
}

}  // namespace

bool RegionFits(const RegionPart& part, const RegionPart& firstPart, std::string* error) {
  const Image &im = *part.image, &first = *firstPart.image;
  const int width = first.FrameWidth(), height = first.FrameHeight();
  std::string why;
  const PixelRegion r = RegionOf(im);
  if (im.FrameWidth() != width || im.FrameHeight() != height)
    why = part.name + ": a region of a " + Size(im.FrameWidth(), im.FrameHeight()) +
          " frame, but " + firstPart.name + " is of a " + Size(width, height) + " frame";
  else if (im.aovChannels != first.aovChannels)
    why = part.name + ": channels " + JoinChannels(im.aovChannels) + ", but " + firstPart.name +
          " has " + JoinChannels(first.aovChannels);
  else if (r.x0 < 0 || r.y0 < 0 || r.x1 > width || r.y1 > height || im.width < 1 || im.height < 1)
    why = part.name + ": region " + FormatRegion(r) + " is not inside its " + Size(width, height) +
          " frame";
  if (why.empty()) return true;
  if (error) *error = why;
  return false;
}

bool AssembleRegions(std::span<const RegionPart> parts, Image* frame, std::string* error) {
  auto fail = [&](const std::string& m) {
    *frame = Image{};
    if (error) *error = m;
    return false;
  };
  if (parts.empty()) return fail("no images to assemble");
  const Image& first = *parts[0].image;
  const int width = first.FrameWidth(), height = first.FrameHeight();
  std::string why;
  for (const RegionPart& part : parts)
    if (!RegionFits(part, parts[0], &why)) return fail(why);

  Image out;
  out.width = width;
  out.height = height;
  out.aovChannels = first.aovChannels;
  const size_t naov = out.aovChannels.size();
  out.rgba.assign(size_t(width) * height * 4, 0.0f);
  out.aov.assign(size_t(width) * height * naov, 0.0f);
  std::vector<uint8_t> covered(size_t(width) * height, 0);
  for (size_t k = 0; k < parts.size(); ++k) {
    const Image& im = *parts[k].image;
    const PixelRegion r = RegionOf(im);
    for (int fy = r.y0; fy < r.y1; ++fy) {
      for (int fx = r.x0; fx < r.x1; ++fx) {
        const size_t o = out.FrameIndex(fx, fy), i = im.FrameIndex(fx, fy);
        if (covered[o]) {
          if (SamePixel(out, im, fx, fy)) continue;
          // The first earlier image covering the pixel, for the message.
          size_t j = 0;
          while (j < k && !Contains(RegionOf(*parts[j].image), fx, fy)) ++j;
          return fail(parts[k].name + ": pixel (" + std::to_string(fx) + ", " + std::to_string(fy) +
                      ") differs from " + parts[j].name +
                      ", which covers it too (overlapping regions must hold identical pixels)");
        }
        covered[o] = 1;
        std::copy_n(&im.rgba[i * 4], 4, &out.rgba[o * 4]);
        std::copy_n(im.aov.data() + i * naov, naov, out.aov.data() + o * naov);
      }
    }
  }
  const auto hole = std::find(covered.begin(), covered.end(), uint8_t(0));
  if (hole != covered.end()) {
    const size_t p = size_t(hole - covered.begin());
    const size_t missing = size_t(std::count(hole, covered.end(), uint8_t(0)));
    return fail("pixel (" + std::to_string(p % size_t(width)) + ", " +
                std::to_string(p / size_t(width)) + ") of the " + Size(width, height) +
                " frame is in none of the " + std::to_string(parts.size()) + " images (" +
                std::to_string(missing) + " pixels uncovered)");
  }
  *frame = std::move(out);
  return true;
}

}  // namespace patchlight
