// The PNG writer's row filters (render/io/png_kernels.h) on every Highway target this build
// has and this CPU runs: the five filters' sums of |residual| and the chosen filter's bytes
// equal the scalar rule's, for rows of every length around the vector widths, both pixel
// sizes (8-bit RGBA: 4 bytes, 16-bit: 8) and rows of noise, runs and extreme bytes.
#include "render/io/png_kernels.h"
#include "tests/forced_target.h"

#include <gtest/gtest.h>
#include <hwy/targets.h>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace patchlight {
namespace {

// Row pairs (row, the row above) of n bytes: noise, smooth ramps with runs, and 0/255 bytes
// (the largest residuals and Paeth's ties).
std::vector<std::vector<uint8_t>> Rows(size_t n, std::mt19937& rng) {
  std::uniform_int_distribution<int> byte(0, 255), coin(0, 1);
  std::vector<uint8_t> noise(n), ramp(n), extreme(n);
  for (size_t i = 0; i < n; ++i) {
    noise[i] = uint8_t(byte(rng));
    ramp[i] = uint8_t((i / 7) * 3 + (i % 4 == 0 ? 1 : 0));
    extreme[i] = coin(rng) ? 255 : 0;
  }
  return {noise, ramp, extreme};
}

TEST(PngKernelsTest, FiltersAreTheScalarRuleOnEveryTarget) {
  const std::vector<std::int64_t> targets = detail::PngFilterTargets();
  ASSERT_FALSE(targets.empty());
  std::mt19937 rng(2026);
  std::vector<size_t> lengths;
  for (size_t n = 0; n <= 140; ++n) lengths.push_back(n);
  for (const size_t n : {255u * 32u, 255u * 32u + 9u, 5120u, 30720u}) lengths.push_back(n);
  size_t cases = 0;
  for (const size_t n : lengths) {
    const std::vector<std::vector<uint8_t>> rows = Rows(n, rng);
    for (const size_t bpp : {size_t(4), size_t(8)}) {
      for (size_t r = 0; r < rows.size(); ++r) {
        const uint8_t* row = rows[r].data();
        const uint8_t* prev = rows[(r + 1) % rows.size()].data();
        const auto expected = detail::PngFilterSumsScalar(row, prev, n, bpp);
        for (const std::int64_t target : targets) {
          const ForcedTarget forced(target);
          ASSERT_EQ(detail::PngFilterActiveTarget(), target) << hwy::TargetName(target);
          const std::string what = std::string(hwy::TargetName(target)) + ", " + std::to_string(n) +
                                   " bytes, " + std::to_string(bpp) + " per pixel, row kind " +
                                   std::to_string(r);
          ASSERT_EQ(detail::PngFilterSums(row, prev, n, bpp), expected) << what;
          for (int type = 0; type < detail::kPngFilterTypes; ++type) {
            std::vector<uint8_t> out(n + 1, 0xAB);
            detail::PngFilterRow(type, row, prev, n, bpp, out.data());
            for (size_t i = 0; i < n; ++i)
              ASSERT_EQ(out[i], detail::PngResidual(type, row, prev, i, bpp))
                  << what << ", filter " << type << ", byte " << i;
            ASSERT_EQ(out[n], 0xAB) << what << ": wrote past the row";
          }
          ++cases;
        }
      }
    }
  }
  RecordProperty("cases", int(cases));
}

}  // namespace
}  // namespace patchlight
