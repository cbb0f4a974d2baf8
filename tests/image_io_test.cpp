// Image output: EXR round trip exact, PNG sRGB-encoded, failed writes leave nothing behind.
#include "render/image_io.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>

namespace patchlight {
namespace {

namespace fs = std::filesystem;

fs::path FreshDir(const std::string& name) {
  const fs::path dir = fs::path(PATCHLIGHT_TEST_OUTPUT_DIR) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

Image RandomImage(int w, int h, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> d(0.0f, 1.0f);
  Image img{w, h, std::vector<float>(size_t(w) * h * 4)};
  for (size_t p = 0; p < img.rgba.size(); p += 4) {
    const float a = d(rng);
    for (int c = 0; c < 3; ++c) img.rgba[p + c] = a * d(rng);  // premultiplied: c ≤ α
    img.rgba[p + 3] = a;
  }
  return img;
}

std::string Bytes(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

TEST(ImageIoTest, ExrRoundTripIsExact) {
  const fs::path dir = FreshDir("image_io_exr");
  const Image img = RandomImage(13, 7, 1);
  std::string error;
  ImageMetadata meta;
  meta.description = "patchlight render: test";
  ASSERT_TRUE(WriteImage((dir / "a.exr").string(), img, meta, &error)) << error;
  Image back;
  std::string description;
  ASSERT_TRUE(ReadImage((dir / "a.exr").string(), &back, &error, &description)) << error;
  EXPECT_EQ(back.width, 13);
  EXPECT_EQ(back.height, 7);
  EXPECT_TRUE(back.rgba == img.rgba);  // float EXR: bit-exact
  EXPECT_EQ(description, meta.description);
}

TEST(ImageIoTest, PngIsSrgbEncodedAndUnpremultiplied) {
  const fs::path dir = FreshDir("image_io_png");
  // Pixel 0: linear 0.5 opaque. Pixel 1: premultiplied 0.25 at α = 0.5 (straight 0.5).
  // Pixel 2: black transparent. Pixel 3: linear 1 opaque.
  Image img{4, 1, {0.5f, 0.5f, 0.5f, 1.0f, 0.25f, 0.25f, 0.25f, 0.5f, 0, 0, 0, 0, 1, 1, 1, 1}};
  for (const char* name : {"a.png", "a.TIF"}) {
    std::string error;
    ASSERT_TRUE(WriteImage((dir / name).string(), img, {}, &error)) << error;
    Image back;
    ASSERT_TRUE(ReadImage((dir / name).string(), &back, &error)) << error;
    ASSERT_EQ(back.width, 4);
    // sRGB(0.5) = 1.055·0.5^(1/2.4) − 0.055 = 0.7354 → 187.5/255; ±1 for rounding.
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(back.rgba[c] * 255.0f, 188.0f, 1.0f) << name;
      EXPECT_NEAR(back.rgba[4 + c] * 255.0f, 188.0f, 1.0f) << name;
      EXPECT_NEAR(back.rgba[12 + c] * 255.0f, 255.0f, 0.5f) << name;
    }
    EXPECT_NEAR(back.rgba[7] * 255.0f, 127.5f, 0.5f) << name;  // α = 0.5 stored as 127 or 128
    EXPECT_EQ(back.rgba[11], 0.0f) << name;
  }
}

TEST(ImageIoTest, FailedWritesLeaveNoFile) {
  const fs::path dir = FreshDir("image_io_fail");
  const Image img = RandomImage(4, 4, 2);
  std::string error;
  // Unknown extension: refused, nothing created.
  EXPECT_FALSE(WriteImage((dir / "a.xyz").string(), img, {}, &error));
  EXPECT_NE(error.find("a.xyz"), std::string::npos) << error;
  EXPECT_NE(error.find("extension"), std::string::npos) << error;
  // A folder that does not exist.
  error.clear();
  EXPECT_FALSE(WriteImage((dir / "missing" / "a.png").string(), img, {}, &error));
  EXPECT_FALSE(error.empty());
  EXPECT_TRUE(fs::is_empty(dir));

  // A good file is not replaced by a failed write (an image with the wrong value count).
  const fs::path good = dir / "good.png";
  ASSERT_TRUE(WriteImage(good.string(), img, {}, &error)) << error;
  const std::string before = Bytes(good);
  Image broken = img;
  broken.rgba.pop_back();
  EXPECT_FALSE(WriteImage(good.string(), broken, {}, &error));
  EXPECT_EQ(Bytes(good), before);
  // And no temporary is left beside it.
  int files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1);
}

TEST(ImageIoTest, WriteFailureInsideTheWriterLeavesNoTemporary) {
  // The target "folder" is a regular file: opening the temporary inside it fails in OIIO.
  const fs::path dir = FreshDir("image_io_fail2");
  const fs::path notADir = dir / "file";
  std::ofstream(notADir) << "x";
  std::string error;
  EXPECT_FALSE(WriteImage((notADir / "a.exr").string(), RandomImage(2, 2, 3), {}, &error));
  EXPECT_NE(error.find("a.exr"), std::string::npos) << error;
  int files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1);
}

}  // namespace
}  // namespace patchlight
