// patchlight — render: the PNG writer's row filters (PNG spec §9.2: 0 None, 1 Sub, 2 Up,
// 3 Average, 4 Paeth). The scalar rule is here; render/io/png_kernels.cpp computes the same
// integers a vector of bytes at a time, one kernel per Highway target picked at run time, so
// the writer's choice of filter and its bytes are the same on every CPU.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

namespace patchlight::detail {

inline constexpr int kPngFilterTypes = 5;

// Paeth predictor (PNG spec §9.4): the one of a (left), b (up), c (up-left) closest to a+b−c.
inline uint8_t Paeth(int a, int b, int c) {
  const int p = a + b - c;
  const int pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  if (pa <= pb && pa <= pc) return uint8_t(a);
  return pb <= pc ? uint8_t(b) : uint8_t(c);
}

// The residual of filter `type` at byte i of a row: the byte minus its prediction from a
// (left, i − bpp), b (up) and c (up-left). `prev` is the previous row's raw bytes (zeros above
// the first row), `bpp` bytes per pixel.
inline uint8_t PngResidual(int type, const uint8_t* row, const uint8_t* prev, size_t i,
                           size_t bpp) {
  const int a = i >= bpp ? row[i - bpp] : 0, b = prev[i], c = i >= bpp ? prev[i - bpp] : 0;
  switch (type) {
    case 0:
      return row[i];
    case 1:
      return uint8_t(row[i] - a);
    case 2:
      return uint8_t(row[i] - b);
    case 3:
      return uint8_t(row[i] - ((a + b) >> 1));
    default:
      return uint8_t(row[i] - Paeth(a, b, c));
  }
}

/// Adds |residual as a signed byte| of byte i to each filter type's sum.
inline void AddPngResiduals(const uint8_t* row, const uint8_t* prev, size_t i, size_t bpp,
                            std::array<uint64_t, kPngFilterTypes>& sums) {
  for (int type = 0; type < kPngFilterTypes; ++type)
    sums[size_t(type)] += uint64_t(std::abs(int(int8_t(PngResidual(type, row, prev, i, bpp)))));
}

/// Per filter type, Σ|residual as a signed byte| over the row's n bytes: libpng's heuristic
/// for choosing a row's filter (the smallest sum tends to deflate best). The scalar rule.
inline std::array<uint64_t, kPngFilterTypes> PngFilterSumsScalar(const uint8_t* row,
                                                                 const uint8_t* prev, size_t n,
                                                                 size_t bpp) {
  std::array<uint64_t, kPngFilterTypes> sums{};
  for (size_t i = 0; i < n; ++i) AddPngResiduals(row, prev, i, bpp, sums);
  return sums;
}

/// PngFilterSumsScalar, every filter in one pass of vectors (the same integers).
std::array<uint64_t, kPngFilterTypes> PngFilterSums(const uint8_t* row, const uint8_t* prev,
                                                    size_t n, size_t bpp);

/// out[i] = PngResidual(type, row, prev, i, bpp) for i < n, a vector of bytes at a time.
void PngFilterRow(int type, const uint8_t* row, const uint8_t* prev, size_t n, size_t bpp,
                  uint8_t* out);

/// The Highway targets this build has kernels for and this CPU runs, and the one in use.
std::vector<int64_t> PngFilterTargets();
int64_t PngFilterActiveTarget();

}  // namespace patchlight::detail
