// costa/deformable/elements/solid_common.h — what every solid element kernel shares: the
// per-step inputs, the material point update with bulk viscosity, the stable time step.
#pragma once

#include <cmath>
#include <type_traits>

#include "deformable/material_set.h"
#include "deformable/mesh.h"

namespace costa::fe {

/// Whether a material reads PointKinematics::F. Hypoelastic (rate-form) materials only need L,
/// so the kernels skip computing F from the reference geometry for them, and their one-point hex
/// blocks store no reference gradient (mesh.h ElementBlock::refGradient). Only Guccione,
/// simplified rubber and lung read F (their updateStress); a new material reads F unless it says
/// otherwise here.
template <class M>
struct NeedsDeformationGradient : std::true_type {};
template <>
struct NeedsDeformationGradient<LinearElastic> : std::false_type {};
template <>
struct NeedsDeformationGradient<ElasticFailure> : std::false_type {};
template <>
struct NeedsDeformationGradient<PiecewiseLinearPlasticity> : std::false_type {};
template <>
struct NeedsDeformationGradient<Viscoelastic> : std::false_type {};

/// Whether a material's stress is a function of the deformation gradient F (hyperelastic, total
/// Lagrangian: Guccione, simplified rubber, lung), so that the selective-reduced hex gives it the
/// F-bar gradient F̄ = (J̄/J)^(1/3) F of its point (hex8_sri.h): with the point's own F the
/// mean-dilatation element is not a potential for a nonlinear volumetric law (the element
/// returned more work than was put in: cases/sled/README.md, myocardium bullet). The one-point
/// hex gives them its analogue F = (J_V/det F̄)^(1/3) F̄ and the force that is the gradient of
/// V₀ W(F) (hex8_1pt.h; the plain uniform F̄ through ∂V/∂x returned work in hourglass loops:
/// the lung's negative internal energy in the wsu sled). Rate-form (hypoelastic) materials read
/// only L and keep the plain B-bar / σ b kernels.
template <class M>
struct UsesFBar : std::false_type {};
template <>
struct UsesFBar<Guccione> : std::true_type {};
template <>
struct UsesFBar<SimplifiedRubber> : std::true_type {};
template <>
struct UsesFBar<Lung> : std::true_type {};

/// Whether a material's waveSpeed depends on its parameters only (not on the history), so a
/// kernel may compute it once per block or batch.
template <class M>
struct HasConstantWaveSpeed : std::false_type {};
template <>
struct HasConstantWaveSpeed<LinearElastic> : std::true_type {};

/// Read-only inputs of one internal-force pass.
struct SolidStepInputs {
  const double* X;   ///< reference coordinates [m]
  const double* x;   ///< xⁿ [m]
  const double* v;   ///< v^{n−½} [m/s]
  double dt;         ///< dt^{n−½} [s]: the stress increment spans t^{n−1} → tⁿ
  double q1, q2;     ///< bulk viscosity, linear and quadratic [-]
  double hourglassCoefficient;
  bool faceAreaLength;  ///< hexes: l = V/A_max (LS-DYNA) instead of the FB bound (solver.h)
};

/// What one integration point's update returns besides the stress.
struct PointResult {
  double internalWork = 0;  ///< ½(σ^{n−1}+σⁿ):D V dt [J]
  double dampingWork = 0;   ///< −q tr(D) V dt [J]
  double bulkPressure = 0;  ///< q [Pa], subtracted from the normal stresses for the forces
  double waveSpeed = 0;     ///< c [m/s]
  bool materialFailed = false;  ///< the material's History::failed is set (erode the element)
};

/// Stress update at one point with the LS-DYNA bulk viscosity
///   q = ρ l (Q2 l ε̇ₖₖ² − Q1 c ε̇ₖₖ)  for ε̇ₖₖ = tr D < 0, else 0   [Pa]
/// (LS-DYNA Theory Manual, *CONTROL_BULK_VISCOSITY), ρ = ρ₀/J.
/// `constantWaveSpeed`: M::waveSpeed(p, h) computed once by the caller (HasConstantWaveSpeed),
/// else 0 (computed here).
template <class M>
inline PointResult updatePoint(const typename M::Params& p, typename M::History& h,
                               const PointKinematics& k, double volumeMid, double length,
                               const SolidStepInputs& in, Voigt6& stress,
                               double constantWaveSpeed = 0) {
  PointResult r;
  const Voigt6 old = stress;
  M::updateStress(p, h, k, stress);
  const double Dxx = k.L(0, 0), Dyy = k.L(1, 1), Dzz = k.L(2, 2);
  const double Dxy = 0.5 * (k.L(0, 1) + k.L(1, 0)), Dyz = 0.5 * (k.L(1, 2) + k.L(2, 1)),
               Dzx = 0.5 * (k.L(2, 0) + k.L(0, 2));
  const double power = 0.5 * ((old[0] + stress[0]) * Dxx + (old[1] + stress[1]) * Dyy +
                              (old[2] + stress[2]) * Dzz) +
                       (old[3] + stress[3]) * Dxy + (old[4] + stress[4]) * Dyz +
                       (old[5] + stress[5]) * Dzx;
  r.internalWork = power * volumeMid * k.dt;
  r.waveSpeed = constantWaveSpeed > 0 ? constantWaveSpeed : M::waveSpeed(p, h);
  if constexpr (HasFailureFlag<M>::value) r.materialFailed = h.failed;
  const double trD = Dxx + Dyy + Dzz;
  if (trD < 0) {
    const double rho = p.density / k.J;
    r.bulkPressure = rho * length * (in.q2 * length * trD * trD - in.q1 * r.waveSpeed * trD);
    r.dampingWork = -r.bulkPressure * trD * volumeMid * k.dt;
  }
  return r;
}

/// Stable step of a solid with bulk viscosity (LS-DYNA Theory Manual):
///   Δt = l / (Q + √(Q² + c²)),  Q = Q1 c + Q2 l |ε̇ₖₖ| for ε̇ₖₖ < 0, else 0   [s]
inline double solidStableDt(double length, double c, double trD, double q1, double q2) {
  if (!(trD < 0)) return length / c;  // = l/(0 + √(c²)): √(c²) = c exactly in IEEE arithmetic
  const double Q = q1 * c + q2 * length * (-trD);
  return length / (Q + std::sqrt(Q * Q + c * c));
}

/// Per-element outputs of a kernel.
struct ElementResult {
  double internalWork = 0, hourglassWork = 0, dampingWork = 0;
  double stableDt = 0;
  bool failed = false;  ///< non-positive or NaN volume
  bool materialFailed = false;  ///< a point's material failed: the element erodes after this step
  /// Structural elements (beams, shells): material points whose History::failed is set after
  /// this step (0 for materials that cannot fail, and for solids); summed into
  /// BlockState::failedPoints.
  int failedPoints = 0;
};

}  // namespace costa::fe
