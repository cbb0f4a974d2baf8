// The Catmull-Clark quads that are not regular interior faces, evaluated through the pieces of
// their Bfr patch trees (surfaces/subdivision_pieces.h: Far's adaptive patches, bicubic Bézier
// where regular, Gregory at irregular corners) against Bfr evaluating every face: which faces
// take the path, agreement of everything Evaluate returns (extraordinary corners, boundaries,
// creases and piece edges included), and the car's image.
#include "render/renderer.h"
#include "surfaces/bezier_kernels.h"
#include "surfaces/subdivision_surface.h"
#include "tests/subdiv_test_data.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>
#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <set>
#include <span>
#include <string>
#include <vector>

namespace patchlight {
namespace {

std::unique_ptr<SubdivisionSurface> Build(const ObjCage& cage, bool fast) {
  std::string error;
  auto s = SubdivisionSurface::Create(
      cage, SubdivisionOptions{.regularFacesAsBezier = fast, .otherQuadsAsPieces = fast}, error);
  EXPECT_TRUE(s) << error;
  return s;
}

TEST(SubdivisionPiecesTest, EveryQuadTakesAFastPath) {
  for (const std::string& name : kCatmarkShapes) {
    const ObjCage cage = LoadCage(name);
    auto fast = Build(cage, true);
    auto bfr = Build(cage, false);
    ASSERT_TRUE(fast && bfr) << name;
    const std::set<int> holes(cage.holes.begin(), cage.holes.end());
    int quads = 0;
    for (int f = 0; f < cage.NumFaces(); ++f) quads += cage.faceSizes[f] == 4 && !holes.count(f);
    // Every quad's pieces agree with Bfr, and every quad is a regular interior Bézier face or
    // a pieces face; the Bfr-only surface has neither. The exception: one face of
    // catmark_chaikin1, whose semi-sharp creases follow Chaikin's rule, where Far's refinement
    // of the whole cage and Bfr's of the face's neighbourhood differ; it stays with Bfr.
    const int rejected = name == "catmark_chaikin1" ? 1 : 0;
    EXPECT_EQ(fast->Info().piecesRejected, rejected) << name;
    EXPECT_EQ(fast->Info().bezierFaces + fast->Info().pieceFaces + rejected, quads) << name;
    EXPECT_EQ(bfr->Info().pieceFaces, 0) << name;
    EXPECT_EQ(fast->Info().bezierPieces + fast->Info().gregoryPieces > 0,
              fast->Info().pieceFaces > 0)
        << name;
  }
  // The car: every face is a quad; its irregular faces are mostly regular pieces.
  const ObjCage car = LoadCage("catmark_car");
  const SubdivisionInfo info = Build(car, true)->Info();
  EXPECT_EQ(info.bezierFaces + info.pieceFaces, car.NumFaces());
  EXPECT_GT(info.gregoryPieces, 0);
  EXPECT_GT(info.bezierPieces, 4 * info.gregoryPieces);
}

double Size(const PatchSet& s) {
  return glm::length(s.Bounds().Diagonal());
}

// Evaluation points of a patch: its corners (the extraordinary vertices sit at face corners),
// edge points, points within 1e-6 and 1e-3 of each corner (inside the Gregory pieces), the
// dyadic piece edges of the first levels, and random points.
std::vector<glm::dvec2> TestPoints() {
  std::vector<glm::dvec2> uv;
  for (double t : {0.0, 0.25, 0.5, 0.75, 1.0})
    uv.push_back({t, 0.0}), uv.push_back({t, 1.0}), uv.push_back({0.0, t}), uv.push_back({1.0, t});
  for (double e : {1e-6, 1e-3, 1.0 / 64})
    for (glm::dvec2 c : {glm::dvec2(0, 0), glm::dvec2(1, 0), glm::dvec2(1, 1), glm::dvec2(0, 1)})
      uv.push_back(glm::abs(c - glm::dvec2(e, 2 * e)));
  uv.push_back({0.5, 0.5});
  uv.push_back({0.25, 0.125});
  std::mt19937 rng(43);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  while (uv.size() < 80) uv.push_back({unit(rng), unit(rng)});
  return uv;
}

TEST(SubdivisionPiecesTest, PiecesAgreeWithBfr) {
  // Both sides evaluate the same polynomials (Bézier nets converted from the same B-spline
  // points) and the same Gregory basis, from points refined in double precision in a different
  // order (Far's levels and local-point stencils here, Bfr's per-face stencil matrix there),
  // so they differ by rounding, amplified by 2^depth (≤ 2^6) in first and 4^depth in second
  // derivatives of the deepest pieces: bounds 1e-11 of the model's size for P, 1e-10 for the
  // first derivatives, 1e-6 for second derivatives. Unit normals to 5e-8: next to the car's
  // four degenerate corners the normal turns fast with (u,v), so rounding of the derivatives
  // moves it by up to 9e-9 there (measured: patch 1504 at 1e-6 from its corner (0,1)), and by
  // ~1e-11 elsewhere. Measured maxima are printed; a piece built or converted differently from
  // Bfr's misses by orders more.
  const std::vector<glm::dvec2> uv = TestPoints();
  double maxP = 0, maxD = 0, maxN = 0, maxD2 = 0;
  std::string maxNWhere;
  for (const std::string& name : kCatmarkShapes) {
    const ObjCage cage = LoadCage(name);
    auto fast = Build(cage, true);
    auto bfr = Build(cage, false);
    ASSERT_TRUE(fast && bfr) << name;
    ASSERT_EQ(fast->NumPatches(), bfr->NumPatches());
    const double size = Size(*bfr);
    std::vector<SurfaceSample> a(uv.size()), b(uv.size()), scratch(uv.size());
    std::vector<SecondDerivatives> a2(uv.size()), b2(uv.size());
    for (int patch = 0; patch < fast->NumPatches(); ++patch) {
      fast->Evaluate(patch, uv, a);
      bfr->Evaluate(patch, uv, b);
      fast->Evaluate(patch, uv, scratch, a2);
      bfr->Evaluate(patch, uv, scratch, b2);
      for (size_t k = 0; k < uv.size(); ++k) {
        const std::string where = name + " patch " + std::to_string(patch) + " at (" +
                                  std::to_string(uv[k].x) + ", " + std::to_string(uv[k].y) + ")";
        maxP = std::max(maxP, glm::length(a[k].P - b[k].P) / size);
        maxD = std::max({maxD, glm::length(a[k].dPdu - b[k].dPdu) / size,
                         glm::length(a[k].dPdv - b[k].dPdv) / size});
        if (glm::length(a[k].N - b[k].N) > maxN) maxNWhere = where;
        maxN = std::max(maxN, glm::length(a[k].N - b[k].N));
        maxD2 = std::max({maxD2, glm::length(a2[k].d2Pduu - b2[k].d2Pduu) / size,
                          glm::length(a2[k].d2Pduv - b2[k].d2Pduv) / size,
                          glm::length(a2[k].d2Pdvv - b2[k].d2Pdvv) / size});
        ASSERT_LT(glm::length(a[k].P - b[k].P), 1e-11 * size) << where;
        ASSERT_LT(glm::length(a[k].dPdu - b[k].dPdu), 1e-10 * size) << where;
        ASSERT_LT(glm::length(a[k].dPdv - b[k].dPdv), 1e-10 * size) << where;
        ASSERT_EQ(a[k].normalDefined, b[k].normalDefined) << where;
        ASSERT_LT(glm::length(a[k].N - b[k].N), 5e-8) << where;
        ASSERT_LT(glm::length(a2[k].d2Pduu - b2[k].d2Pduu), 1e-6 * size) << where;
        ASSERT_LT(glm::length(a2[k].d2Pduv - b2[k].d2Pduv), 1e-6 * size) << where;
        ASSERT_LT(glm::length(a2[k].d2Pdvv - b2[k].d2Pdvv), 1e-6 * size) << where;
      }
    }
    // The whole-face evaluation takes the same path.
    for (int face = 0; face < cage.NumFaces(); ++face) {
      if (fast->NumFacePatches(face) == 0 || fast->FaceHasSubFaces(face)) continue;
      fast->EvaluateFace(face, uv, a);
      bfr->EvaluateFace(face, uv, b);
      for (size_t k = 0; k < uv.size(); ++k) {
        ASSERT_LT(glm::length(a[k].P - b[k].P), 1e-11 * size) << name << " face " << face;
        ASSERT_LT(glm::length(a[k].N - b[k].N), 5e-8) << name << " face " << face;
      }
    }
  }
  std::printf(
      "pieces against Bfr, largest differences: P %.2g, dP %.2g (of the size), N %.2g, "
      "d2P %.2g\n",
      maxP, maxD, maxN, maxD2);
  std::printf("largest normal difference: %s\n", maxNWhere.c_str());
}

// Points that exercise how a batch finds its pieces: TestPoints, every multiple of 1/16 on
// a line through the patch (on the edges of pieces down to depth 4), and clusters of points
// inside small boxes, some lying in one piece, some straddling piece edges at ½ and ¼.
std::vector<glm::dvec2> BatchPoints() {
  std::vector<glm::dvec2> uv = TestPoints();
  for (int k = 0; k <= 16; ++k) uv.push_back({k / 16.0, 1.0 - k / 16.0});
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (glm::dvec2 corner : {glm::dvec2(0.3, 0.6), glm::dvec2(0.49, 0.49), glm::dvec2(0.24, 0.74),
                            glm::dvec2(0.999, 0.0), glm::dvec2(0.0, 0.9999)})
    for (int k = 0; k < 12; ++k) uv.push_back(corner + 0.02 * glm::dvec2(unit(rng), unit(rng)));
  return uv;
}

bool SameBits(const SurfaceSample& a, const SurfaceSample& b) {
  return a.P == b.P && a.dPdu == b.dPdu && a.dPdv == b.dPdv && a.N == b.N &&
         a.normalDefined == b.normalDefined;
}

TEST(SubdivisionPiecesTest, BatchesAndRowsAreEvaluateOfEachPointBitForBit) {
  // A batch remembers the piece of the point before and tests the batch's bounding box
  // against one piece (subdivision_pieces.cpp: PieceFinder); the answers must be FindPatch's
  // for every point, so a batch gives what each of its points gives alone, bit for bit. So do
  // the rows (EvaluateRows, what per-sample lighting reads: float, the Bézier and deep pieces
  // evaluated in float within the bounds of surfaces/bezier_kernels.h; here N within
  // kFloatRowsNormalBound of Evaluate's and P within kFloatRowsPositionBound of the shape's
  // size, which is at least a piece's net's, plus two roundings of |P|), and the positions
  // (EvaluatePositions, what dicing reads) carry Evaluate's P (compared by value: a zero's
  // sign may differ, surfaces/bezier_kernels.h). Whole batches, the box's points alone, and
  // single points.
  const std::vector<glm::dvec2> uv = BatchPoints();
  constexpr std::size_t kBox = 12;  // the last 5·12 points are the boxes
  for (const std::string& name : kCatmarkShapes) {
    auto fast = Build(LoadCage(name), true);
    ASSERT_TRUE(fast) << name;
    std::vector<SurfaceSample> batch(uv.size()), one(1);
    std::vector<float> rows(kSampleRows * uv.size());
    std::vector<glm::dvec3> positions(uv.size());
    const Bounds3 bounds = fast->Bounds();
    const double size = glm::length(bounds.Diagonal());
    for (int patch = 0; patch < fast->NumPatches(); ++patch) {
      fast->Evaluate(patch, uv, batch);
      fast->EvaluateRows(patch, uv, rows.data(), uv.size());
      fast->EvaluatePositions(patch, uv, positions);
      for (std::size_t k = 0; k < uv.size(); ++k) {
        fast->Evaluate(patch, std::span(uv).subspan(k, 1), one);
        const std::string where =
            name + " patch " + std::to_string(patch) + " point " + std::to_string(k);
        ASSERT_TRUE(SameBits(batch[k], one[0])) << where;
        float alone[kSampleRows];
        fast->EvaluateRows(patch, std::span(uv).subspan(k, 1), alone, 1);
        for (int c = 0; c < kSampleRows; ++c)
          ASSERT_EQ(rows[c * uv.size() + k], alone[c]) << where << " row " << c;
        ASSERT_EQ(alone[kSampleDefined], one[0].normalDefined ? 1.0f : 0.0f) << where;
        const glm::dvec3 P(alone[kSamplePx], alone[kSamplePy], alone[kSamplePz]);
        const glm::dvec3 N(alone[kSampleNx], alone[kSampleNy], alone[kSampleNz]);
        const glm::dvec3 d = glm::abs(P - one[0].P), e = glm::abs(one[0].P);
        ASSERT_LE(std::max({d.x, d.y, d.z}),
                  detail::kFloatRowsPositionBound * size + 0x1p-23 * std::max({e.x, e.y, e.z}))
            << where;
        if (one[0].normalDefined) {
          ASSERT_LE(std::atan2(glm::length(glm::cross(N, one[0].N)), glm::dot(N, one[0].N)),
                    detail::kFloatRowsNormalBound)
              << where;
        }
        ASSERT_TRUE(positions[k] == one[0].P) << where << " position";
      }
      for (std::size_t first = uv.size() - 5 * kBox; first < uv.size(); first += kBox) {
        std::vector<SurfaceSample> box(kBox);
        fast->Evaluate(patch, std::span(uv).subspan(first, kBox), box);
        for (std::size_t k = 0; k < kBox; ++k)
          ASSERT_TRUE(SameBits(box[k], batch[first + k])) << name << " patch " << patch;
      }
    }
  }
}

TEST(SubdivisionPiecesTest, BuildIsTheSameOnAnyNumberOfThreads) {
  // The pieces' batches and the Bfr surfaces' blocks are built in parallel; the surface must
  // not depend on how many threads built it: the same counts and the same bits everywhere.
  const ObjCage car = LoadCage("catmark_car");
  std::unique_ptr<SubdivisionSurface> serial;
  {
    const tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    serial = Build(car, true);
  }
  const std::unique_ptr<SubdivisionSurface> parallel = Build(car, true);
  ASSERT_TRUE(serial && parallel);
  const SubdivisionInfo a = serial->Info(), b = parallel->Info();
  EXPECT_EQ(a.pieceFaces, b.pieceFaces);
  EXPECT_EQ(a.bezierPieces, b.bezierPieces);
  EXPECT_EQ(a.bsplinePieces, b.bsplinePieces);
  EXPECT_EQ(a.gregoryPieces, b.gregoryPieces);
  EXPECT_EQ(a.irregularFaces, b.irregularFaces);
  EXPECT_EQ(a.memoryBytes, b.memoryBytes);
  ASSERT_EQ(serial->NumPatches(), parallel->NumPatches());
  const std::vector<glm::dvec2> uv = TestPoints();
  std::vector<SurfaceSample> x(uv.size()), y(uv.size());
  for (int patch = 0; patch < serial->NumPatches(); ++patch) {
    serial->Evaluate(patch, uv, x);
    parallel->Evaluate(patch, uv, y);
    for (std::size_t k = 0; k < uv.size(); ++k)
      ASSERT_TRUE(SameBits(x[k], y[k])) << "patch " << patch << " point " << k;
    EXPECT_EQ(serial->PatchBounds(patch).min, parallel->PatchBounds(patch).min);
    EXPECT_EQ(serial->PatchBounds(patch).max, parallel->PatchBounds(patch).max);
  }
}

TEST(SubdivisionPiecesTest, CarImageMatchesBfr) {
  // The car lit per sample, through the fast paths and through Bfr alone. Positions and
  // normals agree to ~1e-12, so dicing and every shaded value agree to rounding; a sample
  // whose micropolygon edge passes within rounding of it may change sides, which moves a
  // pixel by a fraction of one sample's share. Bounds: mean |difference| over all channels
  // below 1e-5, every pixel within 0.02 (a quarter of one of 4 samples' weight, well under an
  // 8-bit step's 1/255 · 5).
  const ObjCage cage = LoadCage("catmark_car");
  std::shared_ptr<const PatchSet> fast = Build(cage, true);
  std::shared_ptr<const PatchSet> bfr = Build(cage, false);
  ASSERT_TRUE(fast && bfr);
  RenderOptions opt;
  opt.width = 320;
  opt.height = 180;
  opt.samplesPerPixel = 4;
  opt.shade = ShadeFrequency::PerSample;
  auto render = [&](std::shared_ptr<const PatchSet> s) {
    Scene scene;
    scene.objects.push_back({std::move(s)});
    scene.autoCamera = true;
    std::string error;
    RenderResult r = Render(scene, opt, &error);
    EXPECT_TRUE(r) << error;
    return r.image;
  };
  const Image a = render(fast), b = render(bfr);
  ASSERT_EQ(a.rgba.size(), b.rgba.size());
  double sum = 0.0, worst = 0.0, lit = 0.0;
  for (size_t k = 0; k < a.rgba.size(); ++k) {
    const double d = std::abs(double(a.rgba[k]) - double(b.rgba[k]));
    sum += d;
    worst = std::max(worst, d);
    lit += a.rgba[k] > 0.0f ? 1.0 : 0.0;
  }
  EXPECT_GT(lit, 0.1 * a.rgba.size());  // the car fills the frame
  EXPECT_LT(sum / a.rgba.size(), 1e-5);
  EXPECT_LT(worst, 0.02);
  std::printf("car image, fast paths against Bfr: mean |difference| %.2g, largest %.2g\n",
              sum / a.rgba.size(), worst);
}

}  // namespace
}  // namespace patchlight
