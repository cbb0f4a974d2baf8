// PixelAllocator (render/pixel_allocator.h): a buffer it sizes reads zero without being written,
// small or mapped, and otherwise behaves as a std::vector<float> does.
#include "render/image.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <numeric>

namespace patchlight {
namespace {

bool AllZero(const PixelBuffer& b) {
  return std::all_of(b.begin(), b.end(), [](float v) { return v == 0.0f; });
}

TEST(PixelAllocatorTest, FreshBuffersReadZero) {
  // Below and above the mapped size (1 MB = 262,144 floats), and an image's size.
  for (const size_t n :
       {size_t(1), size_t(1000), size_t(262143), size_t(262144), size_t(1920) * 1080 * 4}) {
    const PixelBuffer b(n);
    ASSERT_EQ(b.size(), n);
    EXPECT_TRUE(AllZero(b)) << n << " floats";
  }
  // Buffers freed after use and allocated again (the heap's and the kernel's recycling) still
  // read zero.
  for (int round = 0; round < 3; ++round) {
    for (const size_t n : {size_t(5000), size_t(600000)}) {
      {
        PixelBuffer used(n);
        std::iota(used.begin(), used.end(), 1.0f);
      }
      EXPECT_TRUE(AllZero(PixelBuffer(n))) << n << " floats, round " << round;
    }
  }
}

TEST(PixelAllocatorTest, BehavesAsAVectorOfFloats) {
  // Growing from a small buffer into a mapped one keeps the values and zeros the rest.
  PixelBuffer b(100);
  std::iota(b.begin(), b.end(), 1.0f);
  b.resize(400000);
  for (size_t i = 0; i < 100; ++i) ASSERT_EQ(b[i], float(i + 1));
  EXPECT_TRUE(std::all_of(b.begin() + 100, b.end(), [](float v) { return v == 0.0f; }));
  // assign, push_back, copies and comparison as usual.
  b.assign(300000, 0.5f);
  EXPECT_TRUE(std::all_of(b.begin(), b.end(), [](float v) { return v == 0.5f; }));
  b.push_back(2.0f);
  const PixelBuffer copy = b;
  EXPECT_TRUE(copy == b);
  EXPECT_EQ(copy.back(), 2.0f);
  b.clear();
  b.shrink_to_fit();
  EXPECT_TRUE(b.empty());
}

}  // namespace
}  // namespace patchlight
