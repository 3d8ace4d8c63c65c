// costa/deformable/solver.h — explicit central-difference solver over a Mesh.
//
// One step (staggered central difference with lumped masses; Belytschko, Liu & Moran,
// "Nonlinear Finite Elements", box 6.1), each stage one function of (const model, State&):
//   internalForces   fⁿ_int from xⁿ, v^{n−½}: stress update, hourglass, bulk viscosity,
//                    per-element stable dt, element energies, failures → erosion or stop;
//                    then the fluid cavities (serial): −p ∂V/∂x, E(V), their step bound
//   stableTimeStep   dt^{n+½} = min(safety × min_e Δt_e, dtMax); controlling element kept
//   externalForces   nodal loads and gravity at tⁿ
//   accelerations    aⁿ = (f_ext − f_int) / m
//   boundaryConditions  fixed and prescribed dofs: aⁿ set so that v^{n+½} is the target
//   updateVelocities v^{n+½} = v^{n−½} + ½(dt^{n−½} + dt^{n+½}) aⁿ  (½ dt on the first step);
//                    kinetic energy and external work at tⁿ
//   updateRotations  ω^{n+½} = ω^{n−½} − dt_avg m_int / J at nodes with rotary inertia J (beams,
//                    shells; isotropic J: no gyroscopic term); rotational kinetic energy
//   updatePositions  x^{n+1} = xⁿ + dt^{n+½} v^{n+½}
// Assembly is race-free (coloured elements, deterministic sums in fixed chunks), so results
// are bitwise identical for any thread count.
#pragma once

#include <array>
#include <limits>
#include <string>
#include <vector>

#include "deformable/mesh.h"
#include "deformable/state.h"
#include "src/core/load_curve.h"

namespace costa::fe {

/// A prescribed motion of one dof: velocity [m/s] or displacement [m] = scale · curve(t [s]).
struct PrescribedMotion {
  enum class Kind { kVelocity, kDisplacement };
  int node = 0;  ///< node index
  int dof = 0;   ///< 0 x, 1 y, 2 z
  Kind kind = Kind::kVelocity;
  LoadCurve curve;
  double scale = 1.0;
};

/// A nodal force [N] = scale · curve(t [s]) on one dof.
struct NodalLoad {
  int node = 0;
  int dof = 0;
  LoadCurve curve;
  double scale = 1.0;
};

/// Loads and boundary conditions of a run (immutable, beside the Mesh).
struct LoadCase {
  std::vector<std::array<int, 2>> fixedRotations;  ///< {node index, axis}; −1 all (beams, shells)
  std::vector<std::array<int, 2>> fixed;  ///< {node index, dof}; dof −1 fixes all three
  std::vector<PrescribedMotion> prescribed;
  std::vector<NodalLoad> loads;
  std::array<double, 3> gravity{0, 0, 0};  ///< [m/s²]
  /// Initial velocity {node index, vx, vy, vz} [m/s]; `initialVelocityAll` applies first.
  std::vector<std::pair<int, std::array<double, 3>>> initialVelocity;
  std::array<double, 3> initialVelocityAll{0, 0, 0};
};

/// Steps between the per-part energy checkpoints of ExplicitSolver::step (State).
inline constexpr int kEnergyCheckpointSteps = 100;

struct SolverOptions {
  double dtSafety = 0.9;   ///< global dt = safety × min element stable step (LS-DYNA TSSFAC)
  double dtMax = std::numeric_limits<double>::infinity();  ///< [s]
  /// Elements whose volume goes non-positive (or NaN) are eroded and counted instead of
  /// stopping the run.
  bool erodeFailedElements = false;
  /// Part-restricted erosion: Mesh::parts indices whose elements that invert (volume non-positive or NaN) are
  /// eroded instead of stopping the run; an inverted element of any other part still throws the
  /// SimulationError naming time, part and element. Empty (default): none. Ignored for the parts
  /// when erodeFailedElements (all parts) is set. Erosions are counted per part
  /// (State::erodedInvertedPerPart). An index out of range is an InputError. Precedent: LS-DYNA
  /// terminates on a negative volume "unless ERODE in *CONTROL_TIMESTEP is set to 1 and DTMIN in
  /// *CONTROL_TERMINATION is set to any nonzero value in which case the offending element is
  /// deleted and the calculation continues" (lsdyna.ansys.com/negative-volumes-in-brick-elements-2);
  /// ERODE is global there, restricted to named parts here.
  std::vector<int> erodeInvertedParts;
  /// Energy blow-up: ExplicitSolver::step stops the run when the energy created, i.e. the
  /// balance error E_err = (kinetic + internal + hourglass + damping + eroded) − (initial +
  /// external work) [J], exceeds this fraction of the energy scale
  /// max(|total|, initial + |external work|) (and the total exceeds 1e-9 J). An unstable
  /// mode grows from round-off, so E_err/|total| → 1; a sound run keeps E_err at a few % of
  /// the scale. 0.5 = half of the energy present was never put in (the old rule, total >
  /// 2 × (initial + |work|), for positive work). +inf disables the check.
  double energyBlowupFraction = 0.5;
  int threads = 0;  ///< OpenMP threads; 0 = OpenMP's default
  /// The element stage runs threaded only when the mesh has at least this many elements
  /// (all blocks together; 1024 was the old per-block threshold): below it the fork/join and
  /// the level barriers cost more than the work, and on a shared or oversubscribed machine
  /// (ctest -j2 on 2 cores) spinning threads wait on descheduled ones. Results are bitwise the
  /// same either way (ExecutionPlan).
  int parallelMinElements = 1024;
  /// Hex characteristic length: false (default) the Flanagan–Belytschko eigenvalue bound
  /// l = V/√(2 b:b), stable for all ν; true LS-DYNA's V/A_max (longer steps, but free-surface
  /// dilatation modes of near-incompressible parts can diverge; see hex8_geometry.h).
  bool hexFaceAreaLength = false;
};

/// One unit of internalForces work: a group of consecutive elements of one block
/// (ElementBlock::groupStart; `grouped`), or, for a block without groups, a chunk of one
/// colour's elements (colourElements[first .. last)).
struct ElementTask {
  int block = 0;
  int first = 0, last = 0;
  bool grouped = true;
};

/// The schedule of internalForces, built once from the Mesh: every block's tasks in the serial
/// order (block by block; a block's groups colour by colour), and a level per task, one more
/// than the highest level of the earlier tasks it shares a node with. The tasks of one level
/// share no node, so a level runs in parallel without races, and every node receives its
/// element contributions in the serial order: the forces are bitwise those of one thread, for
/// any thread count, while small blocks (rib parts of 20 beams) that share no node run side by
/// side in one parallel region instead of one fork/join per block.
struct ExecutionPlan {
  std::vector<ElementTask> tasks;  ///< serial order (the order of the partial-sum reduction)
  std::vector<int> levelStart;     ///< tasks of level L: levelTasks[levelStart[L] .. [L+1])
  std::vector<int> levelTasks;     ///< task indices, level by level, ascending inside a level
};
/// Builds the plan of `mesh` (deformable/solver.cpp).
ExecutionPlan buildExecutionPlan(const Mesh& mesh);

class ExplicitSolver {
public:
  ExplicitSolver(const Mesh& mesh, LoadCase loads, SolverOptions options = {});

  /// xⁿ = X, v = initial velocities, history at rest, workspace sized. Throws InputError for
  /// BCs naming nodes that do not exist.
  State initialState() const;
  /// Advances one step. Throws SimulationError (time, part, element, what) on a failed
  /// element (unless eroding), a NaN, or an energy blow-up; the State keeps the last step.
  void step(State& s) const;
  /// Steps until s.time >= endTime; calls `each(s)` after every step when given.
  template <class F>
  void run(State& s, double endTime, F&& each) const {
    while (s.time < endTime) {
      step(s);
      each(s);
    }
  }
  void run(State& s, double endTime) const {
    run(s, endTime, [](const State&) {});
  }

  // Stages (public for tests and the coupling layer).
  void internalForces(State& s) const;
  void stableTimeStep(State& s) const;
  void externalForces(State& s) const;
  void accelerations(State& s) const;
  void boundaryConditions(State& s) const;
  void updateVelocities(State& s) const;
  void updateRotations(State& s) const;
  void updatePositions(State& s) const;

  const Mesh& mesh() const { return mesh_; }
  const SolverOptions& options() const { return options_; }
  const ExecutionPlan& executionPlan() const { return plan_; }

private:
  int threadCount() const;
  double averageDt(const State& s) const { return s.dtPrevious > 0 ? 0.5 * (s.dtPrevious + s.dt) : 0.5 * s.dt; }
  void handleFailures(State& s) const;
  /// One task's elements: forces into s.fInt / s.mInt, partial sums into `cs`.
  void runTask(const ElementTask& t, State& s, ChunkSum& cs) const;
  void checkEnergy(const State& s) const;
  /// Fluid cavities (elements/fluid_cavity.h): pressure forces into s.fInt, E(V) into the
  /// internal energy, their stable-step bound into s.controlling; SimulationError on V <= 0.
  void cavityForces(State& s) const;
  /// "part 'p' element 12 (hex8_1pt)" or "fluid cavity 'c'": what s.controlling names.
  std::string describeControlling(const State& s) const;
  /// Energy per part now (see State::partEnergyOlder).
  void partEnergies(const State& s, std::vector<double>& out) const;

  const Mesh& mesh_;
  LoadCase loads_;
  SolverOptions options_;
  /// Per dof: 0 free, 1 fixed, 2 prescribed (index into prescribed_ in dofMotion_).
  std::vector<std::uint8_t> dofKind_;
  std::vector<int> dofMotion_;
  std::vector<std::uint8_t> rotationFixed_;  ///< per rotational dof: 1 fixed
  std::vector<std::uint8_t> erodeInverted_;  ///< per part: 1 = inverted elements erode (options)
  std::vector<std::vector<int>> partNodes_;  ///< per part: its nodes, once each, ascending
  ExecutionPlan plan_;                        ///< internalForces' tasks and levels
  int elementCount_ = 0;                      ///< elements of all blocks (parallelMinElements)
  std::vector<double> discreteSlope_;         ///< per block: discrete::maxSlope (0 otherwise)
};

}  // namespace costa::fe
