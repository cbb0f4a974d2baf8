// Closed-form surfaces: every position, derivative and normal is written out, so tests can
// hold the tessellation and the renderer against exact answers.
#include "surfaces/analytic_surfaces.h"

#include <glm/geometric.hpp>

#include <cmath>
#include <numbers>

namespace patchlight {
namespace {

constexpr double kPi = std::numbers::pi;

// A grid of patches over one rectangular parameter range [0,1]²(s,t); concrete kinds map
// (s,t) to geometry. Patch (i,j) covers s ∈ [i, i+1]/nu, t ∈ [j, j+1]/nv.
class GridPatchSet : public PatchSet {
 public:
  GridPatchSet(int nu, int nv) : nu_(std::max(1, nu)), nv_(std::max(1, nv)) {}

  int NumPatches() const override { return nu_ * nv_; }
  PatchDomain Domain(int) const override { return PatchDomain::Quad; }

  void Evaluate(int patch, std::span<const glm::dvec2> uv, std::span<SurfaceSample> out,
                std::span<SecondDerivatives> second) const override {
    const int i = patch % nu_, j = patch / nu_;
    for (size_t k = 0; k < uv.size(); ++k) {
      const double u = std::clamp(uv[k].x, 0.0, 1.0), v = std::clamp(uv[k].y, 0.0, 1.0);
      const double s = (i + u) / nu_, t = (j + v) / nv_;
      SecondDerivatives d2;
      EvaluateST(s, t, out[k], d2);
      // Chain rule: d/du = (1/nu)·d/ds, d/dv = (1/nv)·d/dt.
      out[k].dPdu /= nu_;
      out[k].dPdv /= nv_;
      if (!second.empty()) {
        second[k].d2Pduu = d2.d2Pduu / double(nu_ * nu_);
        second[k].d2Pduv = d2.d2Pduv / double(nu_ * nv_);
        second[k].d2Pdvv = d2.d2Pdvv / double(nv_ * nv_);
      }
    }
  }

  // Bounds from a dense sample padded by the largest chord sagitta the subclass reports.
  Bounds3 PatchBounds(int patch) const override {
    constexpr int kN = 8;
    Bounds3 b;
    const int i = patch % nu_, j = patch / nu_;
    for (int a = 0; a <= kN; ++a) {
      for (int c = 0; c <= kN; ++c) {
        SurfaceSample s;
        SecondDerivatives d2;
        EvaluateST((i + double(a) / kN) / nu_, (j + double(c) / kN) / nv_, s, d2);
        b.Extend(s.P);
      }
    }
    const double pad = Sagitta(1.0 / (kN * nu_), 1.0 / (kN * nv_));
    b.min -= glm::dvec3(pad);
    b.max += glm::dvec3(pad);
    return b;
  }

 protected:
  // Position, (s,t)-derivatives and unit normal at (s,t) ∈ [0,1]².
  virtual void EvaluateST(double s, double t, SurfaceSample& out, SecondDerivatives& d2) const = 0;
  // An upper bound on how far the surface leaves the bounding box of samples spaced ds, dt.
  virtual double Sagitta(double ds, double dt) const = 0;

 private:
  int nu_, nv_;
};

class Plane final : public GridPatchSet {
 public:
  Plane(glm::dvec3 o, glm::dvec3 eu, glm::dvec3 ev, int nu, int nv)
      : GridPatchSet(nu, nv), o_(o), eu_(eu), ev_(ev) {
    const glm::dvec3 c = glm::cross(eu, ev);
    const double len = glm::length(c);
    n_ = len > 0.0 ? c / len : glm::dvec3(0.0);
  }

 protected:
  void EvaluateST(double s, double t, SurfaceSample& out, SecondDerivatives& d2) const override {
    out.P = o_ + s * eu_ + t * ev_;
    out.dPdu = eu_;
    out.dPdv = ev_;
    out.N = n_;
    out.normalDefined = n_ != glm::dvec3(0.0);
    d2 = SecondDerivatives{};
  }
  double Sagitta(double, double) const override { return 0.0; }

 private:
  glm::dvec3 o_, eu_, ev_, n_;
};

class Sphere final : public GridPatchSet {
 public:
  Sphere(glm::dvec3 c, double r, int nu, int nv) : GridPatchSet(nu, nv), c_(c), r_(r) {}

 protected:
  // P = c + r(cosθ cosφ, cosθ sinφ, sinθ), φ = 2πs, θ = π(t − ½);
  // dP/dφ × dP/dθ = r² cosθ · (P − c)/r: outward, vanishing at the poles.
  void EvaluateST(double s, double t, SurfaceSample& out, SecondDerivatives& d2) const override {
    const double phi = 2.0 * kPi * s, theta = kPi * (t - 0.5);
    const double cp = std::cos(phi), sp = std::sin(phi), ct = std::cos(theta), st = std::sin(theta);
    const glm::dvec3 radial(ct * cp, ct * sp, st);
    out.P = c_ + r_ * radial;
    const double dPhi = 2.0 * kPi, dTheta = kPi;  // dφ/ds, dθ/dt
    out.dPdu = r_ * ct * glm::dvec3(-sp, cp, 0.0) * dPhi;
    out.dPdv = r_ * glm::dvec3(-st * cp, -st * sp, ct) * dTheta;
    out.N = radial;  // exact everywhere, including the radial limit at the poles
    out.normalDefined = true;
    d2.d2Pduu = r_ * ct * glm::dvec3(-cp, -sp, 0.0) * (dPhi * dPhi);
    d2.d2Pduv = r_ * (-st) * glm::dvec3(-sp, cp, 0.0) * (dPhi * dTheta);
    d2.d2Pdvv = -r_ * radial * (dTheta * dTheta);
  }
  // Chord sagitta r(1 − cos(α/2)) ≤ r·α²/8 per direction, summed.
  double Sagitta(double ds, double dt) const override {
    const double a = 2.0 * kPi * ds, b = kPi * dt;
    return r_ * (a * a + b * b) / 8.0;
  }

 private:
  glm::dvec3 c_;
  double r_;
};

class Torus final : public GridPatchSet {
 public:
  Torus(glm::dvec3 c, double major, double minor, int nu, int nv)
      : GridPatchSet(nu, nv), c_(c), R_(major), r_(minor) {}

 protected:
  // P = c + ((R + r cosψ) cosφ, (R + r cosψ) sinφ, r sinψ), φ = 2πs, ψ = 2πt.
  void EvaluateST(double s, double t, SurfaceSample& out, SecondDerivatives& d2) const override {
    const double phi = 2.0 * kPi * s, psi = 2.0 * kPi * t, k = 2.0 * kPi;
    const double cp = std::cos(phi), sp = std::sin(phi), cs = std::cos(psi), ss = std::sin(psi);
    const double w = R_ + r_ * cs;
    const glm::dvec3 tube(cs * cp, cs * sp, ss);
    out.P = c_ + glm::dvec3(w * cp, w * sp, r_ * ss);
    out.dPdu = w * glm::dvec3(-sp, cp, 0.0) * k;
    out.dPdv = r_ * glm::dvec3(-ss * cp, -ss * sp, cs) * k;
    out.N = tube;  // dP/dφ × dP/dψ = w·r·tube, outward for R > r
    out.normalDefined = true;
    d2.d2Pduu = w * glm::dvec3(-cp, -sp, 0.0) * (k * k);
    d2.d2Pduv = -r_ * ss * glm::dvec3(-sp, cp, 0.0) * (k * k);
    d2.d2Pdvv = -r_ * glm::dvec3(cs * cp, cs * sp, ss) * (k * k);
  }
  double Sagitta(double ds, double dt) const override {
    const double a = 2.0 * kPi * ds, b = 2.0 * kPi * dt;
    return ((R_ + r_) * a * a + r_ * b * b) / 8.0;
  }

 private:
  glm::dvec3 c_;
  double R_, r_;
};

}  // namespace

std::shared_ptr<const PatchSet> MakePlane(glm::dvec3 origin, glm::dvec3 edgeU, glm::dvec3 edgeV,
                                          int patchesU, int patchesV) {
  return std::make_shared<Plane>(origin, edgeU, edgeV, patchesU, patchesV);
}

std::shared_ptr<const PatchSet> MakeSphere(glm::dvec3 center, double radius, int patchesU,
                                           int patchesV) {
  return std::make_shared<Sphere>(center, radius, patchesU, patchesV);
}

std::shared_ptr<const PatchSet> MakeTorus(glm::dvec3 center, double majorRadius, double minorRadius,
                                          int patchesU, int patchesV) {
  return std::make_shared<Torus>(center, majorRadius, minorRadius, patchesU, patchesV);
}

}  // namespace patchlight
