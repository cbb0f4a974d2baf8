// patchlight — surfaces: models compiled into the program, named `builtin:<name>`.
//
//  - builtin:teapot    Newell's Utah teapot, 32 bicubic patches (samples/models/teapot.bpt,
//                      parsed by the same .bpt reader as any file). +z up.
//  - builtin:sphere    the unit sphere, exactly: 8 rational biquadratic patches, one per octant.
//                      v = 0 is each patch's pole (a collapsed edge), v = 1 the equator.
//  - builtin:torus     a torus about the z axis, major radius kTorusMajorRadius = 1, tube
//                      radius kTorusMinorRadius = 0.25, exactly: 16 rational biquadratic
//                      patches (u around the axis, v around the tube).
//  - builtin:cylinder  the open cylinder x² + y² = 1, −1 ≤ z ≤ 1 (radius 1, height 2), exactly:
//                      4 rational patches of degree 2×1 (u around the axis, v along z).
// Every one is outward-oriented: N = dPdu × dPdv points out of the solid. The analytic shapes'
// closed-form normals (the gradients of their implicit equations) are exposed for tests.
#pragma once

#include "surfaces/bezier_patch.h"

#include <glm/vec3.hpp>

#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace patchlight {

/// The prefix that names a built-in model rather than a file.
inline constexpr std::string_view kBuiltinPrefix = "builtin:";
/// builtin:torus's distance from the z axis to the tube's centre circle.
inline constexpr double kTorusMajorRadius = 1.0;
/// builtin:torus's tube radius.
inline constexpr double kTorusMinorRadius = 0.25;

/// The names BuiltinModel accepts, with the prefix ("builtin:teapot", ...), for --help.
std::vector<std::string> BuiltinModelNames();

/// True if `name` starts with "builtin:".
bool IsBuiltinName(std::string_view name);

/// The model called `name` ("builtin:teapot", ...); nullptr and a one-line message listing the
/// valid names if there is none.
std::shared_ptr<BezierPatchSet> BuiltinModel(std::string_view name, std::string* error);

/// The exact outward unit normal of an analytic built-in at a point P on it.
using ClosedFormNormal = glm::dvec3 (*)(const glm::dvec3& P);
/// The closed-form normal of builtin:sphere / torus / cylinder; nullptr for the teapot or an
/// unknown name.
ClosedFormNormal BuiltinClosedFormNormal(std::string_view name);

/// Closed-form outward normals: sphere P/|P|; torus (P − c)/|P − c| with c the nearest point of
/// the core circle; cylinder (x, y, 0)/|(x, y)|.
glm::dvec3 SphereNormal(const glm::dvec3& P);
glm::dvec3 TorusNormal(const glm::dvec3& P);
glm::dvec3 CylinderNormal(const glm::dvec3& P);

/// The patch sets themselves (what BuiltinModel returns for the analytic names).
std::shared_ptr<BezierPatchSet> MakeRationalSphere();
std::shared_ptr<BezierPatchSet> MakeRationalTorus();
std::shared_ptr<BezierPatchSet> MakeRationalCylinder();

}  // namespace patchlight
