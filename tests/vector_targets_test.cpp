// patchlight's detection of the vector units (surfaces/vector_targets.h) against Highway's own
// (hwy::SupportedTargets from Debian's libhwy.so, which this program links and patchlight does
// not), on the CPU the test runs on:
//  - for every target this build compiles kernels for, both say the same: patchlight's rule
//    asks for at least Highway's features, so it may only fall short on some other CPU, never
//    claim more; on this one they must agree, or patchlight would run slower kernels than
//    Highway would choose (or, were its rule wrong, ones the CPU lacks);
//  - the emulated targets are always there;
//  - the patchlight program needs no libhwy.so (readelf's NEEDED entries), so no process pays
//    for that library's initializer.
#include "surfaces/vector_targets.h"

#include <gtest/gtest.h>
#include <hwy/highway.h>
#include <hwy/targets.h>

#include <cstdint>
#include <cstdio>
#include <string>

namespace patchlight {
namespace {

std::string Names(std::int64_t bits) {
  std::string s;
  for (std::int64_t b = 1; b > 0 && b <= bits; b <<= 1)
    if (bits & b) s += std::string(s.empty() ? "" : " ") + hwy::TargetName(b);
  return s.empty() ? "(none)" : s;
}

TEST(VectorTargetsTest, AgreesWithHighwayOnEveryCompiledTarget) {
  const std::int64_t ours = DetectVectorTargets();
  const std::int64_t highway = hwy::SupportedTargets();
  const std::int64_t compiled = HWY_TARGETS;
  EXPECT_EQ(ours & compiled, highway & compiled)
      << "patchlight: " << Names(ours & compiled) << "; Highway: " << Names(highway & compiled);
  EXPECT_NE(ours & HWY_EMU128, 0);
  EXPECT_NE(ours & HWY_SCALAR, 0);
  RecordProperty("targets", Names(ours & compiled));
}

TEST(VectorTargetsTest, TheProgramDoesNotLoadLibhwy) {
  const std::string command = std::string("readelf -d '") + PATCHLIGHT_TEST_PROGRAM + "' 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string out;
  char buffer[4096];
  while (size_t n = fread(buffer, 1, sizeof buffer, pipe)) out.append(buffer, n);
  ASSERT_EQ(pclose(pipe), 0) << out;
  ASSERT_NE(out.find("(NEEDED)"), std::string::npos) << out;  // readelf did read the program
  EXPECT_EQ(out.find("libhwy"), std::string::npos) << out;
}

}  // namespace
}  // namespace patchlight
