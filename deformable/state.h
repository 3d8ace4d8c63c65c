// costa/deformable/state.h — everything that changes during a run, plus the step's workspace.
//
// Staggered central difference: at the start of step n the State holds t = tⁿ, positions xⁿ,
// velocities v^{n−½}, the previous step dt^{n−½}, and the stresses σ^{n−1}. Which stage writes
// each field is noted beside it (solver.h names the stages).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "deformable/material_set.h"

namespace costa::fe {

/// Energies [J] at time tⁿ. Balance: kinetic + internal + hourglass + damping + eroded
/// = initial + external work (reactions of prescribed nodes included), to O(dt²).
struct Energies {
  double kinetic = 0;       ///< ½ Σ m |v̄ⁿ|², v̄ⁿ = ½(v^{n−½} + v^{n+½})        (updateVelocities)
  double internal = 0;      ///< Σ ∫ σ:D dV dt, live elements, + the fluid cavities'
                            ///< stored energy E(V) (elements/fluid_cavity.h) (internalForces)
  double hourglass = 0;     ///< work of hourglass forces, live elements          (internalForces)
  double damping = 0;       ///< work of bulk viscosity                          (internalForces)
  double eroded = 0;        ///< internal + hourglass energy of eroded elements  (erosion)
  double externalWork = 0;  ///< Σ F_ext·Δx, loads, gravity and BC reactions     (updateVelocities)
  double initial = 0;       ///< kinetic energy at t = 0
  /// total − (initial + external work) [J]
  double balanceError() const {
    return kinetic + internal + hourglass + damping + eroded - initial - externalWork;
  }
  /// |balance error| / max(initial + |external work|, kinetic + internal + hourglass, tiny)
  double errorFraction() const;
};

/// Per block: material history and stress per integration point, hourglass forces, erosion.
struct BlockState {
  MaterialHistories history;          ///< one entry per integration point     (internalForces)
  std::vector<Voigt6> stress;         ///< Cauchy stress σⁿ per point [Pa]       (internalForces)
  std::vector<double> hourglass;      ///< FB generalised hourglass forces Q_iα [N], 12 per
                                      ///< element (stiffness form only)        (internalForces)
  std::vector<double> internalEnergy; ///< per element [J]                      (internalForces)
  std::vector<double> hourglassEnergy;///< per element [J]                      (internalForces)
  std::vector<double> dampingEnergy;  ///< per element [J]                      (internalForces)
  std::vector<double> frame;          ///< beams: section y axis e₂ⁿ, 3 per element (internalForces)
  std::vector<double> axialForce;     ///< discrete: force along the element [N], tension +
                                      ///<                                      (internalForces)
  std::vector<std::uint8_t> status;   ///< 0 live, 1 eroded, 2 inverted this step, 3 material
                                      ///< failed this step (internalForces → erosion)
  /// Beam and shell blocks: material points with History::failed set among the elements live
  /// in the last internalForces (those that erode after it included); 0 for solids and for
  /// materials that cannot fail. A sensor's "has any point failed" without a scan of the
  /// histories (cases/harness FractureMonitor::onsetReached).      (internalForces)
  int failedPoints = 0;
};

/// The element (or fluid cavity) that sets the time step.
struct ControllingElement {
  int block = -1;
  int element = -1;  ///< index in the block of the element with the smallest stable step
  double dt = 0;     ///< the controlling stable step (before the safety factor) [s]: the
                     ///< element's, or the cavity's when `cavity` >= 0
  /// >= 0: the Mesh::fluidCavities index whose bound 2/ω is below every element's step (then
  /// block/element still name the smallest-step element, elementDt its step); -1 otherwise.
  int cavity = -1;
  double elementDt = 0;  ///< the smallest element stable step [s] (= dt when cavity < 0)
};

/// Per fluid cavity (elements/fluid_cavity.h), at tⁿ                          (internalForces)
struct CavityState {
  double volume = 0;    ///< V [m³]
  double pressure = 0;  ///< p(V) [Pa] (elastic; without the viscous q)
  double viscousPressure = 0;  ///< q [Pa] (FluidCavity::dampingRatio > 0; applied with p)
  double energy = 0;    ///< stored energy E(V) [J] (in Energies::internal)
  double dt = 0;        ///< its stable step bound 2/ω [s]
};

/// Partial sums of one fixed chunk of elements or nodes; summed in chunk order, so totals do
/// not depend on how chunks were shared among threads.
struct ChunkSum {
  double internal = 0, hourglass = 0, damping = 0;  ///< element work this step [J]
  double dtMin = 0;                                 ///< smallest element stable step [s]
  int argMin = -1;                                  ///< its element index in the block
  int failed = 0;                                   ///< elements that failed this step
  int failedPoints = 0;  ///< failed material points of the chunk's structural elements (BlockState::failedPoints)
  double kinetic = 0, work = 0;                     ///< node sums [J]
  int nonFinite = 0;                                ///< nodes with a non-finite velocity
};

struct State {
  double time = 0;        ///< tⁿ [s]
  double dtPrevious = 0;  ///< dt^{n−½} [s] (0 before the first step)
  double dt = 0;          ///< dt^{n+½} used by the last step [s]               (stableTimeStep)
  long steps = 0;
  std::vector<double> x;  ///< positions xⁿ [m], 3 per node                     (updatePositions)
  std::vector<double> v;  ///< velocities v^{n−½} (v^{n+½} after the step) [m/s] (updateVelocities)
  std::vector<double> a;  ///< accelerations aⁿ [m/s²]                          (accelerations)
  /// Angular velocities ω^{n−½} [rad/s], 3 per node, of nodes with rotary inertia (beams,
  /// shells); empty when the mesh has none                                    (updateRotations)
  std::vector<double> w;
  std::vector<BlockState> blocks;
  std::vector<CavityState> cavities;  ///< one per Mesh::fluidCavities       (internalForces)
  Energies energy;
  ControllingElement controlling;
  int erodedCount = 0;
  /// Per Mesh part: elements eroded because they inverted (SolverOptions::erodeInvertedParts or
  /// erodeFailedElements); sized by initialState                               (internalForces)
  std::vector<int> erodedInvertedPerPart;
  /// Energy per part [J] (kinetic of the part's nodes + internal + hourglass of its live
  /// elements) at the last two checkpoints (every kEnergyCheckpointSteps steps of
  /// ExplicitSolver::step; both at t = 0 after initialState), and their times [s]: the energy
  /// blow-up diagnosis names the part whose energy grew most since the older one.
  std::vector<double> partEnergyOlder, partEnergyNewer;
  double partEnergyOlderTime = 0, partEnergyNewerTime = 0;

  // --- workspace (overwritten every step; no allocation inside the step) ---
  std::vector<double> fInt;  ///< internal nodal forces [N], 3 per node          (internalForces)
  std::vector<double> mInt;  ///< internal nodal moments [N m], 3 per node (if w) (internalForces)
  std::vector<double> fExt;  ///< external nodal forces [N], 3 per node          (externalForces)
  std::vector<ChunkSum> chunks;  ///< partial sums, sized by initialState
  std::vector<double> cavityGrad;  ///< ∂V/∂x of one cavity, 3 per surface node (internalForces)
};

}  // namespace costa::fe
