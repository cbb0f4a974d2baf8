// libFuzzer target: the OBJ cage reader on arbitrary bytes.
//
// Properties beyond "no crash, no sanitizer report": a failure comes with a one-line message
// naming the source; a success is the valid mesh obj_cage_reader.h promises (indices in range,
// face sizes adding up, every tag index in range).
#include "surfaces/obj_cage_reader.h"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace patchlight;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::string error;
  std::optional<ObjCage> cage = ReadObjCageText(text, "fuzz.obj", error);
  if (!cage) {
    if (!error.starts_with("fuzz.obj") || error.find('\n') != std::string::npos) std::abort();
    return 0;
  }
  size_t total = 0;
  for (int n : cage->faceSizes) {
    if (n < 3) std::abort();
    total += size_t(n);
  }
  if (total != cage->faceIndices.size()) std::abort();
  const int nv = cage->NumVertices();
  for (int v : cage->faceIndices)
    if (v < 0 || v >= nv) std::abort();
  for (const CageCrease& c : cage->creases)
    if (c.v0 < 0 || c.v0 >= nv || c.v1 < 0 || c.v1 >= nv || !(c.sharpness >= 0.0)) std::abort();
  for (const CageCorner& c : cage->corners)
    if (c.vertex < 0 || c.vertex >= nv || !(c.sharpness >= 0.0)) std::abort();
  for (int f : cage->holes)
    if (f < 0 || f >= cage->NumFaces()) std::abort();
  return 0;
}
