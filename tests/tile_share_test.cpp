// RenderOptions::nextTile and tileDone, the hook a frame shared between processes uses: renders
// that each compute a share of the tiles, pasted together by the rectangles tileDone reports
// (and, in the Depth mode, normalized over the range of every share), equal the whole render
// bit for bit. This is what samples/render_shared.cpp does across MPI ranks, here inside one
// process so that it holds in every build.
#include "render/renderer.h"
#include "surfaces/builtin_models.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <mutex>
#include <vector>

namespace patchlight {
namespace {

Scene Teapot() {
  Scene scene;
  std::string error;
  scene.objects.push_back({BuiltinModel("builtin:teapot", &error)});
  EXPECT_TRUE(scene.objects[0].surface) << error;
  scene.autoCamera = true;
  return scene;
}

RenderOptions Small(RenderMode mode) {
  RenderOptions o;
  o.mode = mode;
  o.width = 150;  // not a multiple of the tile size: partial tiles at the right and bottom
  o.height = 100;
  o.samplesPerPixel = 4;
  o.tileSize = 32;
  o.aovs = {Aov::Z, Aov::N, Aov::Patch};
  return o;
}

// Share `share` of `shares`: tile k when k mod shares == share, from a counter as a rank's
// threads would take them.
struct Share {
  RenderResult result;
  std::vector<TileRect> tiles;
};

Share RenderShare(const Scene& scene, RenderOptions o, int share, int shares) {
  Share s;
  std::atomic<int> next{0};
  std::mutex mutex;
  o.nextTile = [&](int tiles) {
    const int k = next.fetch_add(1) * shares + share;
    return k < tiles ? k : -1;
  };
  o.tileDone = [&](const TileRect& t) {
    std::lock_guard<std::mutex> lock(mutex);
    s.tiles.push_back(t);
  };
  std::string error;
  s.result = Render(scene, o, &error);
  EXPECT_TRUE(s.result) << error;
  return s;
}

// Copies the tiles' pixels and AOVs of `from` into `to`.
void Paste(const Share& from, Image* to) {
  const size_t ch = to->aovChannels.size();
  for (const TileRect& t : from.tiles)
    for (int y = t.y0; y < t.y1; ++y) {
      const size_t w = size_t(t.x1 - t.x0);
      std::memcpy(to->Pixel(t.x0, y), from.result.image.Pixel(t.x0, y), w * 4 * sizeof(float));
      const size_t at = (size_t(y) * to->width + t.x0) * ch;
      std::memcpy(&to->aov[at], &from.result.image.aov[at], w * ch * sizeof(float));
    }
}

void ExpectSharesEqualWhole(RenderMode mode, int shares) {
  const Scene scene = Teapot();
  const RenderOptions options = Small(mode);
  std::string error;
  const RenderResult whole = Render(scene, options, &error);
  ASSERT_TRUE(whole) << error;

  std::vector<Share> parts;
  for (int s = 0; s < shares; ++s) parts.push_back(RenderShare(scene, options, s, shares));
  // Every tile exactly once over the shares.
  std::vector<int> seen(size_t(whole.stats.tiles), 0);
  for (const Share& p : parts)
    for (const TileRect& t : p.tiles) ++seen[size_t(t.index)];
  EXPECT_TRUE(std::all_of(seen.begin(), seen.end(), [](int n) { return n == 1; }));

  Image image = parts[0].result.image;
  for (int s = 1; s < shares; ++s) Paste(parts[s], &image);
  if (mode == RenderMode::Depth) {
    float lo = parts[0].result.stats.depthMin, hi = parts[0].result.stats.depthMax;
    for (const Share& p : parts) {
      lo = std::min(lo, p.result.stats.depthMin);
      hi = std::max(hi, p.result.stats.depthMax);
    }
    EXPECT_EQ(lo, whole.stats.depthMin);
    EXPECT_EQ(hi, whole.stats.depthMax);
    NormalizeDepth(lo, hi, &image);
  }
  // Bit for bit: memcmp, so that even NaN payloads or signed zeros would count.
  ASSERT_EQ(image.rgba.size(), whole.image.rgba.size());
  EXPECT_EQ(
      0, std::memcmp(image.rgba.data(), whole.image.rgba.data(), image.rgba.size() * sizeof(float)))
      << RenderModeName(mode) << ", " << shares << " shares";
  ASSERT_EQ(image.aov.size(), whole.image.aov.size());
  if (!image.aov.empty()) {  // memcmp's pointers must not be null, even for 0 bytes
    EXPECT_EQ(
        0, std::memcmp(image.aov.data(), whole.image.aov.data(), image.aov.size() * sizeof(float)));
  }
}

TEST(TileShare, SharesPastedEqualTheWholeRender) {
  for (int shares : {1, 2, 3, 5}) ExpectSharesEqualWhole(RenderMode::Phong, shares);
}

TEST(TileShare, DepthNormalizedOverEveryShareEqualsTheWholeRender) {
  for (int shares : {2, 3}) ExpectSharesEqualWhole(RenderMode::Depth, shares);
}

// A share leaves the tiles it did not compute as they start (0 pixels), and a source that has
// nothing for this render computes nothing.
TEST(TileShare, TilesNotTakenStayEmpty) {
  const Scene scene = Teapot();
  RenderOptions o = Small(RenderMode::Phong);
  o.aovs.clear();
  int calls = 0;
  std::mutex mutex;
  o.nextTile = [&](int) {
    std::lock_guard<std::mutex> lock(mutex);
    ++calls;
    return -1;
  };
  o.tileDone = [](const TileRect&) { ADD_FAILURE() << "a tile was computed"; };
  std::string error;
  const RenderResult r = Render(scene, o, &error);
  ASSERT_TRUE(r) << error;
  EXPECT_GT(calls, 0);
  EXPECT_TRUE(
      std::all_of(r.image.rgba.begin(), r.image.rgba.end(), [](float v) { return v == 0.0f; }));
}

}  // namespace
}  // namespace patchlight
