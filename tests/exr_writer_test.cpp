// The EXR writer of the OpenEXR module (render/io/exr_module.h) against OpenImageIO's EXR
// writer, the one it replaced (still reachable through the OpenImageIO module): the same bytes,
// and, read back through OpenImageIO, the same pixels bit for bit, the same channel names,
// windows and typed attributes, and the same list of every attribute OpenImageIO reports
// (compression, DateTime, screen window, ...). Two writes of one image are the same bytes,
// DateTime follows $SOURCE_DATE_EPOCH, and a missing module is refused in one line.
// (tests/oiio_module_test.cpp checks that an EXR render loads no OpenImageIO.)
#include "render/io/exr_module.h"
#include "render/io/image_io.h"
#include "render/io/oiio_module.h"
#include "tests/test_output.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <span>
#include <string>
#include <vector>

namespace patchlight {
namespace {

namespace fs = std::filesystem;

using test::FreshDir;

// unit_tests is not next to the modules: name them unless the environment already does (ctest
// sets the OpenImageIO one, tests/CMakeLists.txt). Registered before main, run before any test
// of the binary, so every test that writes an EXR finds the module.
class ModulesEnvironment : public testing::Environment {
 public:
  void SetUp() override {
    setenv(kExrModuleEnv, PATCHLIGHT_TEST_EXR_MODULE, 0);
    setenv(kOiioModuleEnv, PATCHLIGHT_TEST_OIIO_MODULE, 0);
  }
};
[[maybe_unused]] testing::Environment* const kModulesEnvironment =
    testing::AddGlobalTestEnvironment(new ModulesEnvironment);

std::string Bytes(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

// Random floats over many magnitudes and both signs (AOVs hold depths, normals, positions),
// RGBA premultiplied; rows taller than OpenEXR's 16-row ZIP blocks and OpenImageIO's 64-row
// strips, so block and strip edges are crossed.
Image TestImage(int w, int h, std::vector<std::string> aovs, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::uniform_real_distribution<float> wide(-1e4f, 1e4f);
  Image img{w, h, PixelBuffer(size_t(w) * h * 4)};
  for (size_t p = 0; p < img.rgba.size(); p += 4) {
    const float a = unit(rng);
    for (int c = 0; c < 3; ++c) img.rgba[p + c] = a * unit(rng);
    img.rgba[p + 3] = a;
  }
  img.aovChannels = std::move(aovs);
  img.aov.resize(size_t(w) * h * img.aovChannels.size());
  for (float& v : img.aov) v = wide(rng) * unit(rng) * unit(rng);
  return img;
}

ImageMetadata TestMetadata() {
  ImageMetadata m;
  m.software = "patchlight test";
  m.description = "teapot, 16 spp, per-pixel shading";
  m.attributes = {{"patchlight:spp", 16},
                  {"patchlight:shadingRate", 0.25f},
                  {"patchlight:mode", std::string("shaded")},
                  {"patchlight:eye", glm::vec3(1.0f, -10.0f, 5.5f)}};
  return m;
}

bool SameBits(std::span<const float> a, std::span<const float> b) {
  // memcmp's pointers must not be null, even for 0 bytes: empty vectors (no AOVs) are equal.
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0);
}

// Writes `image` through WriteImage (the OpenEXR module) and through OpenImageIO's writer, and
// holds what OpenImageIO reads back from the two files to each other and to the image.
void ExpectSameAsOpenImageIO(const fs::path& dir, const Image& image, const std::string& name) {
  SCOPED_TRACE(name);
  const ImageMetadata meta = TestMetadata();
  const std::string ours = (dir / (name + ".exr")).string();
  const std::string theirs = (dir / (name + "_oiio.exr")).string();
  std::string error;
  ASSERT_TRUE(WriteImage(ours, image, meta, &error)) << error;
  const OiioModule* oiio = LoadOiioModule(&error);
  ASSERT_NE(oiio, nullptr) << error;
  ASSERT_TRUE(oiio->Write(theirs, "openexr", image, meta, 32, &error)) << error;
  // The same header and OpenEXR library underneath: with OpenImageIO 2.4 and OpenEXR 3.1
  // (Debian 12) the two files are the same bytes. The checks below say what differs if a
  // later OpenImageIO writes its header otherwise.
  EXPECT_EQ(Bytes(ours), Bytes(theirs));

  Image a, b;
  ImageFileInfo ia, ib;
  ASSERT_TRUE(ReadRenderedImage(ours, &a, &ia, &error)) << error;
  ASSERT_TRUE(ReadRenderedImage(theirs, &b, &ib, &error)) << error;
  // Float in, float out: every value bit for bit, against the image and the other file.
  EXPECT_TRUE(SameBits(a.rgba, image.rgba));
  EXPECT_TRUE(SameBits(b.rgba, a.rgba));
  EXPECT_TRUE(SameBits(b.aov, a.aov));
  EXPECT_EQ(b.aovChannels, a.aovChannels);
  // OpenImageIO lists a file's channels in its own order (layers after the unlayered ones,
  // whoever wrote the file), so the AOVs are read back by name, in the image's order.
  std::vector<std::string> names = a.aovChannels, expected = image.aovChannels;
  std::sort(names.begin(), names.end());
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(names, expected);
  if (!image.aovChannels.empty()) {
    int w = 0, h = 0;
    std::vector<float> values;
    ASSERT_TRUE(ReadImageChannels(ours, image.aovChannels, &w, &h, &values, &error)) << error;
    EXPECT_TRUE(SameBits(values, image.aov));
  }
  // The region's place in the frame (data and display windows).
  for (const Image* r : {&a, &b}) {
    EXPECT_EQ(r->width, image.width);
    EXPECT_EQ(r->height, image.height);
    EXPECT_EQ(r->x, image.x);
    EXPECT_EQ(r->y, image.y);
    EXPECT_EQ(r->FrameWidth(), image.FrameWidth());
    EXPECT_EQ(r->FrameHeight(), image.FrameHeight());
  }
  EXPECT_EQ(ia.format, "openexr");
  EXPECT_EQ(ia.bits, 32);
  EXPECT_EQ(ia.metadata.software, meta.software);
  EXPECT_EQ(ia.metadata.description, meta.description);
  ASSERT_EQ(ia.metadata.attributes.size(), meta.attributes.size());
  for (size_t i = 0; i < meta.attributes.size(); ++i) {
    // OpenEXR keeps attributes sorted by name; the test's are given in another order.
    bool found = false;
    for (const ImageAttribute& got : ia.metadata.attributes)
      if (got.name == meta.attributes[i].name) {
        found = true;
        EXPECT_TRUE(got.value == meta.attributes[i].value) << got.name;  // types kept too
      }
    EXPECT_TRUE(found) << meta.attributes[i].name;
  }
  ASSERT_EQ(ib.metadata.attributes.size(), ia.metadata.attributes.size());
  for (size_t i = 0; i < ia.metadata.attributes.size(); ++i) {
    EXPECT_EQ(ib.metadata.attributes[i].name, ia.metadata.attributes[i].name);
    EXPECT_TRUE(ib.metadata.attributes[i].value == ia.metadata.attributes[i].value);
  }
  // Everything OpenImageIO sees in the two headers, as text, in its order.
  std::vector<std::pair<std::string, std::string>> ta, tb;
  ASSERT_TRUE(ReadImageAttributes(ours, &ta, &error)) << error;
  ASSERT_TRUE(ReadImageAttributes(theirs, &tb, &error)) << error;
  EXPECT_EQ(ta, tb);
}

TEST(ExrWriterTest, ReadsBackAsOpenImageIOsWriterDid) {
  const fs::path dir = FreshDir("exr_writer_same");
  // The whole frame, RGBA only: a single row, a single column, and 70 rows (blocks and strips).
  ExpectSameAsOpenImageIO(dir, TestImage(37, 1, {}, 1), "row");
  ExpectSameAsOpenImageIO(dir, TestImage(1, 23, {}, 2), "column");
  ExpectSameAsOpenImageIO(dir, TestImage(45, 70, {}, 3), "rgba");
  // Every AOV channel name the renderer writes (render/aov.cpp), layers included.
  ExpectSameAsOpenImageIO(
      dir,
      TestImage(29, 70,
                {"Z", "N.x", "N.y", "N.z", "P.x", "P.y", "P.z", "uv.u", "uv.v", "patch", "error"},
                4),
      "aovs");
  // A region (render --region): the data window at (13, 7) inside a 100x90 display window,
  // and one touching the frame's far corner.
  Image region = TestImage(40, 70, {"Z"}, 5);
  region.x = 13;
  region.y = 7;
  region.fullWidth = 100;
  region.fullHeight = 90;
  ExpectSameAsOpenImageIO(dir, region, "region");
  Image corner = TestImage(3, 2, {}, 6);
  corner.x = 97;
  corner.y = 88;
  corner.fullWidth = 100;
  corner.fullHeight = 90;
  ExpectSameAsOpenImageIO(dir, corner, "corner");
}

TEST(ExrWriterTest, SameImageSameBytesAndDateTimeFromTheEnvironment) {
  const fs::path dir = FreshDir("exr_writer_bytes");
  const Image image = TestImage(31, 40, {"Z", "uv.u", "uv.v"}, 7);
  const ImageMetadata meta = TestMetadata();
  const char* saved = std::getenv("SOURCE_DATE_EPOCH");
  const std::string restore = saved ? saved : "";
  std::string error;
  unsetenv("SOURCE_DATE_EPOCH");
  ASSERT_TRUE(WriteImage((dir / "a.exr").string(), image, meta, &error)) << error;
  ASSERT_TRUE(WriteImage((dir / "b.exr").string(), image, meta, &error)) << error;
  setenv("SOURCE_DATE_EPOCH", "86400", 1);  // one day after the epoch
  ASSERT_TRUE(WriteImage((dir / "c.exr").string(), image, meta, &error)) << error;
  if (saved)
    setenv("SOURCE_DATE_EPOCH", restore.c_str(), 1);
  else
    unsetenv("SOURCE_DATE_EPOCH");
  EXPECT_FALSE(Bytes(dir / "a.exr").empty());
  EXPECT_EQ(Bytes(dir / "a.exr"), Bytes(dir / "b.exr"));
  auto dateTime = [&](const char* file) {
    std::vector<std::pair<std::string, std::string>> attributes;
    EXPECT_TRUE(ReadImageAttributes((dir / file).string(), &attributes, &error)) << error;
    for (const auto& [name, value] : attributes)
      if (name == "DateTime") return value;
    return std::string("(none)");
  };
  EXPECT_EQ(dateTime("a.exr"), "1970:01:01 00:00:00");
  EXPECT_EQ(dateTime("c.exr"), "1970:01:02 00:00:00");
}

TEST(ExrWriterTest, AnyNumberOfThreadsWritesTheSameBytes) {
  // OpenEXR compresses blocks on its worker threads and the calling thread writes them in
  // order: 1, 2 and 5 threads (more than this machine's cores) give one file. 300 rows: 19
  // ZIP blocks, the last one short.
  const fs::path dir = FreshDir("exr_writer_threads");
  const Image image = TestImage(70, 300, {"Z"}, 11);
  const ImageMetadata meta = TestMetadata();
  std::string error;
  std::vector<std::string> files;
  for (int threads : {1, 2, 5}) {
    const fs::path path = dir / ("t" + std::to_string(threads) + ".exr");
    ASSERT_TRUE(
        WriteImage(path.string(), image, meta, ImageWriteOptions{.threads = threads}, &error))
        << error;
    files.push_back(Bytes(path));
  }
  EXPECT_FALSE(files[0].empty());
  EXPECT_EQ(files[0], files[1]);
  EXPECT_EQ(files[0], files[2]);
}

TEST(ExrWriterTest, AMissingModuleIsRefusedInOneLine) {
  const fs::path dir = FreshDir("exr_writer_missing");
  std::string error;
  EXPECT_EQ(detail::LoadExrModuleFrom((dir / "none.so").string(), &error), nullptr);
  EXPECT_NE(error.find(kExrModuleFile), std::string::npos) << error;
  EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  // The search's first place is the program's folder.
  const std::vector<std::string> candidates = detail::ExrModuleCandidates();
  ASSERT_FALSE(candidates.empty());
  EXPECT_EQ(fs::path(candidates.front()).filename(), kExrModuleFile);
}

}  // namespace
}  // namespace patchlight
