// Regions: a region render's pixels are the crop of the whole render bit for bit (every mode
// that depends on no frame-wide value, and those that do: depth, error); region images
// written as EXR and PNG read back with their place and frame; AssembleRegions rebuilds the
// frame exactly from 2×2, 3×1, uneven, one-pixel-wide and overlapping splits, and refuses
// overlaps that differ, holes and mismatched frames or channels.
#include "render/image_region.h"
#include "render/io/image_io.h"
#include "render/renderer.h"
#include "surfaces/model_loader.h"
#include "tests/test_output.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

namespace patchlight {
namespace {

namespace fs = std::filesystem;

// The default teapot, framed by the renderer, small and with few samples: cheap, yet it has
// silhouettes, AOVs and tiles that the regions below cut through (tile size 32 on 160×120).
Scene Teapot() {
  std::string error;
  LoadedModel m = LoadModel("builtin:teapot", {}, &error);
  EXPECT_TRUE(m.surface) << error;
  Scene scene;
  scene.objects.push_back({m.surface});
  scene.autoCamera = true;
  return scene;
}

RenderOptions SmallOptions(ShadeFrequency shade) {
  RenderOptions o;
  o.width = 160;
  o.height = 120;
  o.samplesPerPixel = 4;
  o.shade = shade;
  o.aovs = {Aov::Z, Aov::N, Aov::Patch};
  return o;
}

Image RenderRegion(const Scene& scene, RenderOptions o, std::optional<PixelRegion> region) {
  o.region = region;
  std::string error;
  RenderResult r = Render(scene, o, &error);
  EXPECT_TRUE(r) << error;
  return r.image;
}

// Bit identity of two images' pixels, every channel, and of their place in the frame.
void ExpectSameBits(const Image& a, const Image& b, const std::string& what) {
  ASSERT_EQ(a.width, b.width) << what;
  ASSERT_EQ(a.height, b.height) << what;
  EXPECT_EQ(RegionOf(a), RegionOf(b)) << what;
  EXPECT_EQ(a.FrameWidth(), b.FrameWidth()) << what;
  EXPECT_EQ(a.FrameHeight(), b.FrameHeight()) << what;
  ASSERT_EQ(a.rgba.size(), b.rgba.size()) << what;
  EXPECT_EQ(std::memcmp(a.rgba.data(), b.rgba.data(), a.rgba.size() * sizeof(float)), 0) << what;
  EXPECT_EQ(a.aovChannels, b.aovChannels) << what;
  ASSERT_EQ(a.aov.size(), b.aov.size()) << what;
  if (!a.aov.empty())
    EXPECT_EQ(std::memcmp(a.aov.data(), b.aov.data(), a.aov.size() * sizeof(float)), 0) << what;
}

// Splits of the 160×120 frame: 2×2, 3×1 (columns), uneven cuts off the tile grid, one pixel
// wide and one pixel high strips next to wide ones, and overlapping tiles.
std::vector<std::vector<PixelRegion>> Splits() {
  return {
      {{0, 0, 80, 60}, {80, 0, 160, 60}, {0, 60, 80, 120}, {80, 60, 160, 120}},
      {{0, 0, 53, 120}, {53, 0, 107, 120}, {107, 0, 160, 120}},
      {{0, 0, 37, 71}, {37, 0, 160, 71}, {0, 71, 101, 120}, {101, 71, 160, 120}},
      {{0, 0, 70, 120}, {70, 0, 71, 120}, {71, 0, 160, 59}, {71, 59, 160, 60}, {71, 60, 160, 120}},
      {{0, 0, 90, 70}, {60, 0, 160, 70}, {0, 50, 100, 120}, {40, 40, 160, 120}},
  };
}

TEST(RegionTest, RegionPixelsAreTheCropOfTheWholeRender) {
  const Scene scene = Teapot();
  for (ShadeFrequency shade : {ShadeFrequency::PerPixel, ShadeFrequency::PerSample}) {
    const RenderOptions o = SmallOptions(shade);
    const Image full = RenderRegion(scene, o, std::nullopt);
    EXPECT_FALSE(full.IsRegion());
    for (const PixelRegion& r : {PixelRegion{0, 0, 160, 120}, PixelRegion{37, 11, 101, 83},
                                 PixelRegion{70, 0, 71, 120}, PixelRegion{159, 119, 160, 120}}) {
      const Image part = RenderRegion(scene, o, r);
      ExpectSameBits(part, CropImage(full, r), FormatRegion(r));
    }
  }
}

// Depth normalizes to the frame's visible range and error colours to the frame's largest
// error: a region computes every tile for that range, so its pixels are still the crop.
TEST(RegionTest, FrameWideRangesAreTheWholeFrames) {
  const Scene scene = Teapot();
  for (RenderMode mode : {RenderMode::Depth, RenderMode::Error}) {
    RenderOptions o = SmallOptions(ShadeFrequency::PerPixel);
    o.mode = mode;
    o.aovs.clear();
    std::string error;
    const RenderResult full = Render(scene, o, &error);
    ASSERT_TRUE(full) << error;
    // The spout's tip: some surface, but neither the teapot's nearest nor its farthest point
    // (the test checks that the region's own range differs, or it would prove nothing).
    const PixelRegion r{128, 36, 160, 64};
    o.region = r;
    const RenderResult part = Render(scene, o, &error);
    ASSERT_TRUE(part) << error;
    ExpectSameBits(part.image, CropImage(full.image, r), std::string(RenderModeName(mode)));
    EXPECT_EQ(part.stats.maxErrorDegrees, full.stats.maxErrorDegrees);
    // With the scale fixed (--max-error), the region computes only its own tiles: its largest
    // error is then its own, smaller than the frame's (so the frame-wide pass above mattered).
    if (mode == RenderMode::Error) {
      o.maxErrorDegrees = 90.0;
      const RenderResult own = Render(scene, o, &error);
      ASSERT_TRUE(own) << error;
      EXPECT_GT(own.stats.maxErrorDegrees, 0.0);
      EXPECT_LT(own.stats.maxErrorDegrees, full.stats.maxErrorDegrees);
    }
  }
}

TEST(RegionTest, RegionsOutsideTheFrameAreRefused) {
  const Scene scene = Teapot();
  RenderOptions o = SmallOptions(ShadeFrequency::PerPixel);
  for (const PixelRegion& r : {PixelRegion{0, 0, 161, 120}, PixelRegion{-1, 0, 10, 10},
                               PixelRegion{5, 5, 5, 10}, PixelRegion{0, 10, 10, 9}}) {
    o.region = r;
    std::string error;
    EXPECT_FALSE(Render(scene, o, &error)) << FormatRegion(r);
    EXPECT_NE(error.find("region " + FormatRegion(r)), std::string::npos) << error;
  }
}

TEST(RegionTest, ParseRegion) {
  PixelRegion r;
  std::string error;
  ASSERT_TRUE(ParseRegion("3,4,10,20", &r, &error)) << error;
  EXPECT_EQ(r, (PixelRegion{3, 4, 10, 20}));
  for (const char* bad : {"", "1,2,3", "1,2,3,4,5", "1,2,3,x", "1;2;3;4", "1,2,3,4 ", "4,0,4,5",
                          "0,5,4,2", "1.5,2,3,4", "99999999999,0,1,1"}) {
    EXPECT_FALSE(ParseRegion(bad, &r, &error)) << bad;
    EXPECT_NE(error.find("region"), std::string::npos) << error;
  }
}

TEST(RegionTest, EverySplitAssemblesTheWholeRender) {
  const Scene scene = Teapot();
  for (ShadeFrequency shade : {ShadeFrequency::PerPixel, ShadeFrequency::PerSample}) {
    const RenderOptions o = SmallOptions(shade);
    const Image full = RenderRegion(scene, o, std::nullopt);
    for (const std::vector<PixelRegion>& split : Splits()) {
      std::vector<Image> images;
      for (const PixelRegion& r : split) images.push_back(RenderRegion(scene, o, r));
      std::vector<RegionPart> parts;
      for (size_t i = 0; i < images.size(); ++i)
        parts.push_back({FormatRegion(split[i]), &images[i]});
      Image merged;
      std::string error;
      ASSERT_TRUE(AssembleRegions(parts, &merged, &error)) << error;
      ExpectSameBits(merged, full, FormatRegion(split[0]) + "...");
    }
  }
}

// Written and read back: EXR keeps the floats, PNG the 8-bit codes, both the region's place;
// the merge of the files writes the file the whole render writes, byte for byte for PNG.
TEST(RegionTest, FilesCarryTheirPlaceAndMergeExactly) {
  const fs::path dir = test::FreshDir("region_files");
  const Scene scene = Teapot();
  RenderOptions o = SmallOptions(ShadeFrequency::PerPixel);
  const std::vector<PixelRegion> split = Splits()[2];
  ImageMetadata meta;
  meta.description = DescribeRender(o);
  std::string error;
  for (const char* ext : {".exr", ".png", ".tif"}) {
    o.aovs = std::string(ext) == ".exr" ? std::vector<Aov>{Aov::Z, Aov::UV} : std::vector<Aov>{};
    const Image full = RenderRegion(scene, o, std::nullopt);
    const std::string fullPath = (dir / (std::string("full") + ext)).string();
    ASSERT_TRUE(WriteImage(fullPath, full, meta, &error)) << error;
    std::vector<Image> back(split.size());
    std::vector<ImageFileInfo> infos(split.size());
    std::vector<RegionPart> parts;
    for (size_t i = 0; i < split.size(); ++i) {
      const std::string path = (dir / ("part" + std::to_string(i) + ext)).string();
      ASSERT_TRUE(WriteImage(path, RenderRegion(scene, o, split[i]), meta, &error)) << error;
      ASSERT_TRUE(ReadRenderedImage(path, &back[i], &infos[i], &error)) << error;
      EXPECT_EQ(RegionOf(back[i]), split[i]) << path;
      EXPECT_EQ(back[i].FrameWidth(), 160) << path;
      EXPECT_EQ(back[i].FrameHeight(), 120) << path;
      EXPECT_EQ(infos[i].metadata.description, meta.description) << path;
      // ReadImage gives the place too.
      Image plain;
      ASSERT_TRUE(ReadImage(path, &plain, &error)) << error;
      EXPECT_EQ(RegionOf(plain), split[i]) << path;
      EXPECT_EQ(plain.FrameWidth(), 160) << path;
      parts.push_back({path, &back[i]});
    }
    Image merged;
    ASSERT_TRUE(AssembleRegions(parts, &merged, &error)) << error;
    Image fullBack;
    ImageFileInfo fullInfo;
    ASSERT_TRUE(ReadRenderedImage(fullPath, &fullBack, &fullInfo, &error)) << error;
    ExpectSameBits(merged, fullBack, ext);
    if (std::string(ext) == ".exr") ExpectSameBits(merged, full, "exr against the render");
  }
}

// Refusals, each naming the image and what is wrong.
TEST(RegionTest, AssemblyRefusesWhatDoesNotFit) {
  const Scene scene = Teapot();
  const RenderOptions o = SmallOptions(ShadeFrequency::PerPixel);
  const Image left = RenderRegion(scene, o, PixelRegion{0, 0, 90, 120});
  const Image right = RenderRegion(scene, o, PixelRegion{80, 0, 160, 120});
  const Image narrow = RenderRegion(scene, o, PixelRegion{100, 0, 160, 120});
  std::string error;
  Image merged;
  auto refuse = [&](std::vector<RegionPart> parts, const std::string& fragment) {
    EXPECT_FALSE(AssembleRegions(parts, &merged, &error)) << fragment;
    EXPECT_NE(error.find(fragment), std::string::npos) << error;
    EXPECT_EQ(merged.width, 0);
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  };
  // A hole: columns 90..99 are in neither.
  refuse({{"l", &left}, {"n", &narrow}}, "pixel (90, 0) of the 160x120 frame is in none");
  // An overlap that differs: the same region rendered with another seed.
  RenderOptions other = o;
  other.seed = 7;
  const Image rightSeed = RenderRegion(scene, other, PixelRegion{80, 0, 160, 120});
  Image probe = rightSeed;
  bool differs = false;  // the seed must change an overlap pixel, or the case proves nothing
  for (int fy = 0; fy < 120 && !differs; ++fy)
    for (int fx = 80; fx < 90 && !differs; ++fx)
      differs = std::memcmp(&left.rgba[left.FrameIndex(fx, fy) * 4],
                            &rightSeed.rgba[rightSeed.FrameIndex(fx, fy) * 4], 16) != 0;
  ASSERT_TRUE(differs);
  refuse({{"l", &left}, {"r7", &rightSeed}}, "r7: pixel (");
  refuse({{"l", &left}, {"r7", &rightSeed}}, "differs from l, which covers it too");
  // Another frame.
  RenderOptions wide = o;
  wide.width = 170;
  const Image other170 = RenderRegion(scene, wide, PixelRegion{80, 0, 170, 120});
  refuse({{"l", &left}, {"w", &other170}}, "w: a region of a 170x120 frame, but l is of a 160x120");
  // Other channels.
  RenderOptions noAov = o;
  noAov.aovs.clear();
  const Image plain = RenderRegion(scene, noAov, PixelRegion{80, 0, 160, 120});
  refuse({{"l", &left}, {"p", &plain}}, "p: channels R,G,B,A, but l has R,G,B,A,Z,");
  // The same pieces in order do assemble (the refusals above are about the pieces changed).
  EXPECT_TRUE(
      AssembleRegions(std::vector<RegionPart>{{"l", &left}, {"r", &right}}, &merged, &error))
      << error;
}

}  // namespace
}  // namespace patchlight
