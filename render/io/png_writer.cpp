// The PNG writer: strips encoded, filtered and deflated in parallel, one zlib stream.
#include "render/io/png_writer.h"

#include "render/io/image_encode.h"
#include "render/io/png_kernels.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_pipeline.h>
#include <tbb/task_arena.h>
#include <zlib.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

namespace patchlight {
namespace {

using Bytes = std::vector<uint8_t>;

// The row filters tried (0 None, 1 Sub, 2 Up, 3 Average, 4 Paeth; PNG spec §9.2) and the
// deflate strategy. Trying all five filters per row with Z_RLE was the best trade of time and
// size among the combinations measured (docs/performance.md): Z_RLE finds the runs the
// filters leave (flat background, smooth shading), and the zlib level barely matters with it,
// so levels up to kRleMaxLevel use it; above, zlib's default strategy trades time for size.
constexpr std::array<int, 5> kFilters = {0, 1, 2, 3, 4};
constexpr int kRleMaxLevel = 5;

void PutU32(Bytes& out, uint32_t v) {
  out.push_back(uint8_t(v >> 24));
  out.push_back(uint8_t(v >> 16));
  out.push_back(uint8_t(v >> 8));
  out.push_back(uint8_t(v));
}

// A chunk: length, type, data, CRC-32 over type and data (PNG spec §5.3).
void PutChunk(Bytes& out, const char type[4], const uint8_t* data, size_t size) {
  PutU32(out, uint32_t(size));
  out.insert(out.end(), type, type + 4);
  if (size > 0) out.insert(out.end(), data, data + size);
  uLong crc = crc32(0L, reinterpret_cast<const Bytef*>(type), 4);
  if (size > 0) crc = crc32_z(crc, data, size);
  PutU32(out, uint32_t(crc));
}

// A tEXt chunk: keyword (1–79 bytes, no NUL), a NUL, the text (no NUL). PNG wants Latin-1;
// like OpenImageIO, the bytes go in as they are. Longer keywords are cut at 79 bytes.
void PutText(Bytes& out, const std::string& key, const std::string& text) {
  Bytes data(key.begin(), key.begin() + std::min<size_t>(key.size(), 79));
  data.push_back(0);
  for (char c : text)
    if (c != '\0') data.push_back(uint8_t(c));
  PutChunk(out, "tEXt", data.data(), data.size());
}

// The header chunks up to the first IDAT: IHDR, the sRGB colour space (gAMA 1/2.2, sRGB intent
// 3, cHRM with the sRGB primaries and D65, as OpenImageIO writes them) and the text chunks.
Bytes Header(const Image& image, int bits, const ImageMetadata& metadata) {
  const int width = image.width, height = image.height;
  Bytes out = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  Bytes ihdr;
  PutU32(ihdr, uint32_t(width));
  PutU32(ihdr, uint32_t(height));
  // Bit depth, colour type 6 (RGBA), deflate, adaptive filtering, no interlace.
  ihdr.insert(ihdr.end(), {uint8_t(bits), 6, 0, 0, 0});
  PutChunk(out, "IHDR", ihdr.data(), ihdr.size());
  Bytes gama;
  PutU32(gama, 45455);  // 1/2.2 × 100000
  PutChunk(out, "gAMA", gama.data(), gama.size());
  const uint8_t intent = 3;  // absolute colorimetric
  PutChunk(out, "sRGB", &intent, 1);
  Bytes chrm;
  // White point D65 and the Rec. 709 primaries, × 100000 (PNG spec §11.3.3.5's sRGB values).
  for (uint32_t v : {31270u, 32900u, 64000u, 33000u, 30000u, 60000u, 15000u, 6000u})
    PutU32(chrm, v);
  PutChunk(out, "cHRM", chrm.data(), chrm.size());
  PutText(out, "Software", metadata.software);
  // OpenImageIO's PNG reader maps the standard keyword "Description" to ImageDescription.
  if (!metadata.description.empty()) PutText(out, "Description", metadata.description);
  for (const ImageAttribute& a : metadata.attributes)
    PutText(out, a.name, detail::AttributeText(a));
  PutText(out, "oiio:ColorSpace", "sRGB");
  if (image.IsRegion()) {
    // A region of a larger frame: its offset in the standard oFFs chunk (PNG extensions §4.1:
    // x, y as signed 32-bit, unit 0 = pixels; OpenImageIO reads it as the image's origin),
    // and the frame's size, which PNG has no chunk for, as text.
    Bytes offs;
    PutU32(offs, uint32_t(image.x));
    PutU32(offs, uint32_t(image.y));
    offs.push_back(0);
    PutChunk(out, "oFFs", offs.data(), offs.size());
    PutText(out, kPngFullWidthKey, std::to_string(image.FrameWidth()));
    PutText(out, kPngFullHeightKey, std::to_string(image.FrameHeight()));
  }
  return out;
}

// Filters one row into out[0..n] (the filter byte, then the residuals) with the filter of
// kFilters whose residuals have the smallest sum (the first of them on a tie).
void FilterRow(const uint8_t* row, const uint8_t* prev, size_t n, size_t bpp, uint8_t* out) {
  const std::array<uint64_t, detail::kPngFilterTypes> sums =
      detail::PngFilterSums(row, prev, n, bpp);
  int best = kFilters[0];
  for (size_t f = 1; f < kFilters.size(); ++f)
    if (sums[size_t(kFilters[f])] < sums[size_t(best)]) best = kFilters[f];
  out[0] = uint8_t(best);
  detail::PngFilterRow(best, row, prev, n, bpp, out + 1);
}

// One strip's result: its IDAT payload (raw deflate, Z_SYNC_FLUSH- or Z_FINISH-ended), the
// Adler-32 and length of the filtered bytes it compresses.
struct Strip {
  Bytes deflated;
  uLong adler = 1;
  size_t rawSize = 0;
  bool last = false;  // the image's last strip, which ends the zlib stream
  std::string error;
};

// Per-thread buffers and deflate state, reused from strip to strip (deflateReset instead of a
// fresh ~400 KB of zlib state, and no fresh pages to fault in for every strip).
struct Scratch {
  Bytes raw, filtered, out;
  z_stream z{};
  bool ready = false;
  Scratch() = default;
  Scratch(const Scratch&) : Scratch() {}  // enumerable_thread_specific copies the exemplar
  Scratch& operator=(const Scratch&) = delete;
  ~Scratch() {
    if (ready) deflateEnd(&z);
  }
};

class StripEncoder {
 public:
  StripEncoder(const Image& image, int bits, int level)
      : image_(image), bits_(bits), level_(level), rowBytes_(size_t(image.width) * bits / 2) {}

  // Rows [y0, y1) of the image: encode (plus row y0 − 1 for the Up/Average/Paeth filters),
  // filter, deflate. `last`: end the zlib stream's deflate data (BFINAL) instead of syncing.
  Strip Encode(int y0, int y1, bool last, Scratch& t) const {
    Strip s;
    s.last = last;
    const size_t n = rowBytes_, bpp = size_t(bits_) / 2, rows = size_t(y1 - y0);
    t.raw.resize(n * (rows + 1));  // row 0: the row above y0 (zeros above the image)
    if (y0 > 0)
      EncodeRow(y0 - 1, t.raw.data());
    else
      std::fill_n(t.raw.begin(), n, uint8_t(0));
    for (int y = y0; y < y1; ++y) EncodeRow(y, t.raw.data() + n * size_t(y - y0 + 1));

    t.filtered.resize((n + 1) * rows);
    for (size_t r = 0; r < rows; ++r) {
      const uint8_t* row = t.raw.data() + n * (r + 1);
      FilterRow(row, row - n, n, bpp, t.filtered.data() + (n + 1) * r);
    }
    s.rawSize = t.filtered.size();
    s.adler = adler32_z(1L, t.filtered.data(), t.filtered.size());

    // Raw deflate (negative window bits): the zlib header and Adler-32 are written once for the
    // whole image.
    z_stream& z = t.z;
    const int rcInit = t.ready ? deflateReset(&z)
                               : deflateInit2(&z, level_, Z_DEFLATED, -15, 8,
                                              level_ <= kRleMaxLevel ? Z_RLE : Z_DEFAULT_STRATEGY);
    if (rcInit != Z_OK) {
      s.error = "zlib: cannot start a deflate stream";
      return s;
    }
    t.ready = true;
    t.out.resize(deflateBound(&z, uLong(t.filtered.size())) + 16);
    z.next_in = t.filtered.data();
    z.avail_in = uInt(t.filtered.size());
    z.next_out = t.out.data();
    z.avail_out = uInt(t.out.size());
    const int rc = deflate(&z, last ? Z_FINISH : Z_SYNC_FLUSH);
    const bool ok = last ? rc == Z_STREAM_END : (rc == Z_OK && z.avail_in == 0);
    if (!ok) s.error = "zlib: deflate failed (" + std::to_string(rc) + ")";
    s.deflated.assign(t.out.begin(), t.out.begin() + std::ptrdiff_t(z.total_out));
    return s;
  }

 private:
  // One row to stored codes, 16-bit big-endian as PNG wants.
  void EncodeRow(int y, uint8_t* out) const {
    const float* rgba = image_.rgba.data() + size_t(y) * image_.width * 4;
    const size_t pixels = size_t(image_.width);
    if (bits_ == 8) {
      detail::EncodePixels(rgba, pixels, srgb8_, out);
      return;
    }
    uint16_t codes[256];
    for (size_t p0 = 0; p0 < pixels; p0 += 64) {
      const size_t count = std::min<size_t>(64, pixels - p0);
      detail::EncodePixels(rgba + p0 * 4, count, srgb8_, codes);
      for (size_t i = 0; i < count * 4; ++i) {
        out[(p0 * 4 + i) * 2] = uint8_t(codes[i] >> 8);
        out[(p0 * 4 + i) * 2 + 1] = uint8_t(codes[i]);
      }
    }
  }

  const Image& image_;
  int bits_;
  int level_;
  size_t rowBytes_;
  detail::Srgb8Table srgb8_;
};

struct FileCloser {
  void operator()(std::FILE* f) const {
    if (f) std::fclose(f);
  }
};

}  // namespace

bool WritePng(const std::string& path, const Image& image, const ImageMetadata& metadata, int bits,
              int compression, int threads, std::string* error) {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (bits != 8 && bits != 16)
    return fail("expected 8 or 16 bits per channel, got " + std::to_string(bits));
  const int level = std::clamp(compression, 0, 9);
  std::unique_ptr<std::FILE, FileCloser> file(std::fopen(path.c_str(), "wb"));
  if (!file) return fail(std::string("cannot create the file (") + std::strerror(errno) + ")");
  auto put = [&](const Bytes& b) {
    return std::fwrite(b.data(), 1, b.size(), file.get()) == b.size();
  };

  Bytes head = Header(image, bits, metadata);
  // The zlib header (RFC 1950): CMF 0x78 (deflate, 32 KB window), FLG with the level class
  // (0 fastest .. 3 maximum) and the check bits that make CMF·256 + FLG a multiple of 31.
  const int levelClass = level <= 1 ? 0 : level <= 5 ? 1 : level == 6 ? 2 : 3;
  const unsigned cmf = 0x78, flg0 = unsigned(levelClass) << 6;
  const unsigned flg = flg0 + (31 - (cmf * 256 + flg0) % 31) % 31;
  const std::array<uint8_t, 2> zlibHeader{uint8_t(cmf), uint8_t(flg)};
  PutChunk(head, "IDAT", zlibHeader.data(), zlibHeader.size());
  if (!put(head)) return fail(std::string("cannot write: ") + std::strerror(errno));

  const StripEncoder encoder(image, bits, level);
  tbb::enumerable_thread_specific<Scratch> scratch;
  const int strips = (image.height + kPngStripRows - 1) / kPngStripRows;
  // A pipeline: strips are encoded in parallel and written in order as they come, the writing
  // overlapping the next strips' encoding (batches of strips waited at every batch's slowest
  // strip: 1.3x from a second core instead of 1.8x). At most a few strips per thread are in
  // flight, so memory stays bounded by them.
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  const size_t inFlight = size_t(std::max(4, 2 * arena.max_concurrency()));
  int next = 0;
  uLong adler = 1;
  std::string failure;              // written by the last stage only
  std::atomic<bool> failed{false};  // read by the first, which runs beside it
  auto source = [&](tbb::flow_control& flow) {
    if (next == strips || failed.load(std::memory_order_relaxed)) flow.stop();
    return next++;
  };
  auto encode = [&](int index) {
    const int y0 = index * kPngStripRows, y1 = std::min(image.height, y0 + kPngStripRows);
    return encoder.Encode(y0, y1, index == strips - 1, scratch.local());
  };
  auto write = [&](Strip strip) {
    if (!failure.empty()) return;
    if (strip.error.empty()) {
      adler = adler32_combine(adler, strip.adler, z_off_t(strip.rawSize));
      // The zlib stream's Adler-32 (big-endian) follows the last deflate data.
      if (strip.last)
        for (int shift = 24; shift >= 0; shift -= 8)
          strip.deflated.push_back(uint8_t(adler >> shift));
      Bytes chunk;
      chunk.reserve(strip.deflated.size() + 16);
      PutChunk(chunk, "IDAT", strip.deflated.data(), strip.deflated.size());
      if (put(chunk)) return;
      strip.error = std::string("cannot write: ") + std::strerror(errno);
    }
    failure = strip.error;
    failed.store(true, std::memory_order_relaxed);
  };
  using tbb::filter_mode;
  arena.execute([&] {
    tbb::parallel_pipeline(inFlight,
                           tbb::make_filter<void, int>(filter_mode::serial_in_order, source) &
                               tbb::make_filter<int, Strip>(filter_mode::parallel, encode) &
                               tbb::make_filter<Strip, void>(filter_mode::serial_in_order, write));
  });
  if (!failure.empty()) return fail(failure);
  Bytes tail;
  PutChunk(tail, "IEND", nullptr, 0);
  if (!put(tail)) return fail(std::string("cannot write: ") + std::strerror(errno));
  std::FILE* f = file.release();
  if (std::fflush(f) != 0 || std::ferror(f)) {
    std::fclose(f);
    return fail(std::string("cannot write: ") + std::strerror(errno));
  }
  if (std::fclose(f) != 0) return fail(std::string("cannot write: ") + std::strerror(errno));
  return true;
}

}  // namespace patchlight
