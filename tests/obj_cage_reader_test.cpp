#include "surfaces/obj_cage_reader.h"

#include "tests/subdiv_test_data.h"

#include <gtest/gtest.h>

#include <string>

namespace patchlight {
namespace {

const std::string kDataDir = std::string(PATCHLIGHT_TEST_DATA_DIR) + "/subdiv/";

// A unit cube, counter-clockwise seen from outside: 8 vertices (1-based in `f`), 6 quads on
// lines 9..14.
constexpr const char* kCube =
    "v 0 0 0\n"
    "v 1 0 0\n"
    "v 1 1 0\n"
    "v 0 1 0\n"
    "v 0 0 1\n"
    "v 1 0 1\n"
    "v 1 1 1\n"
    "v 0 1 1\n"
    "f 1 4 3 2\n"
    "f 5 6 7 8\n"
    "f 1 2 6 5\n"
    "f 2 3 7 6\n"
    "f 3 4 8 7\n"
    "f 4 1 5 8\n";

TEST(ObjCageReader, ReadsOpenSubdivShapeWithCreases) {
  std::string error;
  auto cage = ReadObjCageFile(kDataDir + "catmark_cube_creases0.obj", error);
  ASSERT_TRUE(cage) << error;
  EXPECT_EQ(cage->NumVertices(), 8);
  EXPECT_EQ(cage->NumFaces(), 6);
  EXPECT_EQ(cage->faceIndices.size(), 24u);
  for (int n : cage->faceSizes) EXPECT_EQ(n, 4);
  // The file's tags: `t crease 2/1/0 0 1 2.0`, `t crease 2/1/0 1 3 2.0`, interpolateboundary 2.
  ASSERT_EQ(cage->creases.size(), 2u);
  EXPECT_EQ(cage->creases[0].v0, 0);
  EXPECT_EQ(cage->creases[0].v1, 1);
  EXPECT_EQ(cage->creases[0].sharpness, 2.0);
  EXPECT_EQ(cage->creases[1].v0, 1);
  EXPECT_EQ(cage->creases[1].v1, 3);
  EXPECT_EQ(cage->boundary, BoundaryInterpolation::EdgeOnly);
  EXPECT_EQ(cage->creaseMethod, CreaseMethod::Normal);
  // `f` indices are 1-based in the file, 0-based in the cage.
  for (int v : cage->faceIndices) {
    EXPECT_GE(v, 0);
    EXPECT_LT(v, 8);
  }
}

TEST(ObjCageReader, EveryTestShapeLoads) {
  for (const std::string& name : kAllShapes) {
    std::string error;
    auto cage = ReadObjCageFile(kDataDir + name + ".obj", error);
    EXPECT_TRUE(cage) << name << ": " << error;
  }
  std::string error;
  auto car = ReadObjCageFile(kDataDir + "catmark_car.obj", error);
  ASSERT_TRUE(car) << error;
  // Counts from an independent parser (OpenSubdiv shapes, tests/data/subdiv/README.md): 1642
  // vertices, 1575 quads, 314 crease tags.
  EXPECT_EQ(car->NumVertices(), 1642);
  EXPECT_EQ(car->NumFaces(), 1575);
  EXPECT_EQ(car->creases.size(), 314u);
}

TEST(ObjCageReader, FaceCornerFormsAndNegativeIndices) {
  const std::string text =
      "# a comment\n"
      "mtllib cube.mtl\n"
      "o thing\n"
      "g group\n"
      "v 0 0 0\n"
      "v 1 0 0\n"
      "v 1 1 0\n"
      "v 0 1 0 1.0\n"  // x y z w
      "vt 0 0\n"
      "vn 0 0 1\n"
      "s off\n"
      "usemtl red\n"
      "f 1/1/1 2//1 3/1 -1  # trailing comment\r\n"
      "v 2 0 0\n"
      "f -4 -1 -3\n";
  std::string error;
  auto cage = ReadObjCageText(text, "forms.obj", error);
  ASSERT_TRUE(cage) << error;
  ASSERT_EQ(cage->NumFaces(), 2);
  EXPECT_EQ(cage->faceSizes[0], 4);
  EXPECT_EQ(cage->faceSizes[1], 3);
  const std::vector<int> expected = {0, 1, 2, 3, 1, 4, 2};  // -1 = last vertex so far
  EXPECT_EQ(cage->faceIndices, expected);
  EXPECT_EQ(cage->faceLines[0], 13);
  EXPECT_EQ(cage->faceLines[1], 15);
  EXPECT_EQ(cage->positions[3], glm::dvec3(0, 1, 0));
}

TEST(ObjCageReader, TagsAreZeroBasedAndParsed) {
  const std::string text = std::string(kCube) +
                           "t crease 4/2/0 0 1 1 2 3.5 10\n"  // two pairs, one sharpness each
                           "t corner 2/1/0 6 7 1.5\n"
                           "t hole 1/0/0 5\n"
                           "t interpolateboundary 1/0/0 1\n"
                           "t creasemethod 0/0/1 chaikin\n";
  std::string error;
  auto cage = ReadObjCageText(text, "tags.obj", error);
  ASSERT_TRUE(cage) << error;
  ASSERT_EQ(cage->creases.size(), 2u);
  EXPECT_EQ(cage->creases[0].v0, 0);  // 0-based: the first vertex, (0,0,0)
  EXPECT_EQ(cage->creases[0].v1, 1);
  EXPECT_EQ(cage->creases[0].sharpness, 3.5);
  EXPECT_EQ(cage->creases[1].v0, 1);
  EXPECT_EQ(cage->creases[1].v1, 2);
  EXPECT_EQ(cage->creases[1].sharpness, 10.0);
  ASSERT_EQ(cage->corners.size(), 2u);
  EXPECT_EQ(cage->corners[1].vertex, 7);
  EXPECT_EQ(cage->corners[1].sharpness, 1.5);
  EXPECT_EQ(cage->holes, std::vector<int>{5});
  EXPECT_EQ(cage->boundary, BoundaryInterpolation::EdgeAndCorner);
  EXPECT_EQ(cage->creaseMethod, CreaseMethod::Chaikin);
}

struct BadCase {
  const char* what;
  std::string text;
  std::string message;  // the whole expected message
};

TEST(ObjCageReader, BadInputNamesFileLineAndExpectation) {
  const std::string cube = kCube;  // faces on lines 9..14, tags from line 15
  const BadCase cases[] = {
      {"index out of range", cube + "f 1 2 9\n",
       "bad.obj:15: face vertex index 9 out of range (8 vertices)"},
      {"two-vertex face", "v 0 0 0\nv 1 0 0\nf 1 2\n",
       "bad.obj:3: a face needs at least 3 vertices, got 2"},
      {"non-number", "v 0 x 0\n", "bad.obj:1: expected a number for vertex coordinate, got 'x'"},
      {"NaN", "v 0 0 0\nv nan 0 0\n", "bad.obj:2: vertex coordinate 'nan' is not finite"},
      {"Inf", "v 0 0 inf\n", "bad.obj:1: vertex coordinate 'inf' is not finite"},
      {"two numbers", "v 0 0\n", "bad.obj:1: expected 3 or 4 numbers (x y z [w]), got 2"},
      {"zero index", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n",
       "bad.obj:4: expected a face corner v, v/vt, v//vn or v/vt/vn with a non-zero vertex "
       "index, got '0'"},
      {"malformed corner", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/a 2 3\n",
       "bad.obj:4: expected a face corner v, v/vt, v//vn or v/vt/vn with a non-zero vertex "
       "index, got '1/a'"},
      {"relative index too far", "v 0 0 0\nv 1 0 0\nf -1 -2 -3\n",
       "bad.obj:3: relative vertex index -3 reaches before the first vertex (2 defined so far)"},
      {"repeated vertex", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 2\n",
       "bad.obj:4: face uses vertex 2 twice (expected distinct vertices)"},
      {"tag count mismatch", cube + "t crease 2/1/0 0 1\n",
       "bad.obj:15: tag 'crease' 2/1/0 expects 3 values, got 2"},
      {"tag counts malformed", cube + "t crease 2-1-0 0 1 2\n",
       "bad.obj:15: expected tag counts <nint>/<nfloat>/<nstring>, got '2-1-0'"},
      {"crease not an edge", cube + "t crease 2/1/0 0 2 1.0\n",
       "bad.obj:15: crease pair 0 2 is not an edge of the mesh (tag indices are 0-based)"},
      {"crease odd ints", cube + "t crease 3/1/0 0 1 2 1.0\n",
       "bad.obj:15: tag 'crease': expected vertex pairs and one sharpness or one per pair "
       "(2k/1/0 or 2k/k/0)"},
      {"negative sharpness", cube + "t corner 1/1/0 0 -1\n",
       "bad.obj:15: tag 'corner': expected sharpness >= 0, got -1.000000"},
      {"corner out of range", cube + "t corner 1/1/0 8 1\n",
       "bad.obj:15: tag 'corner': vertex 8 out of range (0-based, 8 vertices)"},
      {"hole out of range", cube + "t hole 1/0/0 6\n",
       "bad.obj:15: tag 'hole': face 6 out of range (0-based, 6 faces)"},
      {"bad boundary value", cube + "t interpolateboundary 1/0/0 3\n",
       "bad.obj:15: tag 'interpolateboundary': expected 0, 1 or 2, got 3"},
      {"bad crease method", cube + "t creasemethod 0/0/1 sharp\n",
       "bad.obj:15: tag 'creasemethod': expected normal or chaikin, got 'sharp'"},
      {"unknown tag", cube + "t creese 2/1/0 0 1 1\n",
       "bad.obj:15: unknown tag 'creese' (expected crease, corner, hole, interpolateboundary, "
       "creasemethod or smoothtriangles)"},
      {"unknown statement", "cstype bezier\n",
       "bad.obj:1: unknown statement 'cstype' (expected v, f, t, vt, vn, g, o, s, ...)"},
      {"no faces", "v 0 0 0\n", "bad.obj: no faces (expected `f` lines)"},
      // A fin: three quads on the edge 1-2.
      {"edge in three faces",
       "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 1 0 1\nv 0 0 1\nv 1 -1 0\nv 0 -1 0\n"
       "f 1 2 3 4\nf 2 1 6 5\nf 1 2 7 8\n",
       "bad.obj:11: non-manifold edge 1-2: used by more than two faces (first on line 9)"},
      // Two faces wound the same way across their shared edge.
      {"edge twice in one direction",
       "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 1 -1 0\nv 0 -1 0\nf 1 2 3 4\nf 1 2 5 6\n",
       "bad.obj:8: non-manifold edge 1-2: used twice in the same direction (also on line 7), "
       "faces are inconsistently oriented"},
  };
  for (const BadCase& c : cases) {
    std::string error;
    auto cage = ReadObjCageText(c.text, "bad.obj", error);
    EXPECT_FALSE(cage) << c.what;
    EXPECT_EQ(error, c.message) << c.what;
  }
}

TEST(ObjCageReader, MissingFileIsAnError) {
  std::string error;
  auto cage = ReadObjCageFile(kDataDir + "no_such_shape.obj", error);
  EXPECT_FALSE(cage);
  EXPECT_EQ(error, kDataDir + "no_such_shape.obj: cannot open file");
}

}  // namespace
}  // namespace patchlight
