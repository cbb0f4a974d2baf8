// Image output: EXR round trip exact (with AOV channels), PNG/TIFF sRGB-encoded at 8 and 16
// bits, render settings in the metadata, failed writes leave nothing behind.
#include "render/io/image_io.h"
#include "tests/test_output.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <random>

namespace patchlight {
namespace {

namespace fs = std::filesystem;

using test::FreshDir;

Image RandomImage(int w, int h, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> d(0.0f, 1.0f);
  Image img{w, h, PixelBuffer(size_t(w) * h * 4)};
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

// sRGB encoding of a straight (un-premultiplied) linear value, the formula the writer applies.
double Srgb(double c) {
  c = std::clamp(c, 0.0, 1.0);
  return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
}

TEST(ImageIoTest, SixteenBitPngAndTiffMatchTheEightBitValues) {
  const fs::path dir = FreshDir("image_io_16");
  const Image img = RandomImage(37, 29, 4);
  for (const char* ext : {".png", ".tif"}) {
    Image back8, back16;
    std::string error;
    const std::string p8 = (dir / (std::string("a8") + ext)).string();
    const std::string p16 = (dir / (std::string("a16") + ext)).string();
    ASSERT_TRUE(WriteImage(p8, img, {}, ImageWriteOptions{.bits = 8}, &error)) << error;
    ASSERT_TRUE(WriteImage(p16, img, {}, ImageWriteOptions{.bits = 16}, &error)) << error;
    ASSERT_TRUE(ReadImage(p8, &back8, &error)) << error;
    ASSERT_TRUE(ReadImage(p16, &back16, &error)) << error;
    ASSERT_EQ(back16.rgba.size(), img.rgba.size());
    int finer = 0;
    for (size_t p = 0; p < img.rgba.size(); p += 4) {
      const double a = img.rgba[p + 3];
      for (int c = 0; c < 4; ++c) {
        const double want = c == 3 ? a : Srgb(a > 0.0 ? img.rgba[p + c] / a : 0.0);
        // 16-bit: half a code (0.5/65535) plus float rounding of the encoding (~1e-7).
        EXPECT_NEAR(back16.rgba[p + c], want, 0.5 / 65535 + 1e-6) << ext << " value " << p + c;
        // Against the 8-bit file: its half code, plus the 16-bit half code.
        EXPECT_NEAR(back16.rgba[p + c], back8.rgba[p + c], 0.5 / 255 + 0.5 / 65535 + 1e-6) << ext;
        const double code8 = back16.rgba[p + c] * 255.0;
        if (std::abs(code8 - std::round(code8)) > 0.01) ++finer;
      }
    }
    // A 16-bit file really holds more than 256 levels (random values almost never fall on
    // multiples of 1/255).
    EXPECT_GT(finer, int(img.rgba.size()) / 2) << ext;
  }
  std::string error;
  EXPECT_FALSE(
      WriteImage((dir / "b.png").string(), img, {}, ImageWriteOptions{.bits = 12}, &error));
  EXPECT_NE(error.find("8 or 16"), std::string::npos) << error;
  EXPECT_FALSE(fs::exists(dir / "b.png"));
}

TEST(ImageIoTest, ExrHoldsAovChannelsAcrossStrips) {
  const fs::path dir = FreshDir("image_io_aov");
  // More rows than one strip, not a multiple of it: the last strip is partial.
  const int w = 11, h = kWriteStripRows * 2 + 5;
  Image img = RandomImage(w, h, 5);
  img.aovChannels = {"Z", "patch", "uv.u"};
  std::mt19937 rng(6);
  std::uniform_real_distribution<float> d(-10.0f, 10.0f);
  img.aov.resize(size_t(w) * h * 3);
  for (float& v : img.aov) v = d(rng);
  img.aov[0] = std::numeric_limits<float>::infinity();  // the Z of "no surface"
  std::string error;
  const std::string path = (dir / "a.exr").string();
  ASSERT_TRUE(WriteImage(path, img, {}, &error)) << error;
  Image back;
  ASSERT_TRUE(ReadImage(path, &back, &error)) << error;
  EXPECT_TRUE(back.rgba == img.rgba);  // R, G, B, A stay the first four channels
  int rw = 0, rh = 0;
  std::vector<float> values;
  ASSERT_TRUE(ReadImageChannels(path, img.aovChannels, &rw, &rh, &values, &error)) << error;
  EXPECT_EQ(rw, w);
  EXPECT_EQ(rh, h);
  EXPECT_TRUE(values == img.aov);  // float: bit-exact, every strip in its place
  const std::vector<std::string> missing{"N.x"};
  EXPECT_FALSE(ReadImageChannels(path, missing, &rw, &rh, &values, &error));
  EXPECT_NE(error.find("N.x"), std::string::npos) << error;

  // PNG and TIFF cannot hold AOVs: refused, and nothing written.
  for (const char* name : {"a.png", "a.tif"}) {
    EXPECT_FALSE(WriteImage((dir / name).string(), img, {}, &error));
    EXPECT_NE(error.find(".exr"), std::string::npos) << error;
    EXPECT_FALSE(fs::exists(dir / name));
  }
}

TEST(ImageIoTest, RenderSettingsReadBackFromTheMetadata) {
  const fs::path dir = FreshDir("image_io_meta");
  RenderOptions options;
  options.samplesPerPixel = 10;  // rounds to 9 (3×3 strata)
  options.shadingRate = 0.5;
  options.filter = "box";
  CameraDesc camera;
  camera.eye = {1.0, -10.0, 5.5};
  const std::vector<std::string> models{"/home/someone/models/teapot.bpt", "builtin:sphere"};
  ImageMetadata meta{.description = "patchlight render: test",
                     .attributes = RenderAttributes(options, camera, models)};
  const Image img = RandomImage(8, 8, 7);
  for (const char* name : {"a.exr", "a.png"}) {
    std::string error;
    const std::string path = (dir / name).string();
    ASSERT_TRUE(WriteImage(path, img, meta, &error)) << error;
    std::vector<std::pair<std::string, std::string>> list;
    ASSERT_TRUE(ReadImageAttributes(path, &list, &error)) << error;
    std::map<std::string, std::string> attrs(list.begin(), list.end());
    EXPECT_EQ(attrs["ImageDescription"], "patchlight render: test") << name;
    EXPECT_EQ(attrs["Software"], "patchlight 0.1.0") << name;
    EXPECT_EQ(attrs["patchlight:mode"], "phong") << name;
    EXPECT_EQ(attrs["patchlight:spp"], "9") << name;
    EXPECT_EQ(attrs["patchlight:filter"], "box") << name;
    EXPECT_EQ(attrs["patchlight:projection"], "perspective") << name;
    EXPECT_EQ(std::stod(attrs["patchlight:shadingRate"]), 0.5) << name;
    EXPECT_EQ(std::stod(attrs["patchlight:fov"]), 40.0) << name;
    // The eye, as three numbers whatever the separator (EXR "1, -10, 5.5", PNG "1 -10 5.5").
    std::string eye = attrs["patchlight:eye"];
    std::replace(eye.begin(), eye.end(), ',', ' ');
    double x = 0, y = 0, z = 0;
    ASSERT_EQ(std::sscanf(eye.c_str(), "%lf %lf %lf", &x, &y, &z), 3) << name << ": " << eye;
    EXPECT_EQ(glm::dvec3(x, y, z), camera.eye) << name;
    // File names only: no folder of the user's machine in a shared image.
    EXPECT_EQ(attrs["patchlight:model"], "teapot.bpt, builtin:sphere") << name;
    for (const auto& [key, value] : list)
      EXPECT_EQ(value.find("/home/"), std::string::npos) << key << " = " << value;
  }
}

}  // namespace
}  // namespace patchlight
