// RenderSharedTiles: the tiles of one frame over the ranks, assembled on rank 0.
#include "samples/render_shared.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <mutex>

namespace patchlight {
namespace {

using Clock = std::chrono::steady_clock;

double Since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

template <typename T>
void Append(std::string* bytes, const T* values, size_t n) {
  bytes->append(reinterpret_cast<const char*>(values), n * sizeof(T));
}

// Reads n values at *at, advancing it; false when the message is shorter (a bug, not input).
template <typename T>
bool Take(const std::string& bytes, size_t* at, T* values, size_t n) {
  const size_t size = n * sizeof(T);
  if (bytes.size() - *at < size) return false;
  std::memcpy(values, bytes.data() + *at, size);
  *at += size;
  return true;
}

// A rank's tiles for rank 0: per tile its rectangle (index, x0, y0, x1, y1 as int32), then its
// RGBA rows, then its AOV rows.
std::string PackTiles(const std::vector<TileRect>& tiles, const Image& image) {
  const size_t channels = image.aovChannels.size();
  std::string bytes;
  for (const TileRect& t : tiles) {
    const int32_t rect[5] = {t.index, t.x0, t.y0, t.x1, t.y1};
    Append(&bytes, rect, 5);
    const size_t w = size_t(t.x1 - t.x0);
    for (int y = t.y0; y < t.y1; ++y) Append(&bytes, image.Pixel(t.x0, y), w * 4);
    if (channels == 0) continue;
    for (int y = t.y0; y < t.y1; ++y)
      Append(&bytes, &image.aov[(size_t(y) * image.width + t.x0) * channels], w * channels);
  }
  return bytes;
}

// Pastes one rank's tiles into rank 0's image.
bool UnpackTiles(const std::string& bytes, Image* image) {
  const size_t channels = image->aovChannels.size();
  size_t at = 0;
  while (at < bytes.size()) {
    int32_t rect[5];
    if (!Take(bytes, &at, rect, 5)) return false;
    const int x0 = rect[1], y0 = rect[2], x1 = rect[3], y1 = rect[4];
    if (x0 < 0 || y0 < 0 || x1 > image->width || y1 > image->height || x0 >= x1 || y0 >= y1)
      return false;
    const size_t w = size_t(x1 - x0);
    for (int y = y0; y < y1; ++y)
      if (!Take(bytes, &at, image->Pixel(x0, y), w * 4)) return false;
    if (channels == 0) continue;
    for (int y = y0; y < y1; ++y)
      if (!Take(bytes, &at, &image->aov[(size_t(y) * image->width + x0) * channels], w * channels))
        return false;
  }
  return true;
}

std::string PackCost(const RankCost& cost) {
  std::string bytes;
  Append(&bytes, &cost, 1);
  return bytes;
}

}  // namespace

SharedRender RenderSharedTiles(MpiSession& session, const Scene& scene,
                               const RenderOptions& options, WorkAssignment assignment,
                               double loadSeconds, std::string* error) {
  const Clock::time_point start = Clock::now();
  SharedRender out;
  RankCost cost;
  cost.startSeconds = session.StartSeconds();
  cost.loadSeconds = loadSeconds;

  // 1. This rank's share of the tiles. Between SharedWork's construction and Finish this thread
  //    calls no collective (the dynamic dispatcher of rank 0 is talking meanwhile).
  std::vector<TileRect> mine;
  std::mutex mineMutex;
  RenderOptions shared = options;
  std::string renderError;
  RenderResult result;
  {
    SharedWork work(session, assignment);
    shared.nextTile = [&work](int tiles) { return work.Next(tiles); };
    shared.tileDone = [&](const TileRect& tile) {
      std::lock_guard<std::mutex> lock(mineMutex);
      mine.push_back(tile);
    };
    result = Render(scene, shared, &renderError);
    work.Finish();
    cost.tiles = work.Taken();
  }
  cost.threads = result.stats.threads;
  cost.diceSeconds = result.stats.diceSeconds;
  cost.tilesSeconds = result.stats.tilesSeconds;

  // 2. Every rank rendered, or every rank reports failure (rank 0 the first failing rank's).
  if (!session.AllTrue(bool(result))) {
    const std::vector<std::string> errors = session.GatherToRoot(result ? "" : renderError);
    for (size_t r = 0; r < errors.size() && error; ++r)
      if (!errors[r].empty()) {
        *error = r == 0 ? errors[r] : "rank " + std::to_string(r) + ": " + errors[r];
        break;
      }
    if (error && session.Rank() != 0) *error = renderError;
    return out;
  }

  // 3. The tiles to rank 0, in tile order (the order does not change a pixel: tiles are
  //    disjoint; sorted so that the message is the same for either assignment).
  const Clock::time_point assemble = Clock::now();
  std::sort(mine.begin(), mine.end(),
            [](const TileRect& a, const TileRect& b) { return a.index < b.index; });
  const std::string packed = session.Rank() == 0 ? std::string() : PackTiles(mine, result.image);
  cost.bytesSent = int64_t(packed.size());
  const std::vector<std::string> parts = session.GatherToRoot(packed);
  bool pasted = true;
  for (size_t r = 1; r < parts.size(); ++r) pasted = pasted && UnpackTiles(parts[r], &result.image);

  // 4. What needs every tile: the visible depth range, the largest visible error.
  RenderStats& stats = result.stats;
  if (options.mode == RenderMode::Depth) {
    stats.depthMin = float(session.AllMin(stats.depthMin));
    stats.depthMax = float(session.AllMax(stats.depthMax));
    if (session.Rank() == 0) NormalizeDepth(stats.depthMin, stats.depthMax, &result.image);
  }
  if (options.mode == RenderMode::Error)
    stats.maxErrorDegrees = session.AllMax(stats.maxErrorDegrees);
  cost.assembleSeconds = Since(assemble);

  // 5. The costs to rank 0.
  const std::vector<std::string> costs = session.GatherToRoot(PackCost(cost));
  for (const std::string& bytes : costs) {
    RankCost c;
    size_t at = 0;
    if (Take(bytes, &at, &c, 1)) out.costs.push_back(c);
  }
  if (!pasted) {
    if (error) *error = "internal error: a rank's tile message is malformed";
    return out;
  }
  stats.totalSeconds = Since(start);
  out.result = std::move(result);
  return out;
}

std::string DescribeRankCosts(const std::vector<RankCost>& costs) {
  std::string text;
  char line[256];
  for (size_t r = 0; r < costs.size(); ++r) {
    const RankCost& c = costs[r];
    std::snprintf(
        line, sizeof line,
        "patchlight: rank %zu/%zu: %d threads, start %.3f s, load %.3f s, dice %.3f s, %d tiles in "
        "%.3f s, assemble %.3f s, sent %lld bytes\n",
        r, costs.size(), c.threads, c.startSeconds, c.loadSeconds, c.diceSeconds, c.tiles,
        c.tilesSeconds, c.assembleSeconds, static_cast<long long>(c.bytesSent));
    text += line;
  }
  return text;
}

}  // namespace patchlight
