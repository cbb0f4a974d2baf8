// libFuzzer target: the .bpt reader on arbitrary bytes.
//
// Properties beyond "no crash, no sanitizer report": a failure always comes with a one-line
// message naming the source, and a success holds only patches within the documented limits.
#include "surfaces/bpt_reader.h"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace patchlight;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::string error;
  auto set = ReadBptText(text, "fuzz.bpt", &error);
  if (!set) {
    if (!error.starts_with("fuzz.bpt:") || error.find('\n') != std::string::npos) std::abort();
    return 0;
  }
  if (set->NumPatches() < 1 || set->NumPatches() > kMaxBptPatches) std::abort();
  // Evaluate each patch at its centre: the reader must only hand out patches that evaluate.
  for (int p = 0; p < set->NumPatches(); ++p) (void)set->EvaluateOne(p, {0.5, 0.5});
  return 0;
}
