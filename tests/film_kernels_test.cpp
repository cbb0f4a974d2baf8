// The film's separable resolve kernel (render/film_kernels.h) on every instruction set this
// build has a kernel for and this CPU runs, each forced in turn. Two properties:
//  - the same bits on every target (the bound is zero: the kernel promises one order of the
//    same IEEE operations, no fused multiply-add, so a farm of mixed CPUs writes one image);
//  - the right values: each pixel against Σ wx·wy·x / Σ wx·wy computed in double, within
//    1e-5 relative to the largest term (float sums of at most 9·64 products of values in
//    [0, 1] with weights of one sign carry at most ~600 roundings of 2^-24 ≈ 6e-8 each).
// Padding slots weigh 0 and background output pixels are written as 0.
// The set-up kernel, which lays a tile's samples out for the resolve, is held to the scalar
// rule, FilterTable::TapsX/TapsY and the channel layout written out below, with bound zero: it
// is table lookups and copies, so any other bit is a wrong cell or slot.
#include "render/film_kernels.h"
#include "render/film.h"
#include "tests/forced_target.h"

#include <gtest/gtest.h>
#include <hwy/targets.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace patchlight {
namespace {

// A random tile: `spp` samples per sample pixel padded to `slots`, a margin of `m` pixels.
struct Tile {
  int width = 13, height = 7, m = 1, spp = 9, slots = 12;
  int regionWidth = 0, regionHeight = 0, taps = 0;
  std::vector<float> wx, wy, channels;
  std::vector<std::uint8_t> filtered;

  explicit Tile(std::uint32_t seed, int marginPixels, int samples) : m(marginPixels), spp(samples) {
    slots = (spp + 3) / 4 * 4;
    taps = 2 * m + 1;
    regionWidth = width + 2 * m;
    regionHeight = height + 2 * m;
    const size_t pixels = size_t(regionWidth) * regionHeight;
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    wx.assign(pixels * taps * slots, 0.0f);
    wy.assign(pixels * taps * slots, 0.0f);
    channels.assign(pixels * slots * 4, 0.0f);
    for (size_t q = 0; q < pixels; ++q) {
      for (int s = 0; s < spp; ++s) {
        for (int e = 0; e < taps; ++e) {
          wx[(q * taps + e) * slots + s] = unit(rng);
          wy[(q * taps + e) * slots + s] = unit(rng);
        }
        float* group = &channels[(q * slots + size_t(s - s % 4)) * 4];
        const bool hit = unit(rng) < 0.8f;
        group[s % 4] = hit ? 1.0f : 0.0f;
        for (int c = 1; c < 4; ++c) group[4 * c + s % 4] = hit ? unit(rng) : 0.0f;
      }
    }
    filtered.resize(size_t(width) * height);
    for (auto& f : filtered) f = unit(rng) < 0.9f;
  }

  std::vector<float> Resolve() const {
    std::vector<float> out(size_t(width) * height * 4, -1.0f);
    detail::SeparableResolveJob job;
    job.wx = wx.data();
    job.wy = wy.data();
    job.channels = channels.data();
    job.filtered = filtered.data();
    job.regionWidth = regionWidth;
    job.slots = slots;
    job.taps = taps;
    job.width = width;
    job.height = height;
    job.out = out.data();
    job.outStride = size_t(width) * 4;
    detail::ResolveSeparable(job);
    return out;
  }

  // Pixel (i, j) in double.
  void Reference(int i, int j, double* rgba) const {
    double w = 0, x[4] = {};
    for (int ey = 0; ey < taps; ++ey)
      for (int ex = 0; ex < taps; ++ex) {
        const size_t q = size_t(j + ey) * regionWidth + size_t(i + ex);
        for (int s = 0; s < slots; ++s) {
          const double ww =
              double(wx[(q * taps + ex) * slots + s]) * double(wy[(q * taps + ey) * slots + s]);
          const float* group = &channels[(q * slots + size_t(s - s % 4)) * 4];
          w += ww;
          for (int c = 0; c < 4; ++c) x[c] += ww * group[4 * c + s % 4];
        }
      }
    rgba[0] = x[1] / w;
    rgba[1] = x[2] / w;
    rgba[2] = x[3] / w;
    rgba[3] = x[0] / w;
  }
};

TEST(FilmKernelsTest, EveryTargetGivesTheSameBitsAndTheRightValues) {
  const std::vector<std::int64_t> targets = detail::FilmKernelTargets();
  ASSERT_FALSE(targets.empty());
  for (const auto& [m, spp] :
       {std::pair{1, 16}, std::pair{1, 9}, std::pair{2, 4}, std::pair{0, 1}}) {
    const Tile tile(1234u + std::uint32_t(m * 100 + spp), m, spp);
    std::vector<float> first;
    std::int64_t firstTarget = 0;
    for (const std::int64_t target : targets) {
      const ForcedTarget forced(target);
      ASSERT_EQ(detail::FilmKernelActiveTarget(), target) << hwy::TargetName(target);
      const std::vector<float> out = tile.Resolve();
      if (first.empty()) {
        first = out;
        firstTarget = target;
        for (int j = 0; j < tile.height; ++j)
          for (int i = 0; i < tile.width; ++i) {
            const float* px = &out[(size_t(j) * tile.width + i) * 4];
            if (!tile.filtered[size_t(j) * tile.width + i]) {
              for (int c = 0; c < 4; ++c) EXPECT_EQ(px[c], 0.0f);
              continue;
            }
            double ref[4];
            tile.Reference(i, j, ref);
            for (int c = 0; c < 4; ++c)
              EXPECT_NEAR(px[c], ref[c], 1e-5) << "pixel " << i << "," << j << " channel " << c;
          }
        continue;
      }
      for (size_t k = 0; k < out.size(); ++k)
        ASSERT_EQ(std::bit_cast<std::uint32_t>(out[k]), std::bit_cast<std::uint32_t>(first[k]))
            << hwy::TargetName(target) << " against " << hwy::TargetName(firstTarget) << ", float "
            << k << " (margin " << m << ", " << spp << " spp)";
    }
  }
  std::string names;
  for (const std::int64_t t : targets) names += std::string(" ") + hwy::TargetName(t);
  RecordProperty("targets", names);
}

// One tile's samples for the set-up: random offsets (the ends of [0,1) among them), 80% hits
// with colours, background samples with colour 0, 70% of the sample pixels used.
struct SetupTile {
  size_t pixels = 0;
  int spp = 0, slots = 0, taps = 0;
  std::vector<float> x, y, rgb;
  std::vector<std::uint32_t> id;
  std::vector<std::uint8_t> used;

  SetupTile(std::uint32_t seed, size_t samplePixels, int samples, int margin)
      : pixels(samplePixels), spp(samples), slots((samples + 3) / 4 * 4), taps(2 * margin + 1) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    const size_t n = pixels * size_t(spp);
    x.resize(n);
    y.resize(n);
    id.resize(n);
    rgb.assign(3 * n, 0.0f);
    const float ends[] = {0.0f, std::nextafter(1.0f, 0.0f), 0.5f};
    for (size_t k = 0; k < n; ++k) {
      x[k] = k % 7 == 0 ? ends[k / 7 % 3] : unit(rng);
      y[k] = k % 11 == 0 ? ends[k / 11 % 3] : unit(rng);
      const bool hit = unit(rng) < 0.8f;
      id[k] = hit ? std::uint32_t(k % 5) : detail::SeparableSetupJob::kBackground;
      if (hit)
        for (int c = 0; c < 3; ++c) rgb[3 * k + c] = unit(rng);
    }
    used.resize(pixels);
    for (auto& u : used) u = unit(rng) < 0.7f;
  }

  // Buffers filled with a NaN sentinel, so that what the set-up leaves alone shows.
  struct Out {
    std::vector<float> wx, wy, channels;
  };
  Out Fresh() const {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    Out o;
    o.wx.assign(pixels * taps * slots, nan);
    o.wy.assign(pixels * taps * slots, nan);
    o.channels.assign(pixels * slots * 4, nan);
    return o;
  }

  Out SetUp(const FilterTable& filter) const {
    Out o = Fresh();
    detail::SeparableSetupJob job;
    job.x = x.data();
    job.y = y.data();
    job.id = id.data();
    job.rgb = rgb.data();
    job.used = used.data();
    job.samplePixels = pixels;
    job.spp = spp;
    job.slots = slots;
    job.taps = taps;
    filter.DescribeTaps(&job);
    job.wx = o.wx.data();
    job.wy = o.wy.data();
    job.channels = o.channels.data();
    detail::SetUpSeparable(job);
    return o;
  }

  // The layout SeparableResolveJob documents, one sample at a time through FilterTable's taps.
  Out Reference(const FilterTable& filter) const {
    Out o = Fresh();
    for (size_t q = 0; q < pixels; ++q) {
      if (!used[q]) continue;
      for (int s = 0; s < slots; ++s) {
        const size_t k = q * spp + size_t(s);
        float* tx = &o.wx[q * taps * slots + size_t(s)];
        float* ty = &o.wy[q * taps * slots + size_t(s)];
        float* group = &o.channels[(q * slots + size_t(s - s % 4)) * 4 + size_t(s % 4)];
        if (s >= spp) {
          for (int e = 0; e < taps; ++e) tx[size_t(e) * slots] = ty[size_t(e) * slots] = 0.0f;
          for (int c = 0; c < 4; ++c) group[4 * c] = 0.0f;
          continue;
        }
        filter.TapsX(x[k], tx, size_t(slots));
        filter.TapsY(y[k], ty, size_t(slots));
        group[0] = id[k] != detail::SeparableSetupJob::kBackground ? 1.0f : 0.0f;
        for (int c = 0; c < 3; ++c) group[4 * (c + 1)] = rgb[3 * k + c];
      }
    }
    return o;
  }
};

void ExpectSameBits(const std::vector<float>& got, const std::vector<float>& want,
                    const std::string& what) {
  ASSERT_EQ(got.size(), want.size());
  for (size_t i = 0; i < got.size(); ++i)
    ASSERT_EQ(std::bit_cast<std::uint32_t>(got[i]), std::bit_cast<std::uint32_t>(want[i]))
        << what << ", float " << i << ": " << got[i] << " against " << want[i];
}

TEST(FilmKernelsTest, SetUpGivesFilterTablesTapsAndTheLayoutOnEveryTarget) {
  const std::vector<std::int64_t> targets = detail::FilmKernelTargets();
  ASSERT_FALSE(targets.empty());
  // Margins 0 (box), 1 (the default Gaussian) and 2 (a wide Gaussian, Mitchell-Netravali).
  const std::pair<const char*, float> filters[] = {
      {"box", 0.0f}, {"gaussian", 0.0f}, {"gaussian", 3.3f}, {"mitchell", 0.0f}};
  for (const auto& [name, width] : filters) {
    FilterTable filter;
    std::string error;
    ASSERT_TRUE(FilterTable::Create(name, width, &filter, &error)) << error;
    ASSERT_TRUE(filter.Separable()) << name;
    // Sample counts below, at and between whole vectors of every target (4, 8, 16 lanes).
    for (const int spp : {1, 2, 3, 4, 5, 9, 15, 16, 17, 25, 33, 64}) {
      const SetupTile tile(77u + std::uint32_t(spp), 37, spp, filter.Margin());
      const SetupTile::Out want = tile.Reference(filter);
      for (const std::int64_t target : targets) {
        const ForcedTarget forced(target);
        ASSERT_EQ(detail::FilmKernelActiveTarget(), target) << hwy::TargetName(target);
        const SetupTile::Out got = tile.SetUp(filter);
        const std::string what = std::string(hwy::TargetName(target)) + ", " + name + " " +
                                 std::to_string(width) + ", " + std::to_string(spp) + " spp";
        ExpectSameBits(got.wx, want.wx, what + ", x taps");
        ExpectSameBits(got.wy, want.wy, what + ", y taps");
        ExpectSameBits(got.channels, want.channels, what + ", channels");
      }
    }
  }
}

}  // namespace
}  // namespace patchlight
