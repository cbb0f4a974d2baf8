// The native PNG writer against OpenImageIO's: the same pixel values and metadata when both
// files are read back through OpenImageIO, a valid zlib stream (Adler-32 and CRCs), the same
// bytes whatever the thread count, the 8-bit table equal to the binary search it replaces.
#include "render/io/png_writer.h"
#include "render/io/image_encode.h"
#include "render/io/image_io.h"
#include "tests/test_output.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <random>

namespace patchlight {
namespace {

namespace fs = std::filesystem;

using test::FreshDir;

std::string FileBytes(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

// Premultiplied random RGBA with a transparent border column and flat runs, so every filter
// type gets chosen somewhere and the α = 0 and α = 1 paths are both taken.
Image TestImage(int w, int h, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> d(0.0f, 1.0f);
  Image img{w, h, PixelBuffer(size_t(w) * h * 4, 0.0f)};
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      float* p = img.Pixel(x, y);
      if (x == 0) continue;  // transparent black
      const bool flat = (y / 3) % 2 == 0 && x < w / 2;
      const float a = flat ? 1.0f : d(rng);
      for (int c = 0; c < 3; ++c) p[c] = flat ? 0.25f * float(c) : a * d(rng);
      p[3] = a;
    }
  }
  return img;
}

// What WriteImage wrote before the native writer: OpenImageIO's PNG writer with the same
// spec and the same encoded values (detail::EncodePixels), text attributes.
void WriteWithOiio(const std::string& path, const Image& image, const ImageMetadata& meta,
                   int bits) {
  OIIO::ImageSpec spec(image.width, image.height, 4,
                       bits == 16 ? OIIO::TypeDesc::UINT16 : OIIO::TypeDesc::UINT8);
  spec.alpha_channel = 3;
  spec.attribute("Software", meta.software);
  if (!meta.description.empty()) spec.attribute("ImageDescription", meta.description);
  for (const ImageAttribute& a : meta.attributes) spec.attribute(a.name, detail::AttributeText(a));
  spec.attribute("oiio:UnassociatedAlpha", 1);
  spec.attribute("oiio:ColorSpace", "sRGB");
  auto out = OIIO::ImageOutput::create("png");
  ASSERT_TRUE(out && out->open(path, spec)) << OIIO::geterror();
  const detail::Srgb8Table table;
  const size_t n = size_t(image.width) * image.height;
  bool ok = false;
  if (bits == 16) {
    std::vector<uint16_t> codes(n * 4);
    detail::EncodePixels(image.rgba.data(), n, table, codes.data());
    ok = out->write_image(OIIO::TypeDesc::UINT16, codes.data());
  } else {
    std::vector<uint8_t> codes(n * 4);
    detail::EncodePixels(image.rgba.data(), n, table, codes.data());
    ok = out->write_image(OIIO::TypeDesc::UINT8, codes.data());
  }
  ASSERT_TRUE(ok && out->close()) << out->geterror();
}

// A file's stored codes (as 16-bit integers, 8-bit k read as k) and its attributes as text.
struct Decoded {
  int width = 0, height = 0, bits = 0;
  std::vector<uint16_t> codes;
  std::map<std::string, std::string> attributes;
};

Decoded ReadWithOiio(const std::string& path) {
  Decoded d;
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(path, &config);
  EXPECT_TRUE(in) << OIIO::geterror();
  if (!in) return d;
  const OIIO::ImageSpec& spec = in->spec();
  d.width = spec.width;
  d.height = spec.height;
  d.bits = int(spec.format.size()) * 8;
  d.codes.resize(size_t(spec.width) * spec.height * spec.nchannels);
  if (d.bits == 16) {
    EXPECT_TRUE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT16, d.codes.data()));
  } else {
    std::vector<uint8_t> bytes(d.codes.size());
    EXPECT_TRUE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, bytes.data()));
    d.codes.assign(bytes.begin(), bytes.end());
  }
  for (const OIIO::ParamValue& p : spec.extra_attribs)
    d.attributes[p.name().string()] =
        p.type() == OIIO::TypeString ? p.get_string() : OIIO::ImageSpec::metadata_val(p);
  return d;
}

ImageMetadata TestMetadata() {
  RenderOptions options;
  options.samplesPerPixel = 9;
  CameraDesc camera;
  camera.eye = {1.0, -10.0, 5.5};
  const std::vector<std::string> models{"teapot.bpt"};
  return ImageMetadata{.description = "patchlight render: a test, with, commas",
                       .attributes = RenderAttributes(options, camera, models)};
}

TEST(PngWriterTest, DecodesLikeOpenImageIOsPng) {
  const fs::path dir = FreshDir("png_writer_oiio");
  const ImageMetadata meta = TestMetadata();
  // Sizes: a single pixel, one column, exactly two strips, two strips and one row, and a wide
  // image of many strips with an odd width.
  const std::vector<std::pair<int, int>> sizes = {
      {1, 1}, {1, 9}, {13, 2 * kPngStripRows}, {7, 2 * kPngStripRows + 1}, {301, 157}};
  uint32_t seed = 10;
  for (const auto& [w, h] : sizes) {
    const Image img = TestImage(w, h, seed++);
    for (int bits : {8, 16}) {
      const std::string ours = (dir / ("ours" + std::to_string(bits) + ".png")).string();
      const std::string theirs = (dir / ("oiio" + std::to_string(bits) + ".png")).string();
      std::string error;
      ASSERT_TRUE(WriteImage(ours, img, meta, ImageWriteOptions{.bits = bits}, &error)) << error;
      WriteWithOiio(theirs, img, meta, bits);
      const Decoded a = ReadWithOiio(ours), b = ReadWithOiio(theirs);
      ASSERT_EQ(a.width, w);
      ASSERT_EQ(a.height, h);
      EXPECT_EQ(a.bits, bits);
      EXPECT_EQ(b.bits, bits);
      // Exact: the same codes, 8 or 16 bit, every pixel.
      EXPECT_TRUE(a.codes == b.codes) << w << "x" << h << " " << bits << " bits";
      // The same metadata as OpenImageIO reports it (names and values).
      EXPECT_EQ(a.attributes, b.attributes) << w << "x" << h << " " << bits << " bits";
      EXPECT_EQ(a.attributes.at("ImageDescription"), meta.description);
      EXPECT_EQ(a.attributes.at("patchlight:spp"), "9");
      EXPECT_EQ(a.attributes.at("oiio:ColorSpace"), "sRGB");
    }
  }
}

// Reads the chunks of a PNG, checking every CRC; returns the IDAT payloads concatenated.
std::string IdatStream(const std::string& png, std::vector<std::string>* types) {
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  std::string idat;
  size_t at = 8;
  while (at + 12 <= png.size()) {
    const auto* u = reinterpret_cast<const unsigned char*>(png.data() + at);
    const uint32_t length =
        uint32_t(u[0]) << 24 | uint32_t(u[1]) << 16 | uint32_t(u[2]) << 8 | u[3];
    const std::string type = png.substr(at + 4, 4);
    EXPECT_LE(at + 12 + length, png.size());
    const auto* body = reinterpret_cast<const Bytef*>(png.data() + at + 4);
    const uLong crc = crc32(0L, body, uInt(4 + length));
    const auto* c = u + 8 + length;
    const uint32_t stored =
        uint32_t(c[0]) << 24 | uint32_t(c[1]) << 16 | uint32_t(c[2]) << 8 | c[3];
    EXPECT_EQ(crc, stored) << type << " at byte " << at;
    types->push_back(type);
    if (type == "IDAT") idat += png.substr(at + 8, length);
    at += 12 + length;
  }
  EXPECT_EQ(at, png.size());
  return idat;
}

TEST(PngWriterTest, IsOneValidZlibStreamAndTheSameBytesForAnyThreadCount) {
  const fs::path dir = FreshDir("png_writer_stream");
  const int w = 97, h = 5 * kPngStripRows + 3;  // several batches' worth of strips on 1 thread
  const Image img = TestImage(w, h, 3);
  for (int bits : {8, 16}) {
    std::string bytes[2];
    int k = 0;
    for (int threads : {1, 3}) {
      const fs::path path = dir / std::string("t").append(std::to_string(threads)).append(".png");
      std::string error;
      ASSERT_TRUE(WritePng(path.string(), img, TestMetadata(), bits, 4, threads, &error)) << error;
      bytes[k++] = FileBytes(path);
    }
    EXPECT_TRUE(bytes[0] == bytes[1]) << bits << " bits: 1 and 3 threads wrote different files";

    std::vector<std::string> types;
    const std::string stream = IdatStream(bytes[0], &types);
    ASSERT_GE(types.size(), 3u);
    EXPECT_EQ(types.front(), "IHDR");
    EXPECT_EQ(types.back(), "IEND");
    // uncompress checks the zlib header and the combined Adler-32 of the whole stream.
    const size_t rawSize = size_t(h) * (1 + size_t(w) * 4 * bits / 8);
    std::vector<Bytef> raw(rawSize + 1);
    uLongf got = uLongf(raw.size());
    ASSERT_EQ(uncompress(raw.data(), &got, reinterpret_cast<const Bytef*>(stream.data()),
                         uLong(stream.size())),
              Z_OK);
    EXPECT_EQ(got, rawSize);
    // Every row starts with a filter type 0..4, and the heuristic used more than one.
    std::array<int, 5> used{};
    for (int y = 0; y < h; ++y) {
      const int type = raw[size_t(y) * (rawSize / h)];
      ASSERT_LE(type, 4) << "row " << y;
      ++used[size_t(type)];
    }
    EXPECT_GT(std::count_if(used.begin(), used.end(), [](int n) { return n > 0; }), 1);

    // Other zlib levels (0 stored, 9 the default strategy): other bytes, the same filtered
    // rows once inflated (filters do not depend on the level).
    raw.resize(got);
    for (int level : {0, 9}) {
      const fs::path path = dir / std::string("level").append(std::to_string(level)).append(".png");
      std::string error;
      ASSERT_TRUE(WritePng(path.string(), img, TestMetadata(), bits, level, 0, &error)) << error;
      std::vector<std::string> other;
      const std::string s = IdatStream(FileBytes(path), &other);
      std::vector<Bytef> back(rawSize + 1);
      uLongf n = uLongf(back.size());
      ASSERT_EQ(
          uncompress(back.data(), &n, reinterpret_cast<const Bytef*>(s.data()), uLong(s.size())),
          Z_OK)
          << "level " << level;
      back.resize(n);
      EXPECT_TRUE(back == raw) << "level " << level;
    }
  }
}

TEST(PngWriterTest, TheEightBitTableEqualsTheBinarySearch) {
  const detail::Srgb8Table table;
  // Around every decision level t_k = decode((k − ½)/255): the level itself and 4 floats on
  // each side, where a bin table would go wrong first.
  for (int k = 1; k <= 255; ++k) {
    const double e = (k - 0.5) / 255.0;
    float c = float(e <= 0.04045 ? e / 12.92 : std::pow((e + 0.055) / 1.055, 2.4));
    for (int i = 0; i < 4; ++i) c = std::nextafter(c, 0.0f);
    for (int i = 0; i < 9; ++i, c = std::nextafter(c, 2.0f))
      ASSERT_EQ(int(table(c)), int(table.BySearch(c))) << "c = " << c;
  }
  std::mt19937 rng(42);
  std::uniform_real_distribution<float> d(-0.1f, 1.1f);
  for (int i = 0; i < 1000000; ++i) {
    const float c = d(rng);
    ASSERT_EQ(int(table(c)), int(table.BySearch(c))) << "c = " << c;
  }
  // And the rounding it stands for: round(255·encode(c)) away from ties (1e-4 of a code:
  // float rounding of the formula).
  for (int i = 0; i < 100000; ++i) {
    const float c = std::uniform_real_distribution<float>(0.0f, 1.0f)(rng);
    const double code = 255.0 * detail::SrgbEncode(c);
    if (std::abs(code - std::floor(code) - 0.5) < 1e-4) continue;
    ASSERT_EQ(int(table(c)), int(std::lround(code))) << "c = " << c;
  }
  EXPECT_EQ(table(std::numeric_limits<float>::quiet_NaN()), 0);
  EXPECT_EQ(table(-1.0f), 0);
  EXPECT_EQ(table(1.0f), 255);
  EXPECT_EQ(table(std::numeric_limits<float>::infinity()), 255);
}

TEST(PngWriterTest, ErrorsAreOneLineAndLeaveNoFile) {
  const fs::path dir = FreshDir("png_writer_errors");
  const Image img = TestImage(4, 4, 1);
  std::string error;
  EXPECT_FALSE(WritePng((dir / "no" / "a.png").string(), img, {}, 8, 4, 0, &error));
  EXPECT_NE(error.find("cannot create the file"), std::string::npos) << error;
  EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  EXPECT_FALSE(WritePng((dir / "b.png").string(), img, {}, 12, 4, 0, &error));
  EXPECT_NE(error.find("8 or 16"), std::string::npos) << error;
  EXPECT_FALSE(fs::exists(dir / "b.png"));
}

// A write that fails part way (a full device) stops the strip pipeline and reports it in one
// line, on one thread and on several: the writer stage records the failure, the source stops
// handing out strips, and nothing after the failed strip is written.
TEST(PngWriterTest, AFailedWriteStopsThePipeline) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  const Image img = TestImage(512, 700, 3);  // noise: far more than stdio's buffer
  for (int threads : {1, 2, 4}) {
    std::string error;
    EXPECT_FALSE(WritePng("/dev/full", img, {}, 8, 4, threads, &error)) << threads;
    EXPECT_NE(error.find("cannot write"), std::string::npos) << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  }
}

}  // namespace
}  // namespace patchlight
