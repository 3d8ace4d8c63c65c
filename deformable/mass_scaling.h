// costa/deformable/mass_scaling.h — selective mass scaling to a target time step.
//
// A model-building step (before any solver or State is made): every element whose stable step
// at the reference geometry, times the safety factor, is below the target gets added mass
//   ΔM_e = ρ₀V₀ [ (dt_target / (safety · Δt_e))² − 1 ]      [kg]
// split equally over its nodes (Δt_e ∝ √(m/k) for an element of fixed stiffness; LS-DYNA
// *CONTROL_TIMESTEP DT2MS < 0). Added mass changes the inertia of the scaled parts: report it,
// and keep it small against the part masses. Beams and shells: the element's own lumped mass
// and nodal rotary inertias grow by ratio² − 1.
//
// Discrete elements (springs, dampers, cables, muscles) have no mass of their own: their step
// is that of the two-mass oscillator with the assembled nodal masses m₁, m₂ (elements/
// discrete.h: Δt = (2/ω)(√(1+ζ²) − ζ), ω² = k/μ, 1/μ = 1/m₁ + 1/m₂; 2√(μ/k) undamped), with k, c
// the tangent stiffness and viscosity at the reference geometry. After the solids, each one
// below the target gets the reduced mass μ* = k T²/4 + c T/2 (T = dt_target/safety) by the
// least added nodal mass: on the lighter node alone, m_l' = μ* m_h/(m_h − μ*), when the
// heavier has m_h ≥ 2μ*, else both nodes at 2μ*. The mass goes to the element's part in the
// report (it sits on nodes shared with other parts). A muscle stiffens as it stretches, so its
// scaled step holds at the reference length (stepStiffness in discrete.h).
//
// Fluid cavities (elements/fluid_cavity.h) after everything: a cavity whose bound
// safety·(2/ω)(√(1+ζ²) − ζ) at the reference geometry (ω² = (K/V₀) Σ g²/m over all dofs, with
// the masses as scaled so far) is below the target gets every surface node's mass multiplied by
// (dt_target / its bound)² (ω² ∝ 1/m): the bound becomes the target. Uniform, not the least
// added mass; it also adds inertia to the wall carrying the cavity.
#pragma once

#include <vector>

#include "deformable/mesh.h"

namespace costa::fe {

struct MassScalingReport {
  double dtTarget = 0;                ///< [s]
  double originalMass = 0;            ///< total before scaling [kg]
  double addedMassTotal = 0;          ///< [kg]
  std::vector<double> addedMassPerPart;  ///< [kg], indexed like Mesh::parts
  /// Beams and shells: rotary inertia added to their nodes [kg m²], indexed like Mesh::parts.
  std::vector<double> addedRotaryInertiaPerPart;
  int scaledElements = 0;
  /// Fluid cavities whose surface nodes were scaled (below; their mass goes to the cavity's part
  /// when it names one, else only to the total).
  int scaledCavities = 0;
};

/// Adds mass to `mesh` (Mesh::mass) so that safety × every element's stable step ≥ dtTarget
/// (at the reference geometry).
/// `hexFaceAreaLength` must match SolverOptions::hexFaceAreaLength. Throws InputError if
/// dtTarget or safety is not positive.
MassScalingReport scaleMassToTimeStep(Mesh& mesh, double dtTarget, double safety = 0.9,
                                      bool hexFaceAreaLength = false);

}  // namespace costa::fe
