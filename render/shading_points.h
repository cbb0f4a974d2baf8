// patchlight — render: the phong mode's lighting of a batch of evaluated samples. Each sample
// goes to world space (position by worldFromObject, the exact normal by its inverse
// transpose, V toward the eye), its normal is flipped for SceneObject::flipNormals and turned
// toward the viewer, and the batch is lit by ShadeBatch (shading/phong_batch.h).
//
// Principles:
//  - The world-space step is float, the lighting's precision (phong_batch.h): the samples' P and
//    N are rounded to float (the rows of PatchSet::EvaluateRows are float already), and so are
//    the frame's matrices, eye and backward. Its vector kernel (Highway, one per instruction
//    set, chosen at run time; 16 points per AVX-512 vector) repeats ShadingPointOf's operations
//    in the same order without fused multiply-adds, so its floats are ShadingPointOf's bit for
//    bit on every target; ShadingPointOf is the rule applied one point at a time. Float moves a
//    world-space point by a few units in the last place of its coordinates and a direction by
//    ~1e-7 rad, under the lighting's own rounding (~1e-5 of a colour).
//  - A sample with no normal (normalDefined false, or one that does not survive the transform:
//    non-finite or zero) is lit facing the viewer (N = V).
//  - Internal to render/. Thread-safe; no allocation.
#pragma once

#include "shading/phong.h"
#include "surfaces/surface.h"

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace patchlight {

/// What carries one object's samples to world space and toward the viewer.
struct WorldFrame {
  glm::dmat4 worldFromObject{1.0};
  glm::dmat3 normalFromObject{1.0};  ///< inverse transpose of worldFromObject's 3×3 part
  glm::dvec3 eye{0.0};
  /// V of an orthographic camera (everywhere) and of a point at the eye: −Camera::Forward().
  glm::dvec3 backward{0.0, 0.0, 1.0};
  bool orthographic = false;
  bool flipNormals = false;
};

/// Colours samples eval[0..n) of one object with material `m` into colour[where[k]]
/// (colour[k] when `where` is null), non-finite channels set to 0. Equal, within ShadeBatch's
/// bound, to Shade at ShadingPointOf of each sample.
void LightSamples(std::span<const SurfaceSample> eval, const WorldFrame& frame, const Material& m,
                  std::span<const PreparedLight> lights, glm::vec3 ambient,
                  const std::uint32_t* where, glm::vec3* colour);

/// LightSamples of patch `patch` of `surface` at uv[0..n), evaluated as rows
/// (PatchSet::EvaluateRows) that the world-space step reads as they are: the same colours as
/// LightSamples of PatchSet::Evaluate's samples, bit for bit, without the whole samples.
void LightPatchSamples(const PatchSet& surface, int patch, std::span<const glm::dvec2> uv,
                       const WorldFrame& frame, const Material& m,
                       std::span<const PreparedLight> lights, glm::vec3 ambient,
                       const std::uint32_t* where, glm::vec3* colour);

namespace detail {

/// Points per kernel pass (its buffers live on the stack); LightSamples splits larger batches.
inline constexpr std::size_t kShadingPointsMaxBatch = 256;
/// Row stride of ToShadingPoints' output: the batch and a block of padding.
inline constexpr std::size_t kShadingPointsStride = kShadingPointsMaxBatch + 16;

/// One sample's shading point, the scalar rule: P and V = Camera::ToEye(P) in world space, N the
/// normalized (M⁻¹)ᵀ·N (V where undefined), negated for flipNormals where defined, then turned
/// toward V (negated where N·V < 0); all in float, from the sample and the frame rounded to
/// float.
ShadingPoint ShadingPointOf(const SurfaceSample& s, const WorldFrame& frame);

/// ShadingPointOf of eval[0..n), n ≤ kShadingPointsMaxBatch, into the rows of
/// shading/phong_batch.h: out[c·kShadingPointsStride + k] (rows up to n rounded up to a whole
/// vector are written).
void ToShadingPoints(const SurfaceSample* eval, std::size_t n, const WorldFrame& frame, float* out);

/// ToShadingPoints of n ≤ kShadingPointsMaxBatch samples given as rows (surface.h's SampleRow
/// layout, row stride kShadingPointsStride); rows n up to a whole vector are overwritten with
/// padding.
void RowsToShadingPoints(float* rows, std::size_t n, const WorldFrame& frame, float* out);

/// The Highway targets this build has kernels for and this CPU runs, best first.
std::vector<std::int64_t> ShadingPointsTargets();

}  // namespace detail
}  // namespace patchlight
