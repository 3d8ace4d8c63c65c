// costa/deformable/materials/elastic_failure.h — linear elastic with a rate-dependent failure
// stress and erosion (ribs and sternum, thesis section 2.3.1).
//
// Thesis 2.3.1: "Both the sternum and the ribs were modeled using a linear elastic
// rate-dependent model, which accounts for rate effects and fracture. When an element reaches
// the critical failure stress it is deleted and rib fracture is predicted" (E = 26 000 MPa,
// Deng et al. 1999). The thesis gives neither the criterion nor the rate law; costa uses:
//   stress:    hypoelastic linear elastic, Jaumann rate (as LinearElastic, LS-DYNA *MAT_ELASTIC);
//   criterion: maximum principal (tensile) Cauchy stress σ₁ ≥ σ_f(ε̇). Bone in bending fails on
//              the tensile side (thesis 2.3.1, after Nahum and Melvin 2002);
//   rate law:  Cowper–Symonds scaling of the failure stress, the rate law LS-DYNA uses for
//              rate-dependent strength (e.g. *MAT_PIECEWISE_LINEAR_PLASTICITY C, P):
//                 σ_f(ε̇) = SIGF · (1 + (ε̇ / C)^(1/P)),   C = 0 → rate independent,
//              with ε̇ = |n₁·D·n₁| the strain rate along the principal direction n₁ of σ₁ (the
//              fracture-normal strain rate; the axial strain rate in uniaxial tension or in a
//              bent fibre).
// Once σ₁ ≥ σ_f the point is failed for good: History::failed is set, its stress is zero from
// then on, and the element kernel erodes the element (its strain energy goes to "eroded").
//
// Crack closure (Params::crack_closure, body key rib_fracture=crack_closure; BEAM section points
// only, elements/beam2_bs.h uniaxialPointUpdate): a failed fibre carries COMPRESSION across its
// closed crack and nothing in tension — unilateral contact of the two fracture surfaces. The
// crack is taken across the fibre (its normal the beam axis: a rib breaks through its
// cross-section in bending). Derivation, uniaxial fibre, strain ε = ∫ε̇_xx dt (log strain) from
// the stress-free reference:
//   at failure (ε = ε_f) the two pieces spring back to stress-free (brittle, the stored
//   ½σ_f ε_f per unit volume is lost), so the whole strain is crack opening: w/ℓ = ε − ε_el with
//   ε_el = 0 while open;
//   the opening closes when w = 0, i.e. when ε returns to 0 — the strain at which the intact
//   fibre would turn compressive; with the faces in contact the pieces carry ε_el = ε < 0.
//   Hence, after failure,   σ_xx = E · min(ε, 0),   τ_xy = τ_xz = 0,
//   ε tracked from the moment of failure as g = ε_el,xx(at failure) + ∫ε̇_xx dt, with
//   ε_el,xx = (σ_xx − ν(σ_yy + σ_zz))/E of the stress at failure (σ_f/E in uniaxial tension;
//   History::crack_strain). The faces are frictionless (no shear across the crack: a fully
//   cracked section has no torsional stiffness). The failed fibre is hyperelastic,
//   W(g) = ½ E min(g, 0)², σ = dW/dg: any strain cycle after failure does zero net work; the
//   energy lost is the ½σ_f ε_f at fracture. No compressive failure (as the intact point). An
//   element whose section points have all cracked does NOT erode (it still carries compression;
//   deformable/solver.cpp); the fracture sensor counts a section through-cracked once all its
//   points have failed (cases/harness FractureMonitor). Solids and shells of this material
//   ignore the flag (a failed point carries nothing and the element erodes, as before).
#pragma once

#include <Eigen/Eigenvalues>
#include <cmath>
#include <vector>

#include "deformable/materials/material.h"

namespace costa::fe {

struct ElasticFailure {
  static constexpr const char* kName = "elastic_rate_failure";
  struct Params {
    double density = 0.0;         ///< ρ [kg/m³]
    double youngs = 0.0;          ///< E [Pa] (26e9 for the thesis ribs and sternum)
    double poisson = 0.0;         ///< ν [-]
    double failure_stress = 0.0;  ///< SIGF: quasi-static tensile failure stress [Pa]
    double cs_c = 0.0;            ///< Cowper–Symonds C [1/s]; 0 = no rate effect
    double cs_p = 1.0;            ///< Cowper–Symonds P [-]
    /// Beam section points: after failure the fibre carries compression across its closed crack
    /// (crackFibreUpdate) and its element does not erode; false: it carries nothing and erodes.
    /// Set by models/thorax (rib_fracture=crack_closure), not a deck parameter.
    bool crack_closure = false;
    double lambda() const { return youngs * poisson / ((1 + poisson) * (1 - 2 * poisson)); }
    double mu() const { return youngs / (2 * (1 + poisson)); }
    /// σ_f(ε̇) = SIGF (1 + (ε̇/C)^(1/P)) [Pa].
    double failureStress(double strain_rate) const {
      if (cs_c <= 0.0) return failure_stress;
      return failure_stress * (1.0 + std::pow(std::abs(strain_rate) / cs_c, 1.0 / cs_p));
    }
  };
  struct History {
    Voigt6 stress{};            ///< Cauchy stress carried between steps [Pa]
    double strain_rate = 0.0;   ///< fracture-normal strain rate |n₁·D·n₁| at the last check [1/s]
    double failure_stress = 0.0;///< σ_f at the moment of failure [Pa] (0 until failed)
    bool failed = false;        ///< set once σ₁ ≥ σ_f; the element kernel erodes the element
    /// Fibre strain g after failure [-] (crack closure: σ_xx = E min(g, 0)): the elastic
    /// ε_xx = (σ_xx − ν(σ_yy + σ_zz))/E at failure, then + ∫ε̇_xx dt (crackFibreUpdate).
    double crack_strain = 0.0;
  };

  static std::vector<ParameterSpec> parameters() {
    return {{"RO", "kg/m^3", 1.0, 1e5, "density"},
            {"E", "Pa", 1.0, 1e13, "Young's modulus"},
            {"PR", "-", 0.0, 0.4999, "Poisson's ratio"},
            {"SIGF", "Pa", 1.0, 1e11, "quasi-static tensile failure stress (max principal)"},
            {"C", "1/s", 0.0, 1e12, "Cowper-Symonds rate parameter C (0: no rate effect)"},
            {"P", "-", 1e-3, 100.0, "Cowper-Symonds exponent P"}};
  }

  static void updateStress(const Params& p, History& h, const PointKinematics& k, Voigt6& out) {
    updateStressModuli(p, p.lambda(), 2 * p.mu(), h, k, out);
  }
  /// The same with λ = p.lambda() and 2μ = 2 p.mu() [Pa] computed once by the caller (beam and
  /// shell points iterate on their constrained rate: elements/beam2_bs.h).
  static void updateStressModuli(const Params& p, double lam, double mu2, History& h,
                                 const PointKinematics& k, Voigt6& out) {
    if (h.failed) {
      out = Voigt6{};
      return;
    }
    // 1. Objective elastic update (Jaumann), as LinearElastic.
    jaumannRotate(k.L, k.dt, h.stress);
    const Eigen::Matrix3d D = 0.5 * (k.L + k.L.transpose());
    const double tr = D.trace();
    h.stress[0] += k.dt * (lam * tr + mu2 * D(0, 0));
    h.stress[1] += k.dt * (lam * tr + mu2 * D(1, 1));
    h.stress[2] += k.dt * (lam * tr + mu2 * D(2, 2));
    h.stress[3] += k.dt * mu2 * D(0, 1);
    h.stress[4] += k.dt * mu2 * D(1, 2);
    h.stress[5] += k.dt * mu2 * D(0, 2);
    // 2. Cheap bound first: σ₁ ≤ σ_m + √(2/3)|s| (s the deviator, Frobenius norm) and
    //    σ_f ≥ SIGF, so below SIGF no eigen solve is needed.
    const Voigt6& t = h.stress;
    const double sm = (t[0] + t[1] + t[2]) / 3.0;
    const double s2 = (t[0] - sm) * (t[0] - sm) + (t[1] - sm) * (t[1] - sm) +
                      (t[2] - sm) * (t[2] - sm) + 2 * (t[3] * t[3] + t[4] * t[4] + t[5] * t[5]);
    if (sm + std::sqrt(2.0 / 3.0 * s2) < p.failure_stress) {
      out = h.stress;
      return;
    }
    // 3. Maximum principal stress σ₁ and its direction n₁ (closed-form 3×3 eigen solve).
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
    eig.computeDirect(voigtToMatrix(h.stress));
    const double s1 = eig.eigenvalues()(2);
    const Eigen::Vector3d n1 = eig.eigenvectors().col(2);
    // 4. Rate-dependent criterion σ₁ ≥ SIGF (1 + (ε̇/C)^(1/P)), ε̇ = |n₁·D·n₁|.
    h.strain_rate = std::abs(n1.dot(D * n1));
    const double sf = p.failureStress(h.strain_rate);
    if (s1 >= sf) {
      h.failed = true;
      h.failure_stress = sf;
      h.crack_strain = (t[0] - p.poisson * (t[1] + t[2])) / p.youngs;  // ε_el,xx at failure
      h.stress = Voigt6{};
    }
    out = h.stress;
  }

  /// Crack closure of a failed fibre (header comment; p.crack_closure, h.failed): advances the
  /// fibre strain g by ε̇_xx dt and returns σ_xx = E min(g, 0) [Pa] (tension 0, compression E g).
  static double crackFibreUpdate(const Params& p, History& h, double exx, double dt) {
    h.crack_strain += dt * exx;
    return h.crack_strain < 0.0 ? p.youngs * h.crack_strain : 0.0;
  }

  /// Dilatational wave speed √((λ+2μ)/ρ) [m/s] (unchanged by failure: the element erodes, or
  /// with crack closure the closed crack is as stiff as the intact fibre, E).
  static double waveSpeed(const Params& p, const History&) {
    return std::sqrt((p.lambda() + 2 * p.mu()) / p.density);
  }

  /// Shear modulus G = μ [Pa] (the shear-stiffness hourglass form, mesh.h HourglassForm).
  static double shearModulus(const Params& p, const History&) { return p.mu(); }
};

}  // namespace costa::fe
