// The batched Bézier kernels (surfaces/bezier_kernels.h) against the general scalar path, on
// every instruction set this build has a kernel for and this CPU runs, each forced in turn.
// The bound is zero: the kernels promise the general path's bits (same IEEE operations in the
// same order, no fused multiply-add), so positions, derivatives and normals are compared bit
// for bit, including the sign of zero, at regular points and at the points the kernels hand
// back (the teapot's collapsed edges, the rational sphere's poles, a cone apex), in batches of
// every size that splits differently into vector blocks. The one exception is the float rows
// per-sample shading reads (EvaluateBezierShadingRows): bicubic polynomial nets are evaluated in
// float there, held to the header's stated bounds, at the origin and far from it.
#include "surfaces/bezier_kernels.h"

#include "surfaces/bezier_patch.h"
#include "surfaces/builtin_models.h"
#include "tests/forced_target.h"

#include <gtest/gtest.h>
#include <hwy/targets.h>
#include <glm/geometric.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

namespace patchlight {
namespace {

bool SameBits(const glm::dvec3& a, const glm::dvec3& b) {
  for (int c = 0; c < 3; ++c)
    if (std::bit_cast<std::uint64_t>(a[c]) != std::bit_cast<std::uint64_t>(b[c])) return false;
  return true;
}

BezierPatch RandomPatch(std::mt19937& rng, int degU, int degV, bool rational) {
  std::uniform_real_distribution<double> coord(-1.0, 1.0), weight(0.3, 3.0);
  std::vector<glm::dvec3> pts;
  std::vector<double> w;
  for (int k = 0; k < (degU + 1) * (degV + 1); ++k) {
    pts.emplace_back(coord(rng), coord(rng), coord(rng));
    if (rational) w.push_back(weight(rng));
  }
  return BezierPatch(degU, degV, std::move(pts), std::move(w));
}

// Patches that exercise every kernel (bicubic and general degree, plain and rational) and
// every hand-back: the teapot (poles on the knob and bottom), the rational sphere (poles), a
// cone (apex edge), random nets with a collapsed edge, and degrees up to the maximum.
std::vector<BezierPatch> Patches() {
  std::string error;
  std::vector<BezierPatch> patches = BuiltinModel("builtin:teapot", &error)->Patches();
  const auto sphere = MakeRationalSphere();  // kept alive: the loop reads its patches
  for (const BezierPatch& p : sphere->Patches()) patches.push_back(p);
  const glm::dvec3 apex(0, 0, 1);
  patches.emplace_back(2, 1,
                       std::vector<glm::dvec3>{apex, apex, apex, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}});
  std::mt19937 rng(31);
  for (int trial = 0; trial < 60; ++trial) {
    const int du = trial % 3 == 0 ? 3 : 1 + trial % 7, dv = trial % 3 == 0 ? 3 : 1 + trial % 5;
    BezierPatch p = RandomPatch(rng, du, dv, trial % 2 == 1);
    if (trial % 4 == 1) {  // collapse the v = 0 row onto its first point
      std::vector<glm::dvec3> pts = p.Points();
      for (int j = 1; j <= du; ++j) pts[j] = pts[0];
      p = BezierPatch(du, dv, pts, p.Weights());
    }
    patches.push_back(std::move(p));
  }
  patches.push_back(RandomPatch(rng, kMaxBezierDegree, kMaxBezierDegree, true));
  patches.push_back(RandomPatch(rng, kMaxBezierDegree, 2, false));
  return patches;
}

// Random points, the domain's edges and corners, points outside it and NaN; 301 points, so
// every vector width leaves a partial last block.
std::vector<glm::dvec2> Points() {
  std::mt19937 rng(32);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<glm::dvec2> uv;
  for (double t : {0.0, 1e-9, 0.25, 0.5, 1.0 - 1e-9, 1.0}) {
    uv.push_back({t, 0.0}), uv.push_back({t, 1.0}), uv.push_back({0.0, t}), uv.push_back({1.0, t});
  }
  uv.push_back({-0.5, 0.3}), uv.push_back({1.5, 2.0}), uv.push_back({std::nan(""), 0.5});
  uv.push_back({0.5, -0.0}), uv.push_back({-1e300, std::nan("")});
  while (uv.size() < 301) uv.push_back({unit(rng), unit(rng)});
  return uv;
}

TEST(BezierKernelsTest, EveryTargetMatchesTheGeneralPathBitForBit) {
  const std::vector<std::int64_t> targets = detail::BezierKernelTargets();
  ASSERT_FALSE(targets.empty());
  const std::vector<BezierPatch> patches = Patches();
  const std::vector<glm::dvec2> uv = Points();
  // The reference: the general path, one point at a time (EvaluateOne never uses a kernel).
  std::vector<std::vector<SurfaceSample>> expected(patches.size());
  for (size_t p = 0; p < patches.size(); ++p)
    for (const glm::dvec2& q : uv) expected[p].push_back(patches[p].EvaluateOne(q));
  int undefined = 0;
  for (std::int64_t target : targets) {
    const ForcedTarget forced(target);
    const std::string name = detail::BezierKernelTargetName(target);
    ASSERT_EQ(detail::BezierKernelActiveTarget(), target) << name;
    std::vector<SurfaceSample> out(uv.size());
    for (size_t p = 0; p < patches.size(); ++p) {
      // Whole batch, and one odd-sized slice (a batch that starts unaligned).
      patches[p].Evaluate(uv, out);
      std::vector<SurfaceSample> slice(7);
      patches[p].Evaluate(std::span(uv).subspan(3, 7), slice);
      for (size_t k = 0; k < uv.size(); ++k) {
        const SurfaceSample& a = out[k];
        const SurfaceSample& e = expected[p][k];
        ASSERT_TRUE(SameBits(a.P, e.P) && SameBits(a.dPdu, e.dPdu) && SameBits(a.dPdv, e.dPdv) &&
                    SameBits(a.N, e.N) && a.normalDefined == e.normalDefined)
            << name << " patch " << p << " (" << patches[p].DegreeU() << "x" << patches[p].DegreeV()
            << (patches[p].IsRational() ? " rational" : "") << ") point " << k << " at " << uv[k].x
            << "," << uv[k].y << ": N " << a.N.x << "," << a.N.y << "," << a.N.z << " against "
            << e.N.x << "," << e.N.y << "," << e.N.z;
        undefined += e.normalDefined ? 0 : 1;
      }
      for (size_t k = 0; k < slice.size(); ++k)
        ASSERT_TRUE(SameBits(slice[k].N, expected[p][k + 3].N) &&
                    SameBits(slice[k].P, expected[p][k + 3].P))
            << name << " patch " << p << " slice point " << k;
      // Every batch size up to 33: with 8 lanes and two blocks per iteration, every mix of
      // double blocks, a single block and a partial one (and the same with 4 or 2 lanes).
      for (size_t count = 1; count <= 33; ++count) {
        std::vector<SurfaceSample> part(count);
        patches[p].Evaluate(std::span(uv).subspan(11, count), part);
        for (size_t k = 0; k < count; ++k)
          ASSERT_TRUE(SameBits(part[k].P, expected[p][k + 11].P) &&
                      SameBits(part[k].dPdu, expected[p][k + 11].dPdu) &&
                      SameBits(part[k].dPdv, expected[p][k + 11].dPdv) &&
                      SameBits(part[k].N, expected[p][k + 11].N) &&
                      part[k].normalDefined == expected[p][k + 11].normalDefined)
              << name << " patch " << p << " batch of " << count << " point " << k;
      }
    }
  }
  // The cone's apex edge was among the points (normalDefined false there, on every target).
  EXPECT_GT(undefined, 0);
}

// The same set seen only through PatchSet::Evaluate: its EvaluateRows is the default one (through
// Evaluate, then a transpose).
class EvaluateOnly final : public PatchSet {
 public:
  explicit EvaluateOnly(const BezierPatchSet& set) : set_(set) {}
  int NumPatches() const override { return set_.NumPatches(); }
  PatchDomain Domain(int patch) const override { return set_.Domain(patch); }
  void Evaluate(int patch, std::span<const glm::dvec2> uv, std::span<SurfaceSample> out,
                std::span<SecondDerivatives> second = {}) const override {
    set_.Evaluate(patch, uv, out, second);
  }
  Bounds3 PatchBounds(int patch) const override { return set_.PatchBounds(patch); }

 private:
  const BezierPatchSet& set_;
};

// Every patch of `set` at every point through the general path, one point at a time.
std::vector<std::vector<SurfaceSample>> GeneralPath(const BezierPatchSet& set,
                                                    const std::vector<glm::dvec2>& uv) {
  std::vector<std::vector<SurfaceSample>> expected(set.NumPatches());
  for (int p = 0; p < set.NumPatches(); ++p)
    for (const glm::dvec2& q : uv) expected[p].push_back(set.Patch(p).EvaluateOne(q));
  return expected;
}

// The float rows (EvaluateBezierShadingRows: bicubic polynomial nets evaluated in float where
// the normal is well-conditioned) are held to the header's bounds, kFloatRowsPositionBound·M
// (M the net's size, its largest coordinate relative to its first control point) plus two
// float roundings of |P| (the origin's and the sum's), and kFloatRowsNormalBound rad; the test
// prints the largest errors met (P's beyond those roundings).
constexpr double kRowsPositionBound = detail::kFloatRowsPositionBound;
constexpr double kRowsNormalBound = detail::kFloatRowsNormalBound;

bool IsFloatNet(const BezierPatch& p) {
  return p.DegreeU() == 3 && p.DegreeV() == 3 && !p.IsRational();
}

double NetSize(const BezierPatch& p) {
  double m = 0.0;
  for (const glm::dvec3& q : p.Points()) {
    const glm::dvec3 d = q - p.Points()[0];
    m = std::max({m, std::abs(d.x), std::abs(d.y), std::abs(d.z)});
  }
  return m;
}

double AngleBetween(const glm::dvec3& a, const glm::dvec3& b) {
  return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

// The rows of one batch against the general path's samples: nothing past `count` written;
// Evaluate's values rounded to float bit for bit where `exact`; elsewhere either those bits (a
// point the float rule handed back) or, normal defined, within the bounds above.
// What a rows buffer holds before the call, to see that nothing past its n columns is written.
constexpr float kUntouched = -12345.0f;

struct RowsCheck {
  int floatPoints = 0, undefined = 0;
  double worstP = 0.0, worstN = 0.0;
  void Check(const std::vector<float>& rows, size_t count, size_t stride,
             const std::vector<SurfaceSample>& expected, bool exact, double size,
             const std::string& where) {
    for (size_t k = count; k < stride; ++k)
      for (int c = 0; c < kSampleRows; ++c)
        ASSERT_EQ(rows[c * stride + k], kUntouched) << where << " column " << k;
    for (size_t k = 0; k < count; ++k) {
      const SurfaceSample& e = expected[k];
      auto at = [&](int c) { return rows[c * stride + k]; };
      float want[kSampleRows];
      WriteSampleRows(e, want, 1);
      bool same = true;
      for (int c = 0; c < kSampleRows; ++c)
        same = same && std::bit_cast<std::uint32_t>(at(c)) == std::bit_cast<std::uint32_t>(want[c]);
      undefined += e.normalDefined ? 0 : 1;
      if (same) continue;
      ASSERT_FALSE(exact) << where << " point " << k << ": not Evaluate's values rounded";
      ASSERT_TRUE(e.normalDefined && at(kSampleDefined) == 1.0f) << where << " point " << k;
      const glm::dvec3 P(at(kSamplePx), at(kSamplePy), at(kSamplePz));
      const glm::dvec3 N(at(kSampleNx), at(kSampleNy), at(kSampleNz));
      const double largest = std::max({std::abs(e.P.x), std::abs(e.P.y), std::abs(e.P.z)});
      const double dP =
          std::max({std::abs(P.x - e.P.x), std::abs(P.y - e.P.y), std::abs(P.z - e.P.z)});
      const double dN = AngleBetween(N, e.N);
      const double rounding = 0x1p-23 * largest;  // the origin's and the sum's roundings
      worstP = std::max(worstP, std::max(0.0, dP - rounding) / size);
      worstN = std::max(worstN, dN);
      ASSERT_LE(dP, kRowsPositionBound * size + rounding) << where << " point " << k;
      ASSERT_LE(dN, kRowsNormalBound) << where << " point " << k;
      ASSERT_NEAR(glm::length(N), 1.0, 1e-6) << where << " point " << k;
      ++floatPoints;
    }
  }
};

// The rows entry point (PatchSet::EvaluateRows: the kernels storing P and N as float rows, the
// general path redoing the points they hand back) on every target, at every batch size: every
// net but a bicubic polynomial one gives Evaluate's P, N and normalDefined rounded to float bit
// for bit, and a bicubic polynomial one within the bounds above; nothing past the n columns is
// written. The default implementation (through Evaluate) gives Evaluate's values rounded.
TEST(BezierKernelsTest, RowsAreEvaluateRoundedOrWithinTheFloatBoundsOnEveryTarget) {
  const BezierPatchSet set(Patches());
  const EvaluateOnly plain(set);
  const std::vector<glm::dvec2> uv = Points();
  const std::vector<std::vector<SurfaceSample>> expected = GeneralPath(set, uv);
  RowsCheck check;
  for (std::int64_t target : detail::BezierKernelTargets()) {
    const ForcedTarget forced(target);
    const std::string name = detail::BezierKernelTargetName(target);
    for (int p = 0; p < set.NumPatches(); ++p) {
      const bool floatNet = IsFloatNet(set.Patch(p));
      for (size_t count : {size_t(1), size_t(5), size_t(8), size_t(17), size_t(33), uv.size()}) {
        for (const PatchSet* source :
             {static_cast<const PatchSet*>(&set), static_cast<const PatchSet*>(&plain)}) {
          const size_t stride = count + 3;
          std::vector<float> rows(kSampleRows * stride, kUntouched);
          source->EvaluateRows(p, std::span(uv).subspan(0, count), rows.data(), stride);
          const std::string where = name + " patch " + std::to_string(p) + " batch of " +
                                    std::to_string(count) +
                                    (source == &set ? " (kernel rows)" : " (default rows)");
          check.Check(rows, count, stride, expected[p], source == &plain || !floatNet,
                      NetSize(set.Patch(p)), where);
          if (HasFatalFailure()) return;
        }
      }
    }
  }
  // The cone's apex edge was among the points: the redone points' rows were checked too; and
  // float finished most points of the bicubic polynomial nets.
  EXPECT_GT(check.undefined, 0);
  EXPECT_GT(check.floatPoints, 10000);
  std::printf("float rows: largest P error %.3g of the net's size, largest N error %.3g rad\n",
              check.worstP, check.worstN);
}

// Far from the origin, the float rows keep their bounds relative to the net's own size: the
// teapot moved 10^4 of its sizes away, and random bicubic nets of size 10^-3 at 10^3. The kernel
// evaluates the net less its first control point; with the shift taken out, M becomes the
// distance from the origin and the rule leaves every point to the double kernel, which the
// count of float points below catches.
TEST(BezierKernelsTest, FloatRowsKeepTheirBoundsFarFromTheOrigin) {
  std::string error;
  std::vector<BezierPatch> patches;
  const auto teapot = BuiltinModel("builtin:teapot", &error);  // kept alive: the loop reads it
  for (const BezierPatch& p : teapot->Patches()) {
    std::vector<glm::dvec3> pts = p.Points();
    for (glm::dvec3& q : pts) q += glm::dvec3(3e4, -2e4, 1e4);
    patches.emplace_back(3, 3, std::move(pts));
  }
  std::mt19937 rng(41);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<glm::dvec3> pts = RandomPatch(rng, 3, 3, false).Points();
    for (glm::dvec3& q : pts) q = 1e-3 * q + glm::dvec3(1e3, 2e3, -1e3);
    patches.emplace_back(3, 3, std::move(pts));
  }
  const BezierPatchSet set(std::move(patches));
  const std::vector<glm::dvec2> uv = Points();
  const std::vector<std::vector<SurfaceSample>> expected = GeneralPath(set, uv);
  RowsCheck check;
  for (std::int64_t target : detail::BezierKernelTargets()) {
    const ForcedTarget forced(target);
    for (int p = 0; p < set.NumPatches(); ++p) {
      std::vector<float> rows(kSampleRows * uv.size());
      set.EvaluateRows(p, uv, rows.data(), uv.size());
      check.Check(rows, uv.size(), uv.size(), expected[p], false, NetSize(set.Patch(p)),
                  detail::BezierKernelTargetName(target) + " patch " + std::to_string(p));
      if (HasFatalFailure()) return;
    }
  }
  EXPECT_GT(check.floatPoints, 10000);
  std::printf("far from the origin: largest P error %.3g of the net's size, N error %.3g rad\n",
              check.worstP, check.worstN);
}

// The positions entry point (PatchSet::EvaluatePositions, what dicing calls: the positions
// kernel alone, nothing handed back) gives Evaluate's P on every target, at every batch size,
// and writes nothing past its n points; the default implementation (through Evaluate) gives
// the same. Bit for bit, with the one exception the header states: a zero coordinate may differ
// in sign (at the points the full kernels hand back, whose P the general path computes; here
// the rational sphere's pole at v = −0.0 gives +0 against −0). Dicing projects positions, where
// the sign of a zero does not matter.
bool SameBitsButZeroSign(const glm::dvec3& a, const glm::dvec3& b) {
  for (int c = 0; c < 3; ++c)
    if (std::bit_cast<std::uint64_t>(a[c]) != std::bit_cast<std::uint64_t>(b[c]) &&
        !(a[c] == 0.0 && b[c] == 0.0))
      return false;
  return true;
}

TEST(BezierKernelsTest, PositionsAreEvaluatesBitForBitOnEveryTarget) {
  const BezierPatchSet set(Patches());
  const EvaluateOnly plain(set);
  const std::vector<glm::dvec2> uv = Points();
  const std::vector<std::vector<SurfaceSample>> expected = GeneralPath(set, uv);
  const glm::dvec3 untouched(-12345.0);
  for (std::int64_t target : detail::BezierKernelTargets()) {
    const ForcedTarget forced(target);
    const std::string name = detail::BezierKernelTargetName(target);
    for (int p = 0; p < set.NumPatches(); ++p) {
      for (size_t count = 1; count <= uv.size(); count += count < 40 ? 1 : 89) {
        for (const PatchSet* source :
             {static_cast<const PatchSet*>(&set), static_cast<const PatchSet*>(&plain)}) {
          std::vector<glm::dvec3> out(count + 3, untouched);
          source->EvaluatePositions(p, std::span(uv).subspan(0, count),
                                    std::span(out).first(count));
          for (size_t k = 0; k < out.size(); ++k)
            ASSERT_TRUE(k < count ? SameBitsButZeroSign(out[k], expected[p][k].P)
                                  : SameBits(out[k], untouched))
                << name << " patch " << p << " (" << set.Patch(p).DegreeU() << "x"
                << set.Patch(p).DegreeV() << (set.Patch(p).IsRational() ? " rational" : "")
                << ") batch of " << count << " point " << k
                << (source == &set ? " (kernel)" : " (default)") << ": " << out[k].x << ","
                << out[k].y << "," << out[k].z << " against " << expected[p][k].P.x << ","
                << expected[p][k].P.y << "," << expected[p][k].P.z;
        }
      }
    }
  }
}

TEST(BezierKernelsTest, DegeneratePointsGetTheLimitNormalOnEveryTarget) {
  // Independent of the general path: the sphere's poles are (0,0,±1) and the teapot's knob
  // (patches 20-23) has a vertical normal along its collapsed v = 0 edge.
  std::string error;
  const auto teapot = BuiltinModel("builtin:teapot", &error);
  ASSERT_TRUE(teapot) << error;
  const auto sphere = MakeRationalSphere();
  std::vector<glm::dvec2> edge;
  for (int k = 0; k <= 20; ++k) edge.push_back({k / 20.0, 0.0});
  std::vector<SurfaceSample> out(edge.size());
  for (std::int64_t target : detail::BezierKernelTargets()) {
    const ForcedTarget forced(target);
    const std::string name = detail::BezierKernelTargetName(target);
    for (int patch = 0; patch < 8; ++patch) {
      sphere->Evaluate(patch, edge, out);
      for (const SurfaceSample& s : out) {
        ASSERT_TRUE(s.normalDefined) << name;
        // 1e-12: the limit Suv × Sv at a pole of the exact sphere, rounding only.
        EXPECT_LT(glm::length(s.N - glm::dvec3(0, 0, patch < 4 ? 1.0 : -1.0)), 1e-12) << name;
      }
    }
    for (int patch = 20; patch < 24; ++patch) {
      teapot->Evaluate(patch, edge, out);
      for (const SurfaceSample& s : out) {
        ASSERT_TRUE(s.normalDefined) << name;
        EXPECT_LT(glm::length(s.N - glm::dvec3(0, 0, 1)), 1e-12) << name;
      }
    }
  }
}

}  // namespace
}  // namespace patchlight
