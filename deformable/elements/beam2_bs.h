// costa/deformable/elements/beam2_bs.h — 2-node co-rotational beam with cross-section
// integration (Belytschko–Schwer type; LS-DYNA ELFORM 2 with integrated sections).
//
// Kinematics (Belytschko, Schwer & Klein, IJNME 11 (1977) 65–84; Belytschko, Liu & Moran,
// "Nonlinear Finite Elements", §9.5): a local frame rides with the element — e₁ along the
// chord x₂ − x₁, e₂ the section's y axis (kept per element, rotated each step by the mean nodal
// spin about e₁ and re-orthogonalised), e₃ = e₁ × e₂. Deformation rates in that frame, from the
// nodal velocities v and angular velocities ω (no rigid-body part survives: a rigid motion
// gives all rates = 0 exactly):
//   elongation   l̇ = e₁·(v₂ − v₁)
//   chord spin   ω_c = e₁ × (v₂ − v₁) / l
//   bending      θ̇_zI = (ω_I − ω_c)·e₃,   θ̇_yI = (ω_I − ω_c)·e₂   (I = 1, 2)
//   twist        φ̇ = (ω₂ − ω₁)·e₁
// Euler–Bernoulli (cubic Hermite) bending in the co-rotated frame, ξ = x/l ∈ [0, 1]:
//   κ̇_z(ξ) = [(6ξ − 4) θ̇_z1 + (6ξ − 2) θ̇_z2] / l,   κ̇_y likewise with θ̇_y
// so at a section point (y, z) of a Gauss point ξ_g along the length (2 points, exact for the
// linear curvature):
//   ε̇_xx = l̇/l − y κ̇_z + z κ̇_y,   γ̇_xy = −c z φ̇/l,   γ̇_xz = c y φ̇/l  (c = √(J_t/I_p))
// Every section point carries its own material history; the material sees the rate
// D = [[ε̇_xx, γ̇_xy/2, γ̇_xz/2], [·, d, 0], [·, 0, d]] with the lateral rate d solved (secant
// iterations, exact in one for hypoelastic materials) so that σ_yy + σ_zz = 0 (uniaxial stress,
// as LS-DYNA's integrated beams). The co-rotated frame makes the update objective, so W = 0.
// Nodal forces and moments are the conjugates of the rates (power σ:D integrated over the
// element = f·v + m·ω); with N = Σ w σ_xx, M_z = Σ w y σ_xx, M_y = Σ w z σ_xx,
// T = c Σ w (y τ_xz − z τ_xy) at each Gauss point:
//   Q_l = ½ Σ_g N_g,  Q_zI = −½ Σ_g a_I(ξ_g) M_z,g,  Q_yI = ½ Σ_g a_I(ξ_g) M_y,g,  Q_t = ½ Σ_g T_g
//   (a₁ = 6ξ − 4, a₂ = 6ξ − 2)
//   f₂ = Q_l e₁ − (Q_z1 + Q_z2)/l e₂ + (Q_y1 + Q_y2)/l e₃,  f₁ = −f₂
//   m₁ = Q_z1 e₃ + Q_y1 e₂ − Q_t e₁,   m₂ = Q_z2 e₃ + Q_y2 e₂ + Q_t e₁
// (these balance: Σ m + Σ x × f = 0).
// Failure: an element whose section points have all failed (the material's History::failed,
// e.g. ElasticFailure or PiecewiseLinearPlasticity) erodes: full-through fracture. With
// ElasticFailure's crack closure (Params::crack_closure) a failed point carries compression
// across its closed crack (σ_xx = E min(g, 0), elastic_failure.h) and the element does not
// erode (deformable/solver.cpp; `allFailed` is still reported).
// Material: rate-form (hypoelastic) materials; F is passed as the identity.
//
// Lumped mass (per node): m = ρ A L₀ / 2 translational and an isotropic rotary inertia
// J = 3 ρ I_max L₀ (I_max = max(I_y, I_z)), a scaled rotary inertia as explicit codes use so that
// bending does not control the step of slender beams (it is ≥ the physical ρ I_p L₀/2; its
// effect on the first bending frequency is O(r²/L²)). Isotropic J: no gyroscopic term.
//
// Stable step = 2/ω_max of the free element with those masses (derived from its linear
// stiffness; the axial part is LS-DYNA's Δt = L/c, c = √(E/ρ)):
//   axial    ω² = 4 E / (ρ l L₀)
//   bending  ω² = 48 E I_max / (ρ A l³ L₀) + 6 E I_max / (l J)   (symmetric and antisymmetric
//            modes of the [12 6l; 6l 4l²]-type element; the largest eigenvalue)
//   torsion  ω² = 2 G J_t / (l J)
// E is the material's Young's modulus when its Params have `youngs`, else ρc² (conservative).
#pragma once

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <utility>

#include "deformable/elements/solid_common.h"
#include "deformable/sections.h"

namespace costa::fe {

// --- traits shared by the structural kernels ---------------------------------------------
template <class H, class = void>
struct HasFailedFlag : std::false_type {};
template <class H>
struct HasFailedFlag<H, std::void_t<decltype(std::declval<H&>().failed)>> : std::true_type {};
template <class P, class = void>
struct HasYoungs : std::false_type {};
template <class P>
struct HasYoungs<P, std::void_t<decltype(std::declval<P&>().youngs),
                                decltype(std::declval<P&>().poisson)>> : std::true_type {};

/// Materials whose updateStress is updateStressModuli(p, p.lambda(), 2 p.mu(), ...): the
/// iterating point updates compute the moduli once.
template <class M>
struct HasElasticModuli : std::false_type {};
template <>
struct HasElasticModuli<LinearElastic> : std::true_type {};
template <>
struct HasElasticModuli<ElasticFailure> : std::true_type {};

/// Whether the material point has failed for good (materials without a flag never fail).
template <class M>
inline bool pointFailed(const typename M::History& h) {
  if constexpr (HasFailedFlag<typename M::History>::value)
    return h.failed;
  else
    return false;
}

/// Materials with a crack-closure law for a failed fibre (ElasticFailure::crackFibreUpdate).
template <class M>
struct HasCrackClosure : std::false_type {};
template <>
struct HasCrackClosure<ElasticFailure> : std::true_type {};

/// Whether a failed beam fibre of this material carries compression across its closed crack
/// (then its element does not erode; deformable/solver.cpp). A branch on a Params flag, no
/// virtual call.
template <class M>
inline bool crackClosure(const typename M::Params& p) {
  if constexpr (HasCrackClosure<M>::value)
    return p.crack_closure;
  else
    return false;
}

/// Young's modulus E [Pa] for the structural time step (ρc² when the material has none).
template <class M>
inline double uniaxialModulus(const typename M::Params& p) {
  if constexpr (HasYoungs<typename M::Params>::value) {
    return p.youngs;
  } else {
    const double c = M::waveSpeed(p, typename M::History{});
    return p.density * c * c;
  }
}

/// Shear modulus G [Pa] for the time step: E/(2(1+ν)), or E/2 without ν (conservative).
template <class M>
inline double shearModulus(const typename M::Params& p) {
  if constexpr (HasYoungs<typename M::Params>::value)
    return p.youngs / (2 * (1 + p.poisson));
  else
    return 0.5 * uniaxialModulus<M>(p);
}

/// Solves r(d) = 0 for the one free strain rate d of a constrained stress point (the lateral
/// rate of a beam point, the thickness rate of a shell point), starting from the guess d0:
/// when |r(d0)| > tol and dt > 0, a Newton-like first step with the tangent estimate
/// ∂r/∂d ≈ tangent(), then up to four secant steps, stopping at |r| ≤ tol = tolerance(σ(d0)).
/// `evaluate(d, history, stress)` updates the given copy of the history and returns r(d).
/// On return `h` and `stress` hold the state at the final d, which is returned.
template <class H, class Evaluate, class Tolerance, class Tangent>
inline double solveConstrainedRate(double d0, double dt, H& h, Voigt6& stress,
                                   Evaluate&& evaluate, Tolerance&& tolerance,
                                   Tangent&& tangent) {
  H h0 = h;
  Voigt6 s0;
  double r0 = evaluate(d0, h0, s0);
  const double tol = tolerance(s0);
  if (std::fabs(r0) > tol && dt > 0) {
    double d1 = d0 - r0 / tangent();
    for (int it = 0; it < 4; ++it) {
      H h1 = h;
      Voigt6 s1;
      const double r1 = evaluate(d1, h1, s1);
      const double dNext = (r1 != r0) ? d1 - r1 * (d1 - d0) / (r1 - r0) : d1;
      d0 = d1;
      r0 = r1;
      h0 = h1;
      s0 = s1;
      if (std::fabs(r1) <= tol) break;
      d1 = dNext;
    }
  }
  h = h0;
  stress = s0;
  return d0;
}

/// Stress update of one point under a uniaxial-stress constraint. The rate in the local frame
/// is D = [[exx, gxy/2, gxz/2], [gxy/2, d, 0], [gxz/2, 0, d]]; d is found by secant iterations
/// on r(d) = σ_yy + σ_zz = 0 (r is linear in d for hypoelastic materials: converged after the
/// third evaluation). Lateral stress zero is also what a plane-stress shell point needs with
/// gxz = 0 there (see shell4_bt.h: `planeStress`). Returns the point's stress power
/// ½(σ_old + σ_new):D [W/m³].
template <class M>
inline double uniaxialPointUpdate(const typename M::Params& p, typename M::History& h,
                                  Voigt6& stress, double exx, double gxy, double gxz, double dt) {
  using H = typename M::History;
  if constexpr (HasCrackClosure<M>::value) {
    // A failed fibre with crack closure (elastic_failure.h): σ_xx = E min(g, 0), no shear, no
    // lateral stress (the constraint holds for any lateral rate: not iterated).
    if (p.crack_closure && h.failed) {
      const double s0 = stress[0];
      stress = Voigt6{};
      stress[0] = M::crackFibreUpdate(p, h, exx, dt);
      return 0.5 * (s0 + stress[0]) * exx;
    }
  }
  PointKinematics k;
  k.F.setIdentity();
  k.J = 1.0;
  k.dt = dt;
  // λ and 2μ once per point, not per evaluation (the same values: HasElasticModuli).
  double lam = 0, mu2 = 0;
  if constexpr (HasElasticModuli<M>::value) {
    lam = p.lambda();
    mu2 = 2 * p.mu();
  }
  auto evaluate = [&](double d, H& hh, Voigt6& out) {
    k.L << exx, 0.5 * gxy, 0.5 * gxz, 0.5 * gxy, d, 0.0, 0.5 * gxz, 0.0, d;
    if constexpr (HasElasticModuli<M>::value)
      M::updateStressModuli(p, lam, mu2, hh, k, out);
    else
      M::updateStress(p, hh, k, out);
    return out[1] + out[2];
  };
  const Voigt6 old = stress;
  // ν = 0.3 guess; tangent estimate ∂r/∂d ≈ 1.5 ρc² dt.
  const double d = solveConstrainedRate(
      -0.3 * exx, dt, h, stress, evaluate,
      [](const Voigt6& s) {
        return 1e-10 * (std::fabs(s[0]) + std::fabs(s[3]) + std::fabs(s[5])) + 1e-300;
      },
      [&] {
        const double c = M::waveSpeed(p, h);
        return 1.5 * p.density * c * c * dt;
      });
  return 0.5 * ((old[0] + stress[0]) * exx + (old[1] + stress[1]) * d +
                (old[2] + stress[2]) * d + (old[3] + stress[3]) * gxy +
                (old[5] + stress[5]) * gxz);
}

namespace beam2 {

/// Lumped nodal mass [kg] and isotropic rotary inertia [kg m²] per node of one element.
inline void lumpedMass(const BeamSection& sec, double rho, double L0, double& mass,
                       double& rotary) {
  mass = 0.5 * rho * sec.area * L0;
  rotary = 3.0 * rho * std::max(sec.Iy, sec.Iz) * L0;
}

/// Stable step [s] of the free element (formulas in the header comment).
inline double stableDt(double E, double G, double rho, const BeamSection& sec, double l,
                       double L0) {
  double m, J;
  lumpedMass(sec, rho, L0, m, J);
  const double I = std::max(sec.Iy, sec.Iz);
  const double wAxial = 4 * E / (rho * l * L0);
  const double wBend = 48 * E * I / (rho * sec.area * l * l * l * L0) + 6 * E * I / (l * J);
  const double wTorsion = 2 * G * sec.torsion / (l * J);
  return 2.0 / std::sqrt(std::max({wAxial, wBend, wTorsion}));
}

/// Gauss points along the element, ξ ∈ [0, 1] (2 points, weights ½).
constexpr double kXi[2] = {0.21132486540518713, 0.78867513459481287};

inline void cross(const double* a, const double* b, double* out) {
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}
inline double dot(const double* a, const double* b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/// Makes u ⊥ e (unit) and unit; returns false when u ∥ e.
inline bool orthonormalise(double* u, const double* e) {
  const double ue = dot(u, e);
  for (int i = 0; i < 3; ++i) u[i] -= ue * e[i];
  const double n = std::sqrt(dot(u, u));
  if (!(n > 1e-12)) return false;
  for (int i = 0; i < 3; ++i) u[i] /= n;
  return true;
}

/// Internal force and moments of one element: adds f to `f` and m to `mom` (3 per node),
/// updates the 2 × (section points) stresses and histories (Gauss point g, section point k at
/// index g·n + k) and the element's section axis `frame` (3: current e₂). `allFailed` is set
/// when every section point has failed (the element erodes).
template <class M>
inline ElementResult force(const typename M::Params& p, typename M::History* h, Voigt6* stress,
                           double* frame, const int* nodes, double L0, const BeamSection& sec,
                           const SolidStepInputs& in, const double* w, double* f, double* mom,
                           bool& allFailed) {
  ElementResult res;
  allFailed = false;
  const int a = 3 * nodes[0], b = 3 * nodes[1];
  double d[3], dm[3], dv[3], w1[3], w2[3];
  for (int i = 0; i < 3; ++i) {
    dv[i] = in.v[b + i] - in.v[a + i];
    d[i] = in.x[b + i] - in.x[a + i];
    dm[i] = d[i] - 0.5 * in.dt * dv[i];  // chord at t^{n−½}
    w1[i] = w[a + i];
    w2[i] = w[b + i];
  }
  const double l = std::sqrt(dot(d, d)), lm = std::sqrt(dot(dm, dm));
  if (!(l > 0) || !(lm > 0)) {
    res.failed = true;
    return res;
  }
  double e1[3], e1m[3];
  for (int i = 0; i < 3; ++i) {
    e1[i] = d[i] / l;
    e1m[i] = dm[i] / lm;
  }
  // Section axis e₂: rotate by the mean spin over the step, then re-orthogonalise to e₁ⁿ.
  double e2[3], wbar[3], spin[3];
  for (int i = 0; i < 3; ++i) wbar[i] = 0.5 * (w1[i] + w2[i]);
  cross(wbar, frame, spin);
  for (int i = 0; i < 3; ++i) e2[i] = frame[i] + in.dt * spin[i];
  if (!orthonormalise(e2, e1)) {
    res.failed = true;
    return res;
  }
  for (int i = 0; i < 3; ++i) frame[i] = e2[i];
  double e3[3], e2m[3] = {e2[0], e2[1], e2[2]}, e3m[3];
  cross(e1, e2, e3);
  orthonormalise(e2m, e1m);
  cross(e1m, e2m, e3m);

  // Deformation rates in the mid-step co-rotated frame.
  double wc[3];
  cross(e1m, dv, wc);
  for (int i = 0; i < 3; ++i) wc[i] /= lm;
  double r1[3], r2[3];
  for (int i = 0; i < 3; ++i) {
    r1[i] = w1[i] - wc[i];
    r2[i] = w2[i] - wc[i];
  }
  const double e0 = dot(e1m, dv) / lm;
  const double tz1 = dot(r1, e3m), tz2 = dot(r2, e3m), ty1 = dot(r1, e2m), ty2 = dot(r2, e2m);
  const double phi = (dot(w2, e1m) - dot(w1, e1m)) / lm;
  const double ct = sec.torsionScale();

  // Section points: stress update, power, resultants.
  const int np = sec.size();
  double Q[6] = {0, 0, 0, 0, 0, 0};  // Q_l, Q_z1, Q_z2, Q_y1, Q_y2, Q_t
  double work = 0;
  int failedPoints = 0;
  for (int g = 0; g < 2; ++g) {
    const double a1 = 6 * kXi[g] - 4, a2 = 6 * kXi[g] - 2;
    const double kz = (a1 * tz1 + a2 * tz2) / lm, ky = (a1 * ty1 + a2 * ty2) / lm;
    double N = 0, Mz = 0, My = 0, T = 0;
    for (int k = 0; k < np; ++k) {
      const SectionPoint& sp = sec.points[k];
      const int ip = g * np + k;
      const double exx = e0 - sp.y * kz + sp.z * ky;
      const double gxy = -ct * sp.z * phi, gxz = ct * sp.y * phi;
      const double power = uniaxialPointUpdate<M>(p, h[ip], stress[ip], exx, gxy, gxz, in.dt);
      work += power * sp.w * 0.5 * lm * in.dt;
      const Voigt6& s = stress[ip];
      N += sp.w * s[0];
      Mz += sp.w * sp.y * s[0];
      My += sp.w * sp.z * s[0];
      T += ct * sp.w * (sp.y * s[5] - sp.z * s[3]);
      if (pointFailed<M>(h[ip])) ++failedPoints;
    }
    Q[0] += 0.5 * N;
    Q[1] -= 0.5 * a1 * Mz;
    Q[2] -= 0.5 * a2 * Mz;
    Q[3] += 0.5 * a1 * My;
    Q[4] += 0.5 * a2 * My;
    Q[5] += 0.5 * T;
  }
  res.internalWork = work;

  // Nodal forces and moments (frame at tⁿ).
  for (int i = 0; i < 3; ++i) {
    const double f2 = Q[0] * e1[i] - (Q[1] + Q[2]) / l * e2[i] + (Q[3] + Q[4]) / l * e3[i];
    f[a + i] -= f2;
    f[b + i] += f2;
    mom[a + i] += Q[1] * e3[i] + Q[3] * e2[i] - Q[5] * e1[i];
    mom[b + i] += Q[2] * e3[i] + Q[4] * e2[i] + Q[5] * e1[i];
  }
  res.stableDt = stableDt(uniaxialModulus<M>(p), shearModulus<M>(p), p.density, sec, l, L0);
  allFailed = failedPoints == 2 * np;
  return res;
}

}  // namespace beam2
}  // namespace costa::fe
