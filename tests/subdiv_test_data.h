// patchlight tests: OpenSubdiv's test shapes in tests/data/subdiv (their README says where
// they come from), read as the subdivision tests read them.
#pragma once

#include "surfaces/obj_cage_reader.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace patchlight {

/// tests/data/subdiv/<name>.obj read as a cage; a failure to read fails the test (and gives an
/// empty cage).
inline ObjCage LoadCage(const std::string& name) {
  std::string error;
  auto cage =
      ReadObjCageFile(std::string(PATCHLIGHT_TEST_DATA_DIR) + "/subdiv/" + name + ".obj", error);
  EXPECT_TRUE(cage) << error;
  return cage ? *cage : ObjCage{};
}

/// Every shape there: bilinear, Catmull-Clark and Loop.
inline const std::vector<std::string> kAllShapes{"bilinear_cube",           "catmark_car",
                                                 "catmark_chaikin1",        "catmark_cube",
                                                 "catmark_cube_corner0",    "catmark_cube_creases0",
                                                 "catmark_dart_edgecorner", "catmark_edgecorner",
                                                 "catmark_gregory_test1",   "catmark_pyramid",
                                                 "catmark_torus",           "catmark_xord_boundary",
                                                 "catmark_xord_interior",   "loop_cube",
                                                 "loop_cube_creases0",      "loop_icosahedron",
                                                 "loop_triangle_edgecorner"};

/// Every Catmull-Clark shape there.
inline const std::vector<std::string> kCatmarkShapes{
    "catmark_car",          "catmark_chaikin1",      "catmark_cube",
    "catmark_cube_corner0", "catmark_cube_creases0", "catmark_dart_edgecorner",
    "catmark_edgecorner",   "catmark_gregory_test1", "catmark_pyramid",
    "catmark_torus",        "catmark_xord_boundary", "catmark_xord_interior"};

}  // namespace patchlight
