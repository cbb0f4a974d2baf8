#include "surfaces/builtin_models.h"

#include "surfaces/bpt_reader.h"

#include <glm/geometric.hpp>

#include <array>
#include <cmath>
#include <numbers>

namespace patchlight::detail {
extern const char kTeapotBpt[];  // generated from samples/models/teapot.bpt
}  // namespace patchlight::detail

namespace patchlight {
namespace {

// A rational quadratic arc: control points (2D) and weights. A circular arc of opening angle θ
// is exactly {start, corner, end} with weights {1, cos(θ/2), 1}; quarter arcs here.
struct Arc {
  std::array<glm::dvec2, 3> p;
  std::array<double, 3> w;
};

// The quarter arc of the circle (centre c, radius r) from angle a to a + 90°, or back from
// a + 90° to a when `reversed`. The corner is where the two end tangents meet: c + r·(e0 + e1).
Arc QuarterArc(glm::dvec2 c, double r, double a, bool reversed = false) {
  const glm::dvec2 e0(std::cos(a), std::sin(a));
  const glm::dvec2 e1(-e0.y, e0.x);  // e0 turned by +90°
  Arc arc{{c + r * e0, c + r * (e0 + e1), c + r * e1}, {1.0, std::sqrt(0.5), 1.0}};
  if (reversed) std::swap(arc.p[0], arc.p[2]);
  return arc;
}

// Surface of revolution about z, as a tensor product: the azimuth arc `around` (unit circle,
// rows' fast index j, the u direction) times the profile `profile` in the (radius, z) plane
// (slow index i, the v direction). P[i][j] = (ρ_i·a_j.x, ρ_i·a_j.y, z_i), w = w_i·w_j: exact,
// because a(u) = Σ B_j w_j a_j / Σ B_j w_j is a point of the unit circle and the profile
// factors out.
template <size_t kRows>
BezierPatch Revolve(const Arc& around, const std::array<glm::dvec2, kRows>& profile,
                    const std::array<double, kRows>& profileWeights) {
  std::vector<glm::dvec3> points;
  std::vector<double> weights;
  for (size_t i = 0; i < kRows; ++i) {
    for (int j = 0; j < 3; ++j) {
      points.emplace_back(profile[i].x * around.p[j].x, profile[i].x * around.p[j].y, profile[i].y);
      weights.push_back(profileWeights[i] * around.w[j]);
    }
  }
  return BezierPatch(2, static_cast<int>(kRows) - 1, std::move(points), std::move(weights));
}

constexpr double kHalfPi = 0.5 * std::numbers::pi;

}  // namespace

std::shared_ptr<BezierPatchSet> MakeRationalSphere() {
  // Each octant: profile from the pole (v = 0, radius 0) to the equator (v = 1). Orientation:
  // Sv points away from the pole, so for N = Su × Sv outward Su must run clockwise seen from
  // the pole: clockwise about +z in the north (azimuth arc reversed), counter-clockwise in
  // the south.
  auto set = std::make_shared<BezierPatchSet>();
  for (int hemisphere = 0; hemisphere < 2; ++hemisphere) {
    const double z = hemisphere == 0 ? 1.0 : -1.0;
    // The profile is the quarter meridian, a rational quadratic arc with corner (1, ±1).
    // North: (0,1) → (1,1) → (1,0) in (ρ,z); South: (0,−1) → (1,−1) → (1,0).
    std::array<glm::dvec2, 3> rz{glm::dvec2(0.0, z), glm::dvec2(1.0, z), glm::dvec2(1.0, 0.0)};
    for (int q = 0; q < 4; ++q) {
      const Arc around = QuarterArc({0.0, 0.0}, 1.0, q * kHalfPi, /*reversed=*/hemisphere == 0);
      set->Add(Revolve(around, rz, {1.0, std::sqrt(0.5), 1.0}));
    }
  }
  return set;
}

std::shared_ptr<BezierPatchSet> MakeRationalTorus() {
  // u: azimuth, counter-clockwise about +z; v: tube angle θ with profile
  // (ρ, z) = (R + r·cos θ, r·sin θ), counter-clockwise in the (ρ, z) plane. At θ = 0:
  // Su ∝ +azimuthal, Sv ∝ +z, so Su × Sv ∝ +radial: outward.
  auto set = std::make_shared<BezierPatchSet>();
  for (int t = 0; t < 4; ++t) {
    const Arc tube = QuarterArc({kTorusMajorRadius, 0.0}, kTorusMinorRadius, t * kHalfPi);
    for (int q = 0; q < 4; ++q) {
      const Arc around = QuarterArc({0.0, 0.0}, 1.0, q * kHalfPi);
      set->Add(Revolve(around, tube.p, tube.w));
    }
  }
  return set;
}

std::shared_ptr<BezierPatchSet> MakeRationalCylinder() {
  // u: azimuth counter-clockwise about +z; v: z from −1 to 1 (linear). Su × Sv ∝ radial.
  auto set = std::make_shared<BezierPatchSet>();
  const std::array<glm::dvec2, 2> rz{glm::dvec2(1.0, -1.0), glm::dvec2(1.0, 1.0)};
  for (int q = 0; q < 4; ++q) {
    const Arc around = QuarterArc({0.0, 0.0}, 1.0, q * kHalfPi);
    set->Add(Revolve(around, rz, {1.0, 1.0}));
  }
  return set;
}

glm::dvec3 SphereNormal(const glm::dvec3& P) {
  return glm::normalize(P);
}

glm::dvec3 TorusNormal(const glm::dvec3& P) {
  // Nearest point of the core circle (radius R in the z = 0 plane): R·(x, y, 0)/|(x, y)|.
  const double rho = std::hypot(P.x, P.y);
  const glm::dvec3 c = rho > 0.0 ? kTorusMajorRadius * glm::dvec3(P.x / rho, P.y / rho, 0.0)
                                 : glm::dvec3(kTorusMajorRadius, 0.0, 0.0);
  return glm::normalize(P - c);
}

glm::dvec3 CylinderNormal(const glm::dvec3& P) {
  return glm::normalize(glm::dvec3(P.x, P.y, 0.0));
}

std::vector<std::string> BuiltinModelNames() {
  return {"builtin:teapot", "builtin:sphere", "builtin:torus", "builtin:cylinder"};
}

bool IsBuiltinName(std::string_view name) {
  return name.starts_with(kBuiltinPrefix);
}

std::shared_ptr<BezierPatchSet> BuiltinModel(std::string_view name, std::string* error) {
  if (name == "builtin:teapot") {
    // The same reader as for files: the embedded text is samples/models/teapot.bpt verbatim.
    return ReadBptText(detail::kTeapotBpt, "builtin:teapot", error);
  }
  if (name == "builtin:sphere") return MakeRationalSphere();
  if (name == "builtin:torus") return MakeRationalTorus();
  if (name == "builtin:cylinder") return MakeRationalCylinder();
  if (error) {
    std::string list;
    for (const std::string& n : BuiltinModelNames()) list += (list.empty() ? "" : ", ") + n;
    *error = std::string(name) + ": unknown built-in model, expected one of " + list;
  }
  return nullptr;
}

ClosedFormNormal BuiltinClosedFormNormal(std::string_view name) {
  if (name == "builtin:sphere") return &SphereNormal;
  if (name == "builtin:torus") return &TorusNormal;
  if (name == "builtin:cylinder") return &CylinderNormal;
  return nullptr;
}

}  // namespace patchlight
