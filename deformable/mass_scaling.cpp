// costa/deformable/mass_scaling.cpp — see mass_scaling.h.
#include "deformable/mass_scaling.h"

#include <type_traits>
#include <variant>

#include "deformable/elements/beam2_bs.h"
#include "deformable/elements/discrete.h"
#include "deformable/elements/fluid_cavity.h"
#include "deformable/elements/hex8_1pt.h"
#include "deformable/elements/shell4_bt.h"
#include "deformable/elements/tet4.h"
#include "src/core/error.h"

namespace costa::fe {

namespace {

/// Stable step [s] of element e at the reference geometry with its own mass (no bulk
/// viscosity, no dtScale); 0 for element types that are not scaled (discrete elements).
double referenceStep(const Mesh& mesh, const ElementBlock& blk, int e, bool hexFaceAreaLength) {
  const int* nodes = &blk.conn[e * blk.nodesPerElement];
  const SolidMaterial& mat = mesh.materials[mesh.parts[blk.part].material];
  switch (blk.type) {
    case ElementType::kHex8OnePoint:
    case ElementType::kHex8Selective:
      return hex8::characteristicLength(mesh.X.data(), nodes, hexFaceAreaLength) /
             initialWaveSpeed(mat);
    case ElementType::kTet4:
      return tet4::characteristicLength(mesh.X.data(), nodes) / initialWaveSpeed(mat);
    case ElementType::kBeam2: {
      const BeamSection& sec = mesh.beamSections[mesh.parts[blk.part].section];
      const double L0 = blk.refVolume[e];
      return std::visit(
          [&](const auto& card) {
            using M = typename std::decay_t<decltype(card)>::Material;
            return beam2::stableDt(uniaxialModulus<M>(card.params), shearModulus<M>(card.params),
                                   card.params.density, sec, L0, L0);
          },
          mat);
    }
    case ElementType::kShell4: {
      double x[4][3];
      for (int I = 0; I < 4; ++I)
        for (int i = 0; i < 3; ++i) x[I][i] = mesh.X[3 * nodes[I] + i];
      return std::visit(
          [&](const auto& card) {
            using M = typename std::decay_t<decltype(card)>::Material;
            return shell4::stableDt<M>(card.params, x, blk.refVolume[e]);
          },
          mat);
    }
    case ElementType::kDiscrete:
      return 0.0;
  }
  return 0.0;
}

}  // namespace

MassScalingReport scaleMassToTimeStep(Mesh& mesh, double dtTarget, double safety,
                                      bool hexFaceAreaLength) {
  if (!(dtTarget > 0)) throw InputError("mass scaling: the target time step must be positive");
  if (!(safety > 0 && safety <= 1)) throw InputError("mass scaling: safety must be in (0, 1]");
  MassScalingReport r;
  r.dtTarget = dtTarget;
  r.originalMass = mesh.totalMass();
  r.addedMassPerPart.assign(mesh.parts.size(), 0.0);
  r.addedRotaryInertiaPerPart.assign(mesh.parts.size(), 0.0);
  for (ElementBlock& blk : mesh.blocks) {
    if (blk.type == ElementType::kDiscrete) continue;  // below: they read the nodal masses
    const SolidMaterial& mat = mesh.materials[mesh.parts[blk.part].material];
    const double rho = densityOf(mat);
    const bool structural = blk.type == ElementType::kBeam2 || blk.type == ElementType::kShell4;
    for (int e = 0; e < blk.size(); ++e) {
      const int* nodes = &blk.conn[e * blk.nodesPerElement];
      const double dtSafe = safety * referenceStep(mesh, blk, e, hexFaceAreaLength);
      if (!(dtSafe > 0) || dtSafe >= dtTarget) continue;
      const double ratio = dtTarget / dtSafe;
      if (blk.dtScale.empty()) blk.dtScale.assign(blk.size(), 1.0);
      blk.dtScale[e] = ratio;  // Δt ∝ √m: the scaled element's step becomes the target
      // The element's own lumped mass m_e (and rotary inertia J per node) grows by ratio².
      double own = rho * blk.refVolume[e];  // solids: ρ₀V₀
      double rotaryPerNode = 0;
      if (blk.type == ElementType::kBeam2) {
        double m, J;
        beam2::lumpedMass(mesh.beamSections[mesh.parts[blk.part].section], rho, blk.refVolume[e],
                          m, J);
        own = 2 * m;
        rotaryPerNode = J;
      } else if (blk.type == ElementType::kShell4) {
        double m, J;
        shell4::lumpedMass(mesh.shellSections[mesh.parts[blk.part].section], rho,
                           blk.refVolume[e], m, J);
        own = 4 * m;
        rotaryPerNode = J;
      }
      const double grow = ratio * ratio - 1.0;
      const double added = own * grow;
      for (int k = 0; k < blk.nodesPerElement; ++k) {
        mesh.mass[nodes[k]] += added / blk.nodesPerElement;
        if (structural) {
          mesh.rotaryInertia[nodes[k]] += rotaryPerNode * grow;
          r.addedRotaryInertiaPerPart[blk.part] += rotaryPerNode * grow;
        }
      }
      r.addedMassPerPart[blk.part] += added;
      r.addedMassTotal += added;
      ++r.scaledElements;
    }
  }
  // Discrete elements last: their step reads the assembled nodal masses, which the solids,
  // beams and shells above have scaled already (and an earlier discrete element may have).
  for (ElementBlock& blk : mesh.blocks) {
    if (blk.type != ElementType::kDiscrete) continue;
    const DiscreteProperty& d = mesh.discretes[mesh.parts[blk.part].section];
    const double curveSlope = d.curve.empty() ? 0.0 : discrete::maxSlope(d.curve);
    const double T = dtTarget / safety;  // the element step the target needs [s]
    for (int e = 0; e < blk.size(); ++e) {
      const int* nodes = &blk.conn[2 * e];
      double l2 = 0;
      for (int i = 0; i < 3; ++i) {
        const double dx = mesh.X[3 * nodes[1] + i] - mesh.X[3 * nodes[0] + i];
        l2 += dx * dx;
      }
      double k, c;
      discrete::stepStiffness(d, std::sqrt(l2), blk.refVolume[e], curveSlope, k, c);
      double& m1 = mesh.mass[nodes[0]];
      double& m2 = mesh.mass[nodes[1]];
      if (!(k > 0 || c > 0) || discrete::stableDt(k, c, m1, m2) >= T) continue;
      const double mu = discrete::reducedMassForStep(k, c, T);  // μ* [kg]
      // Least added mass m₁' + m₂' − m₁ − m₂ with 1/m₁' + 1/m₂' = 1/μ*, m' ≥ m: only the
      // lighter node when the heavier has at least 2μ* (m_l' = μ* m_h / (m_h − μ*)), else
      // both nodes at 2μ*. A node without mass (constrained) drops out of 1/μ (stableDt):
      // the other node then takes μ*.
      double& light = m1 <= m2 ? m1 : m2;
      double& heavy = m1 <= m2 ? m2 : m1;
      double added = 0;
      if (!(light > 0)) {
        added = mu - heavy;
        heavy = mu;
      } else if (heavy >= 2 * mu) {
        const double target = mu * heavy / (heavy - mu);
        added = target - light;
        light = target;
      } else {
        added = (2 * mu - light) + (2 * mu - heavy);
        light = heavy = 2 * mu;
      }
      r.addedMassPerPart[blk.part] += added;
      r.addedMassTotal += added;
      ++r.scaledElements;
    }
  }
  // Fluid cavities last (their bound reads the assembled nodal masses): ω² = (K/V₀) Σ g²/m over
  // all dofs at the reference geometry (elements/fluid_cavity.h); ω² ∝ 1/m, so scaling every
  // surface node's mass by ratio² lengthens the bound by ratio (uniform, not the least mass).
  std::vector<double> g;
  for (const FluidCavity& c : mesh.fluidCavities) {
    g.assign(3 * c.nodes.size(), 0.0);
    const double V = cavity::volume(c, mesh.X.data(), g.data());
    const double w2 = cavity::omegaSquared(c, V, g.data(), mesh.mass.data(), nullptr);
    if (!(w2 > 0)) continue;
    const double z = c.dampingRatio;
    const double dtSafe = safety * 2.0 / std::sqrt(w2) * (std::sqrt(1 + z * z) - z);
    if (dtSafe >= dtTarget) continue;
    const double grow = (dtTarget / dtSafe) * (dtTarget / dtSafe) * (1 + 1e-12) - 1.0;
    double added = 0;
    for (int n : c.nodes) {
      added += mesh.mass[n] * grow;
      mesh.mass[n] *= 1.0 + grow;
    }
    if (c.part >= 0) r.addedMassPerPart[c.part] += added;
    r.addedMassTotal += added;
    ++r.scaledCavities;
  }
  return r;
}

}  // namespace costa::fe
