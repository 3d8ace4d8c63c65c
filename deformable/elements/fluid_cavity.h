// costa/deformable/elements/fluid_cavity.h — a closed volume of hydrostatic fluid (uniform
// pressure from the volume change; LS-DYNA *AIRBAG_LINEAR_FLUID-like).
//
// # Fluid cavity
//
// A closed surface of quads (the inner surface of the myocardium, say) encloses fluid whose only
// state is its volume: no fluid elements (nothing to invert), one uniform pressure p(V) on the
// surface, the fluid's mass ρ·V₀ lumped on the surface nodes. Units SI: m, m³, Pa, kg, J, s.
//
// Geometry. Each quad (a, b, c, d) is split about its centroid m = (a+b+c+d)/4 into the four
// triangles (a,b,m), (b,c,m), (c,d,m), (d,a,m) (neighbouring quads share an edge, and the
// split keeps it: the triangulated surface is closed wherever the quads are). A triangle face
// (a, b, c, c) is allowed (its zero edge c–c is skipped). Right-hand normals point OUT of the
// fluid. Volume by the divergence theorem over the triangles (p, q, m), origin at a reference
// point y₀ (the current position of the cavity's first node: V does not depend on it for a
// closed surface, and relative coordinates keep the cancellation small):
//   V = Σ_tri ⅙ (p−y₀)·((q−y₀)×(m−y₀))                                      [m³]
// and its EXACT gradient (chain rule through the centroid, ∂m/∂x_k = ¼ I for the quad's nodes):
//   ∂V/∂p += ⅙ q̃×m̃,  ∂V/∂q += ⅙ m̃×p̃,  ∂V/∂x_k += ¼ · ⅙ p̃×q̃ (k = the quad's 4 nodes)  [m²]
// (x̃ = x − y₀). The surface must be closed (every edge shared by exactly two faces, traversed in
// opposite directions) so V is invariant under rigid motions: Σ_a ∂V/∂x_a = 0 and
// Σ_a x_a × ∂V/∂x_a = 0, the pressure forces have no net force nor moment.
//
// Pressure (LS-DYNA *AIRBAG_LINEAR_FLUID's law with constant bulk modulus, no in/outflow):
//   p(V) = p₀ + K ln(V₀/V)                                                   [Pa]
// K = BULK [Pa], V₀ = reference volume [m³] (LS-DYNA V₀ = m/ρ with m = ρ·V₀ the fluid mass, RO =
// ρ), p₀ an optional initial pressure (0 by default; LS-DYNA's added pressure L(t) taken
// constant). Sources: LS-DYNA Keyword User's Manual Vol. I, *AIRBAG_LINEAR_FLUID (cards BULK,
// RO, LCINT/LCOUTT/LCOUTP mass flows, LCFIT added pressure, P_LIMIT; card fields as in
// ansys/pydyna's AirbagLinearFluid keyword class); the same linear-fluid monitored volume in
// Radioss /MONVOL/LFLUID (density, bulk modulus K(t), in/out mass flows, added pressure). The
// logarithmic form is the manual's as we recall it (the equation text itself was not in the
// sources found); for small volume changes it is the linear fluid p = K (V₀ − V)/V₀, and it
// stiffens to p → ∞ as V → 0. Mass flows, P_LIMIT and a time-dependent K are not modelled.
//
// Forces and energy. Stored energy E(V) = ∫_V^{V₀} p dV' [J]:
//   E(V) = p₀ (V₀ − V) + K V₀ (1 − r + r ln r),  r = V/V₀    (E ≈ ½ K V₀ ε² for r = 1 − ε),
// and the nodal forces are its gradient: in the solver's convention (a = (f_ext − f_int)/m)
//   f_int,a = ∂E/∂x_a = −p ∂V/∂x_a          (the fluid pushes the wall outward when p > 0),
// so the force is conservative and the energy balance closes with E in Energies::internal.
//
// Damping (optional, not in LS-DYNA's linear fluid, which has none: the volume mode of a stiff
// fluid in a soft wall otherwise rings undamped; the blood hexes it replaces had bulk
// viscosity). A viscous pressure proportional to the volume rate, scaled so that ζ is the
// damping ratio of the cavity's own (rank-one) mode:
//   q = −(2ζ/ω) (K/V) V̇,   V̇ = Σ_a ∂V/∂x_a · v_a (v^{n−½}, as the elements' bulk viscosity)
// applied with p: f_int,a = −(p + q) ∂V/∂x_a; its work, by the trapezoid rule in V,
// −½(q^{n−1} + qⁿ)(Vⁿ − V^{n−1}), goes to Energies::damping. The step bound becomes (2/ω)(√(1+ζ²) − ζ) (the damped
// oscillator's central-difference limit; Belytschko, Liu & Moran box 6.1).
//
// Stable step. The tangent stiffness of the fluid is (−dp/dV) g gᵀ = (K/V) g gᵀ (g = ∂V/∂x,
// the geometric term p ∂²V/∂x² is dropped: p ≪ K), rank one; against the lumped masses its one
// nonzero eigenvalue is exactly
//   ω² = (K/V) Σ_dof g_i² / m_i          (free dofs; fixed or prescribed dofs excluded)
// and the explicit bound is dt = 2/ω (the solver applies dtSafety). It is independent of the
// mesh size: for a sphere of radius R with the fluid's mass alone on its nodes ω = 3c/R,
// c = √(K/ρ) (dt = 2R/(3c), 13.5 µs for R = 3 cm of K = 2.2 GPa, ρ = 1000). With the wall's
// own stiffness the coupled bound can be shorter than min(element, cavity) (the eigenvalues of
// a sum are bounded by the sum). Measured (test WallAndCavityTogetherAreStableAtTheDefault-
// Safety): a fluid-filled shell box whose wall step is swept across the cavity's bound (wall
// step 1.35, 0.93, 0.60 × the cavity's) runs stably at dtSafety 0.9 (max |v| 4.4–4.6 m/s for a
// 2 m/s squeeze); at 1.0 (a ν = 0.3 wall, not in the tests) it diverged where the cavity
// controls or the two were within ~1.5×.
//
// Mass. The fluid mass ρ·V₀ goes onto the surface nodes in proportion to their area share:
// each split triangle (p, q, m) gives half its area to p and half to q, so
//   m_a = ρ V₀ · A_a / Σ_b A_b,   A_a = ½ Σ_{triangles with edge node a} A_tri    [kg]
// (a flat rectangle: ¼ of its area to each corner). Σ_a m_a = ρ V₀ exactly. This is our choice
// (LS-DYNA's card has a density RO for V₀ = m/ρ; where its mass sits is not in the sources
// found). It is exact for rigid motions of the fluid; for a uniform breathing of a sphere the
// fluid's kinetic energy is (3/5)·½ M u_R² (radial flow u = u_R r/R), so surface lumping
// overstates the breathing mode's inertia by 5/3 (its frequency is √(3/5) ≈ 0.77 of that
// mode with a distributed fluid mass). No fluid inertia beyond this (no sloshing, no waves).
//
// Energy measure near the bound. The cavity is one stiff mode; an impulsive load can put most
// of the energy in it. Central differences conserve a modified energy, and the solver's measure
// ½ m v̄² + E(xⁿ) of a mode with ω dt near 2 swings by O((ω dt/2)²)·its energy (at the first
// step of a velocity impulse, E(x¹) = (ω dt)² · ½ m v₀²): not an instability, but the energy
// balance and its blow-up check see it. Lower SolverOptions::dtSafety (or damp the mode) if the
// check trips on a cavity. Cost (serial): 66 µs per internalForces of a 600-quad cavity alone
// (54 µs volume + gradient) measured on the shared 2-core machine at load average 7, so
// roughly 15–20 µs on an idle core; a heart cavity has a few hundred quads.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace costa::fe {

/// A closed surface of quads enclosing hydrostatic fluid (Mesh::fluidCavities). Built by
/// MeshBuilder::addFluidCavity, which validates the surface and fills the computed fields.
struct FluidCavity {
  std::string name;
  /// 4 node indices (Mesh node indices) per quad, right-hand normal pointing OUT of the fluid;
  /// a triangle repeats its last node (a, b, c, c).
  std::vector<int> faces;
  double bulkModulus_Pa = 2.2e9;   ///< K [Pa] (water/blood ≈ 2.2 GPa)
  double initialPressure_Pa = 0;   ///< p₀ [Pa]: the pressure at V = V₀
  /// ζ [-] of the cavity's volume mode (viscous pressure q above); 0 = undamped (LS-DYNA).
  double dampingRatio = 0;
  int part = -1;                   ///< part credited with the fluid's energy (-1: none)
  // --- computed by MeshBuilder::addFluidCavity ---
  double density_kg_m3 = 0;        ///< ρ [kg/m³]
  double refVolume_m3 = 0;         ///< V₀ [m³] at the reference coordinates
  double fluidMass_kg = 0;         ///< ρ V₀ [kg], lumped onto `nodes` (in Mesh::mass)
  std::vector<int> nodes;          ///< the surface's nodes, once each, ascending
  std::vector<int> localFaces;     ///< `faces` as indices into `nodes`
  std::vector<double> nodeMass_kg; ///< the fluid mass lumped on each of `nodes` [kg]
  int faceCount() const { return static_cast<int>(faces.size() / 4); }
};

namespace cavity {

/// Volume [m³] of the cavity's surface at positions x (3 per Mesh node). If grad is not null it
/// receives ∂V/∂x [m²], 3 per entry of c.nodes (overwritten).
double volume(const FluidCavity& c, const double* x, double* grad);
/// Same from faces given as Mesh node indices (validation, before `nodes` exists).
double volumeOfFaces(const std::vector<int>& faces, const double* x);
/// p(V) = p₀ + K ln(V₀/V) [Pa].
double pressure(const FluidCavity& c, double V);
/// E(V) = p₀ (V₀ − V) + K V₀ (1 − r + r ln r), r = V/V₀ [J]; E(V₀) = 0.
double energy(const FluidCavity& c, double V);
/// ω² = (K/V) Σ g_i²/m_i [1/s²] over the dofs of c.nodes whose `dofKind` entry (3 per Mesh
/// node, ExplicitSolver's: 0 free) is 0 (all dofs when dofKind is null); mass = Mesh::mass.
double omegaSquared(const FluidCavity& c, double V, const double* grad, const double* mass,
                    const std::uint8_t* dofKind);
/// Validates c (MeshBuilder::addFluidCavity): K > 0, ρ > 0, p₀ finite, 0 <= ζ < 10, 4 indices per face, all
/// in [0, nodeCount), each face with >= 3 distinct nodes (only n3 == n4 may repeat), the surface
/// closed and consistently oriented (every edge in exactly two faces, once in each direction),
/// V₀ > 0; else InputError naming the cavity and the face or edge (user node ids from
/// `nodeIds`). Then fills density, V₀, fluid mass, nodes, localFaces, nodeMass_kg.
void prepare(FluidCavity& c, double density_kg_m3, const double* X, const std::vector<int>& nodeIds);

}  // namespace cavity
}  // namespace costa::fe
