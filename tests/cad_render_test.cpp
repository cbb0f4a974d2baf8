// A closed solid read from STEP, rendered from around it and from inside it: no pinholes.
//
// The construction: tests/data/cad/screw.step is checked to be one valid closed solid by
// OpenCASCADE (BRepCheck_Analyzer, and every edge shared by exactly two face uses: a shell
// without free edges). Its converted, trimmed patches are diced and rasterized like the
// renderer's visibility pass (tests/raster_frame.h), 4×4 samples a pixel, and every sample's
// coverage is read from the visibility buffer (id ≠ kNoHit), so a gap of any size between two
// faces' trims shows as one uncovered sample.
//  - From inside the material (an eye OpenCASCADE's solid classifier calls IN), every ray meets
//    the closed surface: every sample must be covered.
//  - From outside, which rays meet the solid is decided independently by OpenCASCADE's own ray
//    intersection with the original B-rep (IntCurvesFace_ShapeIntersector) through every pixel
//    centre. A sample is held to "covered" when the rays through all 5×5 pixel centres around
//    its pixel hit, i.e. when the silhouette is at least 1.5 px away from it, which is
//    conservative because the screw's outline has no feature narrower than a pixel at this
//    scale (the tessellated outline is 0.02 px off; the trim band widens faces by 0.05 px), and
//    to "not covered" when all 25 miss.
#include "surfaces/bezier_patch.h"
#include "surfaces/cad_reader.h"
#include "tests/cad_test_data.h"
#include "tests/raster_frame.h"

#include <BRepBndLib.hxx>
#include <BRepCheck_Analyzer.hxx>
#include <BRepClass3d_SolidClassifier.hxx>
#include <BRep_Tool.hxx>
#include <Bnd_Box.hxx>
#include <IntCurvesFace_ShapeIntersector.hxx>
#include <STEPControl_Reader.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedDataMapOfShapeListOfShape.hxx>
#include <TopoDS.hxx>
#include <gp_Lin.hxx>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

namespace patchlight {
namespace {

constexpr int kWidth = 96, kHeight = 72, kStrata = 3;

struct Solid {
  TopoDS_Shape shape;
  CadModel model;
  glm::dvec3 centre{0.0};
  double diagonal = 0.0;
};

Solid ReadScrew() {
  const std::string path = std::string(PATCHLIGHT_TEST_DATA_DIR) + "/cad/screw.step";
  Solid s;
  STEPControl_Reader r;
  EXPECT_EQ(r.ReadFile(path.c_str()), IFSelect_RetDone);
  r.TransferRoots();
  s.shape = r.OneShape();
  std::string error;
  std::optional<CadModel> m = ReadCadFile(path, CadReadOptions{}, &error);
  EXPECT_TRUE(m) << error;
  if (m) s.model = std::move(*m);
  Bnd_Box box;
  BRepBndLib::AddOptimal(s.shape, box, false, false);  // tight: Add pads by tolerances
  double x0, y0, z0, x1, y1, z1;
  box.Get(x0, y0, z0, x1, y1, z1);
  s.centre = 0.5 * glm::dvec3(x0 + x1, y0 + y1, z0 + z1);
  s.diagonal = glm::length(glm::dvec3(x1 - x0, y1 - y0, z1 - z0));
  return s;
}

CameraDesc Look(glm::dvec3 eye, glm::dvec3 target, double fov) {
  CameraDesc c;
  c.eye = eye;
  c.target = target;
  c.up = std::abs(glm::normalize(target - eye).z) > 0.9 ? glm::dvec3(0, 1, 0) : glm::dvec3(0, 0, 1);
  c.fovDegrees = fov;
  return c;
}

struct Coverage {
  int64_t checkedIn = 0, gaps = 0;     // samples that must be covered, and those that are not
  int64_t checkedOut = 0, strays = 0;  // samples that must not be, and those that are
};

// From inside (mask empty): every sample must be covered. From outside: by the 5×5 rule above.
Coverage Count(const TileSamples& ts, const std::vector<char>& occtHit) {
  const int spp = kStrata * kStrata;
  Coverage c;
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) {
      int hits = 0, seen = 0;
      for (int j = -2; j <= 2; ++j)
        for (int i = -2; i <= 2; ++i) {
          const int px = x + i, py = y + j;
          if (px < 0 || py < 0 || px >= kWidth || py >= kHeight) continue;
          ++seen;
          hits += occtHit.empty() || occtHit[size_t(py) * kWidth + px];
        }
      const bool mustHit = seen == 25 && hits == 25, mustMiss = hits == 0;
      for (int s = 0; s < spp; ++s) {
        const bool covered = ts.id[(size_t(y) * kWidth + x) * spp + s] != kNoHit;
        if (mustHit) {
          ++c.checkedIn;
          c.gaps += !covered;
        }
        if (mustMiss) {
          ++c.checkedOut;
          c.strays += covered;
        }
      }
    }
  return c;
}

TEST(CadRender, ClosedStepSolidHasNoPinholesFromAroundAndInside) {
  const Solid solid = ReadScrew();
  ASSERT_TRUE(solid.model.surface);
  ASSERT_TRUE(solid.model.failures.empty());

  // Closed: one valid solid, every edge used by two faces (a seam twice by its one face).
  ASSERT_TRUE(BRepCheck_Analyzer(solid.shape).IsValid());
  int solids = 0;
  for (TopExp_Explorer x(solid.shape, TopAbs_SOLID); x.More(); x.Next()) ++solids;
  ASSERT_EQ(solids, 1);
  TopTools_IndexedDataMapOfShapeListOfShape edgeFaces;
  TopExp::MapShapesAndAncestors(solid.shape, TopAbs_EDGE, TopAbs_FACE, edgeFaces);
  for (int e = 1; e <= edgeFaces.Extent(); ++e) {
    if (BRep_Tool::Degenerated(TopoDS::Edge(edgeFaces.FindKey(e)))) continue;
    EXPECT_EQ(edgeFaces(e).Extent(), 2) << "edge " << e << " is free or non-manifold";
  }

  IntCurvesFace_ShapeIntersector rays;
  rays.Load(solid.shape, 1e-7 * solid.diagonal);
  const glm::dvec3 c = solid.centre;
  const double d = 1.1 * solid.diagonal;  // the part fills most of a 40° view
  const std::vector<glm::dvec3> around = {
      {1, 0.3, 0.4}, {-0.5, -1, 0.2}, {0.2, 0.4, -1}, {-1, 0.6, -0.5}};
  Coverage total;
  for (const glm::dvec3& dir : around) {
    const CameraDesc desc = Look(c + d * glm::normalize(dir), c, 40);
    const Camera cam(desc, kWidth, kHeight);
    std::vector<char> hit(size_t(kWidth) * kHeight);
    for (int y = 0; y < kHeight; ++y)
      for (int x = 0; x < kWidth; ++x) {
        const glm::dvec3 r = RayDirection(cam, x + 0.5, y + 0.5);
        rays.Perform(gp_Lin(gp_Pnt(desc.eye.x, desc.eye.y, desc.eye.z), gp_Dir(r.x, r.y, r.z)), 0.0,
                     std::numeric_limits<double>::infinity());
        hit[size_t(y) * kWidth + x] = rays.IsDone() && rays.NbPnt() > 0;
      }
    const Coverage v =
        Count(RasterizeFrame(*solid.model.surface, cam, DiceOptions{}, kStrata), hit);
    EXPECT_EQ(v.gaps, 0) << "background inside the silhouette, eye " << desc.eye.x << ","
                         << desc.eye.y << "," << desc.eye.z;
    EXPECT_EQ(v.strays, 0) << "surface outside the silhouette";
    EXPECT_GT(v.checkedIn, 5000);  // the part covers over 550 pixels of the view
    EXPECT_GT(v.checkedOut, 20000);
    total.gaps += v.gaps;
  }

  // Inside: the bounding box's centre lies in the screw's material.
  BRepClass3d_SolidClassifier inside(solid.shape, gp_Pnt(c.x, c.y, c.z), 1e-7 * solid.diagonal);
  ASSERT_EQ(inside.State(), TopAbs_IN);
  const std::vector<glm::dvec3> looks = {
      {1, 0.2, 0}, {-0.3, -1, 0.1}, {0.2, 0.3, 1}, {-0.5, 0.4, -1}};
  for (const glm::dvec3& dir : looks) {
    const Camera cam(Look(c, c + dir, 100), kWidth, kHeight);
    const Coverage v = Count(RasterizeFrame(*solid.model.surface, cam, DiceOptions{}, kStrata), {});
    EXPECT_EQ(v.checkedIn, int64_t(kWidth - 4) * (kHeight - 4) * kStrata * kStrata);
    EXPECT_EQ(v.gaps, 0) << "a ray from inside escapes, looking " << dir.x << "," << dir.y << ","
                         << dir.z;
    total.gaps += v.gaps;
  }
  EXPECT_EQ(total.gaps, 0);

  // The same views of the solid without its cylinder (the shank): the count sees the hole.
  const auto& base = static_cast<const BezierPatchSet&>(*solid.model.surface->Base());
  std::vector<BezierPatch> patches;
  std::vector<PatchTrim> trims;
  for (int p = 0; p < base.NumPatches(); ++p) {
    if (solid.model.faces[solid.model.patchFace[p]].surfaceType == "cylinder") continue;
    patches.push_back(base.Patch(p));
    trims.push_back(*solid.model.surface->Trim(p));
  }
  ASSERT_LT(int(patches.size()), base.NumPatches());
  const TrimmedPatchSet open(std::make_shared<const BezierPatchSet>(std::move(patches)),
                             std::move(trims));
  int64_t openGaps = 0;
  for (const glm::dvec3& dir : looks)
    openGaps += Count(RasterizeFrame(open, Camera(Look(c, c + dir, 100), kWidth, kHeight),
                                     DiceOptions{}, kStrata),
                      {})
                    .gaps;
  EXPECT_GT(openGaps, 0);
}

}  // namespace
}  // namespace patchlight
