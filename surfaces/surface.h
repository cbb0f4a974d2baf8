// patchlight — surfaces: "where is the surface, and which way does it face".
//
// Principles (every surface kind follows them):
//  - A surface is a PatchSet: a list of patches, each over its own parameter domain, the unit
//    square [0,1]² (PatchDomain::Quad) or the unit triangle u,v ≥ 0, u+v ≤ 1
//    (PatchDomain::Triangle, Loop faces).
//  - For a Bézier patch with control points P[i][j], u runs along j (the column, the fast index
//    in a file) and v along i (the row), so dPdu differentiates along a row.
//  - Orientation: the normal is N = normalize(dPdu × dPdv). Whether that points out of a model
//    is a property of the model (teapot: outward; Newell's teacup and teaspoon: inward); the
//    renderer lights two-sided, and SceneObject::flipNormals reverses it.
//  - Degenerate points (a collapsed edge, a pole, a vanishing Jacobian) get the limit normal
//    from second derivatives, in the patch's orientation; where no limit exists (a cone apex)
//    normalDefined is false and N is (0,0,0). A NaN never leaves this library.
//  - Geometry is double precision. Evaluation is const and thread-safe: any number of threads
//    may call Evaluate on one PatchSet at once.
#pragma once

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <algorithm>
#include <cstddef>
#include <limits>
#include <span>

namespace patchlight {

struct PatchTrim;  // surfaces/trim_patch_set.h

/// Axis-aligned bounding box; empty (min > max) until extended.
struct Bounds3 {
  glm::dvec3 min{std::numeric_limits<double>::infinity()};
  glm::dvec3 max{-std::numeric_limits<double>::infinity()};

  /// True until the first Extend (or when min > max on any axis).
  bool Empty() const { return min.x > max.x || min.y > max.y || min.z > max.z; }
  /// Grows the box to contain `p`.
  void Extend(const glm::dvec3& p) {
    min = glm::dvec3(std::min(min.x, p.x), std::min(min.y, p.y), std::min(min.z, p.z));
    max = glm::dvec3(std::max(max.x, p.x), std::max(max.y, p.y), std::max(max.z, p.z));
  }
  /// Grows the box to contain `b` (an empty `b` changes nothing).
  void Extend(const Bounds3& b) {
    if (b.Empty()) return;
    Extend(b.min);
    Extend(b.max);
  }
  /// max − min; (0,0,0) for an empty box.
  glm::dvec3 Diagonal() const { return Empty() ? glm::dvec3(0.0) : max - min; }
  /// The midpoint of min and max; (0,0,0) for an empty box.
  glm::dvec3 Center() const { return Empty() ? glm::dvec3(0.0) : 0.5 * (min + max); }
};

/// The parameter domain of one patch.
enum class PatchDomain {
  Quad,      ///< the unit square [0,1]²
  Triangle,  ///< the unit triangle u ≥ 0, v ≥ 0, u + v ≤ 1
};

/// Position, first derivatives and unit normal at one (u,v).
struct SurfaceSample {
  glm::dvec3 P{0.0};     ///< position, in the PatchSet's (object) space
  glm::dvec3 dPdu{0.0};  ///< ∂P/∂u, along a control-net row
  glm::dvec3 dPdv{0.0};  ///< ∂P/∂v, across rows
  /// Unit normal in the orientation of dPdu × dPdv, the limit at degenerate points;
  /// (0,0,0) when normalDefined is false.
  glm::dvec3 N{0.0};
  /// False only where the surface has no normal at all (a cone apex).
  bool normalDefined = false;
};

/// The rows of PatchSet::EvaluateRows: position, unit normal, and 1 where normalDefined (else 0),
/// in float, the precision of the lighting that reads them (render/shading_points.h).
enum SampleRow : int {
  kSamplePx,
  kSamplePy,
  kSamplePz,
  kSampleNx,
  kSampleNy,
  kSampleNz,
  kSampleDefined,
  kSampleRows
};

/// One sample into rows, each value rounded to the nearest float: at[c·stride] for each
/// SampleRow c.
inline void WriteSampleRows(const SurfaceSample& s, float* at, std::size_t stride) {
  at[kSamplePx * stride] = float(s.P.x);
  at[kSamplePy * stride] = float(s.P.y);
  at[kSamplePz * stride] = float(s.P.z);
  at[kSampleNx * stride] = float(s.N.x);
  at[kSampleNy * stride] = float(s.N.y);
  at[kSampleNz * stride] = float(s.N.z);
  at[kSampleDefined * stride] = s.normalDefined ? 1.0f : 0.0f;
}

/// Second derivatives at one (u,v).
struct SecondDerivatives {
  glm::dvec3 d2Pduu{0.0};  ///< ∂²P/∂u²
  glm::dvec3 d2Pduv{0.0};  ///< ∂²P/∂u∂v
  glm::dvec3 d2Pdvv{0.0};  ///< ∂²P/∂v²

  /// With respect to parameters scaled by `s` (d/du' = s·d/du): each times s².
  void Rescale(double s) {
    const double s2 = s * s;
    d2Pduu *= s2;
    d2Pduv *= s2;
    d2Pdvv *= s2;
  }
};

/// A list of patches. The hot call is batched: one virtual call evaluates a span of (u,v).
class PatchSet {
 public:
  virtual ~PatchSet() = default;

  /// Number of patches; patch indices run 0..NumPatches()−1.
  virtual int NumPatches() const = 0;
  /// The parameter domain of patch `patch` (the unit square, or the unit triangle for Loop).
  virtual PatchDomain Domain(int patch) const = 0;

  /// Evaluates patch `patch` at every uv[k] into out[k] (out.size() == uv.size()). When
  /// `second` is not empty it has the same size and receives the second derivatives.
  /// Coordinates outside the domain are clamped into it.
  virtual void Evaluate(int patch, std::span<const glm::dvec2> uv, std::span<SurfaceSample> out,
                        std::span<SecondDerivatives> second = {}) const = 0;

  /// Evaluates patch `patch` at every uv[k] into float rows (structure of arrays, what batched
  /// shading reads): rows[c·stride + k] for each SampleRow c, stride ≥ uv.size(). The values
  /// are Evaluate's rounded to float (WriteSampleRows), but where a set says otherwise: bicubic
  /// polynomial Bézier patches are evaluated in float, within the bounds of
  /// surfaces/bezier_kernels.h. The default goes through Evaluate and transposes; a set with a
  /// vector kernel writes the rows directly.
  virtual void EvaluateRows(int patch, std::span<const glm::dvec2> uv, float* rows,
                            std::size_t stride) const {
    EvaluateInChunks(patch, uv, [&](std::size_t k, const SurfaceSample& s) {
      WriteSampleRows(s, rows + k, stride);
    });
  }

  /// Evaluate's positions alone: out[k] = P at uv[k] (out.size() == uv.size()), the same bits
  /// as Evaluate's P but perhaps for the sign of a zero coordinate (BezierPatchSet's kernel:
  /// surfaces/bezier_kernels.h). What dicing needs; the default goes through Evaluate, a set
  /// with a vector kernel skips the derivatives and normals.
  virtual void EvaluatePositions(int patch, std::span<const glm::dvec2> uv,
                                 std::span<glm::dvec3> out) const {
    EvaluateInChunks(patch, uv, [&](std::size_t k, const SurfaceSample& s) { out[k] = s.P; });
  }

  /// Conservative bounds of the patch (its control hull, or tighter).
  virtual Bounds3 PatchBounds(int patch) const = 0;

  /// The patch's trim (which of its (u,v) belong to the surface), or nullptr when the whole
  /// domain does. Asked once per patch when it is diced, so untrimmed sets pay nothing.
  virtual const PatchTrim* Trim(int /*patch*/) const { return nullptr; }

  /// Bounds of the whole set.
  Bounds3 Bounds() const {
    Bounds3 b;
    for (int p = 0; p < NumPatches(); ++p) b.Extend(PatchBounds(p));
    return b;
  }

  /// Convenience: one point.
  SurfaceSample EvaluateOne(int patch, glm::dvec2 uv) const {
    SurfaceSample s;
    Evaluate(patch, std::span<const glm::dvec2>(&uv, 1), std::span<SurfaceSample>(&s, 1));
    return s;
  }

 private:
  // The default EvaluateRows and EvaluatePositions: Evaluate in chunks of 32 points on the
  // stack, then use(k, sample of point k) for every point.
  template <class Use>
  void EvaluateInChunks(int patch, std::span<const glm::dvec2> uv, Use&& use) const {
    constexpr std::size_t kChunk = 32;
    SurfaceSample s[kChunk];
    for (std::size_t first = 0; first < uv.size(); first += kChunk) {
      const std::size_t n = std::min(kChunk, uv.size() - first);
      Evaluate(patch, uv.subspan(first, n), std::span<SurfaceSample>(s, n));
      for (std::size_t k = 0; k < n; ++k) use(first + k, s[k]);
    }
  }
};

}  // namespace patchlight
