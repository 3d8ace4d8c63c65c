// costa/deformable/solver.cpp — the explicit step, stage by stage (see solver.h).
#include "deformable/solver.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "deformable/elements/beam2_bs.h"
#include "deformable/elements/discrete.h"
#include "deformable/elements/fluid_cavity.h"
#include "deformable/elements/hex8_1pt.h"
#include "deformable/elements/hex8_1pt_elastic.h"
#include "deformable/elements/shell4_bt.h"
#include "deformable/elements/hex8_sri.h"
#include "deformable/elements/tet4.h"
#include "src/core/error.h"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace costa::fe {

namespace {

constexpr int kElementChunk = 128;  // elements per deterministic partial sum
constexpr int kNodeChunk = 1024;    // nodes per deterministic partial sum
constexpr double kInf = std::numeric_limits<double>::infinity();
// Below this size a node loop runs on one thread: fork/join would cost more than the work. The
// partition into chunks is the same either way, so results do not change. (Element work runs
// as one parallel region over all blocks: ExecutionPlan.)
constexpr int kParallelDofs = 6000;

int chunkCount(int n, int chunk) { return (n + chunk - 1) / chunk; }

/// Adds element e's result to its chunk's partial sums and the element's energies.
inline void accumulate(const ElementBlock& blk, BlockState& bs, int e, const ElementResult& r,
                       ChunkSum& cs) {
  if (r.failed) {
    bs.status[e] = 2;
    ++cs.failed;
    return;
  }
  cs.failedPoints += r.failedPoints;
  cs.internal += r.internalWork;
  cs.hourglass += r.hourglassWork;
  cs.damping += r.dampingWork;
  bs.internalEnergy[e] += r.internalWork;
  bs.hourglassEnergy[e] += r.hourglassWork;
  bs.dampingEnergy[e] += r.dampingWork;
  if (r.materialFailed) {  // its forces count this step; it erodes before the next
    bs.status[e] = 3;
    ++cs.failed;
  }
  const double dtE = blk.dtScale.empty() ? r.stableDt : r.stableDt * blk.dtScale[e];
  if (dtE < cs.dtMin || (dtE == cs.dtMin && e < cs.argMin)) {
    cs.dtMin = dtE;
    cs.argMin = e;
  }
}

/// Runs `groupKernel(first, last, cs)` on the task's group of consecutive elements (one
/// thread, element order; ExecutionPlan keeps tasks that share a node apart).
template <class GroupKernel>
void forEachGroup(const ElementTask& t, ChunkSum& cs, GroupKernel&& groupKernel) {
  groupKernel(t.first, t.last, cs);
}

/// Runs `kernel(e)` over the task's live elements (a group of consecutive elements, or a chunk
/// of one colour's elements for a block without groups), accumulating into `cs`.
template <class Kernel>
void forEachElement(const ElementBlock& blk, BlockState& bs, const ElementTask& t, ChunkSum& cs,
                    Kernel&& kernel) {
  if (t.grouped) {
    for (int e = t.first; e < t.last; ++e)
      if (bs.status[e] == 0) accumulate(blk, bs, e, kernel(e), cs);
    return;
  }
  for (int idx = t.first; idx < t.last; ++idx) {
    const int e = blk.colourElements[idx];
    if (bs.status[e] == 0) accumulate(blk, bs, e, kernel(e), cs);
  }
}

/// One-point hexes in batches of hex8::kLanes live elements (same order and results as one
/// element at a time). Linear elastic blocks run the lane-parallel elastic kernel
/// (hex8_1pt_elastic.h: material, bulk viscosity and step vectorised too, AVX2 clone where
/// the CPU has it) in batches of hex8::kElasticLanes.
template <class M, HourglassForm HG>
void forEachHexBatch(const ElementBlock& blk, BlockState& bs, const ElementTask& t, ChunkSum& cs0,
                     const typename M::Params& p,
                    std::vector<typename M::History>& hist, const SolidStepInputs& in,
                    double* f) {
  if constexpr (std::is_same_v<M, LinearElastic>) {
    hex8::ElasticBlockConstants k{};
    k.x = in.x;
    k.v = in.v;
    k.dt = in.dt;
    k.density = p.density;
    k.lambda = p.lambda();
    k.mu2 = 2 * p.mu();
    k.waveSpeed = M::waveSpeed(p, typename M::History{});
    k.q1 = in.q1;
    k.q2 = in.q2;
    k.hourglassCoefficient = in.hourglassCoefficient;
    k.shearHourglass = HG == HourglassForm::kShearStiffness;
    k.assumedStrainHourglass = HG == HourglassForm::kAssumedStrain;
    k.faceAreaLength = in.faceAreaLength;
    constexpr int W = hex8::kElasticLanes;
    auto runGroup = [&](const int* elems, int n, ChunkSum& cs) {
      for (int first = 0; first < n; first += W) {
        hex8::ElasticBatch bt;
        bt.count = std::min(W, n - first);
        for (int l = 0; l < W; ++l) {
          const int e = elems[first + std::min(l, bt.count - 1)];
          bt.nodes[l] = &blk.conn[8 * e];
          bt.history[l] = hist[e].stress.data();
          bt.stress[l] = bs.stress[e].data();
          bt.Qhg[l] = HG != HourglassForm::kViscous ? bs.hourglass.data() + 12 * e : nullptr;
          bt.V0[l] = blk.refVolume[e];
        }
        hex8::ElasticLaneResult res;
        if constexpr (HG != HourglassForm::kViscous)
          hex8::elasticStiffnessBatch(k, bt, f, res);
        else
          hex8::elasticViscousBatch(k, bt, f, res);
        for (int l = 0; l < bt.count; ++l) {
          ElementResult r;
          r.failed = res.failed[l];
          r.internalWork = res.internalWork[l];
          r.hourglassWork = res.hourglassWork[l];
          r.dampingWork = res.dampingWork[l];
          r.stableDt = res.stableDt[l];
          accumulate(blk, bs, elems[first + l], r, cs);
        }
      }
    };
    if (t.grouped)
      return forEachGroup(t, cs0, [&](int first, int last, ChunkSum& cs) {
        int elems[kElementGroup];
        int n = 0;
        for (int e = first; e < last; ++e)
          if (bs.status[e] == 0) elems[n++] = e;
        runGroup(elems, n, cs);
      });
    return forEachElement(blk, bs, t, cs0, [&](int e) {
      ElementResult r;
      hex8::ElasticBatch bt;
      bt.count = 1;
      for (int l = 0; l < W; ++l) {
        bt.nodes[l] = &blk.conn[8 * e];
        bt.history[l] = hist[e].stress.data();
        bt.stress[l] = bs.stress[e].data();
        bt.Qhg[l] = HG != HourglassForm::kViscous ? bs.hourglass.data() + 12 * e : nullptr;
        bt.V0[l] = blk.refVolume[e];
      }
      hex8::ElasticLaneResult res;
      if constexpr (HG != HourglassForm::kViscous)
        hex8::elasticStiffnessBatch(k, bt, f, res);
      else
        hex8::elasticViscousBatch(k, bt, f, res);
      r.failed = res.failed[0];
      r.internalWork = res.internalWork[0];
      r.hourglassWork = res.hourglassWork[0];
      r.dampingWork = res.dampingWork[0];
      r.stableDt = res.stableDt[0];
      return r;
    });
  } else {
    // b⁰ of element e (ElementBlock::refGradient, set up once; the solver checked its size).
    auto refGradient = [&](int e) -> const double* {
      if constexpr (NeedsDeformationGradient<M>::value)
        return blk.refGradient.data() + 24 * static_cast<std::size_t>(e);
      else
        return nullptr;
    };
    auto runGroup = [&](const int* elems, int n, ChunkSum& cs) {
      for (int first = 0; first < n; first += hex8::kLanes) {
        const int count = std::min(hex8::kLanes, n - first);
        hex8::HexLane<M> lanes[hex8::kLanes];
        for (int l = 0; l < count; ++l) {
          const int e = elems[first + l];
          lanes[l] = {&hist[e], &bs.stress[e], bs.hourglass.data() + 12 * e, &blk.conn[8 * e],
                      blk.refVolume[e], refGradient(e)};
        }
        ElementResult res[hex8::kLanes];
        hex8::onePointForceBatch<M, HG>(p, lanes, count, in, f, res);
        for (int l = 0; l < count; ++l) accumulate(blk, bs, elems[first + l], res[l], cs);
      }
    };
    if (t.grouped)
      return forEachGroup(t, cs0, [&](int first, int last, ChunkSum& cs) {
        int elems[kElementGroup];
        int n = 0;
        for (int e = first; e < last; ++e)
          if (bs.status[e] == 0) elems[n++] = e;
        runGroup(elems, n, cs);
      });
    return forEachElement(blk, bs, t, cs0, [&](int e) {
      return hex8::onePointForce<M, HG>(p, hist[e], bs.stress[e], &bs.hourglass[12 * e],
                                        &blk.conn[8 * e], blk.refVolume[e], in, f,
                                        refGradient(e));
    });
  }
}

/// Failed points that erode a structural element: ⌈fraction × points⌉ (at least 1); more
/// than `points` when the fraction is 1 (then only the kernel's all-failed flag erodes it).
inline int erosionThreshold(const Part& part, int points) {
  if (part.erosionFraction >= 1.0) return points + 1;
  return std::max(1, static_cast<int>(std::ceil(part.erosionFraction * points - 1e-12)));
}

/// Number of failed points among `n` histories (0 for materials that cannot fail).
template <class M>
inline int failedPoints(const typename M::History* h, int n) {
  if constexpr (!HasFailureFlag<M>::value) {
    (void)h;
    (void)n;
    return 0;
  } else {
    int k = 0;
    for (int i = 0; i < n; ++i) k += h[i].failed ? 1 : 0;
    return k;
  }
}

std::string describeElement(const Mesh& m, int block, int e) {
  const ElementBlock& blk = m.blocks[block];
  return "part '" + m.parts[blk.part].name + "' element " + std::to_string(blk.elementIds[e]) +
         " (" + elementTypeName(blk.type) + ")";
}

std::string timeLabel(double t) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "t = %.6g s", t);
  return buf;
}

}  // namespace

ExecutionPlan buildExecutionPlan(const Mesh& mesh) {
  ExecutionPlan plan;
  for (int b = 0; b < static_cast<int>(mesh.blocks.size()); ++b) {
    const ElementBlock& blk = mesh.blocks[b];
    if (!blk.groupStart.empty()) {
      for (int gi = 0; gi < blk.groupCount(); ++gi) {
        const int g = blk.groupOrder[gi];
        plan.tasks.push_back({b, blk.groupStart[g], blk.groupStart[g + 1], true});
      }
      continue;
    }
    for (int c = 0; c < blk.colourCount(); ++c) {
      const int begin = blk.colourStart[c], end = blk.colourStart[c + 1];
      for (int first = begin; first < end; first += kElementChunk)
        plan.tasks.push_back({b, first, std::min(end, first + kElementChunk), false});
    }
  }
  // Level of a task: 1 + the highest level of the earlier tasks that touch one of its nodes.
  const int ntask = static_cast<int>(plan.tasks.size());
  std::vector<int> nodeLevel(mesh.nodeCount(), -1), level(ntask, 0);
  int nlevel = 0;
  auto forNodes = [&](const ElementTask& t, auto&& fn) {
    const ElementBlock& blk = mesh.blocks[t.block];
    const int npe = blk.nodesPerElement;
    for (int i = t.first; i < t.last; ++i) {
      const int e = t.grouped ? i : blk.colourElements[i];
      for (int k = 0; k < npe; ++k) fn(blk.conn[npe * e + k]);
    }
  };
  for (int k = 0; k < ntask; ++k) {
    int L = 0;
    forNodes(plan.tasks[k], [&](int node) { L = std::max(L, nodeLevel[node] + 1); });
    forNodes(plan.tasks[k], [&](int node) { nodeLevel[node] = L; });
    level[k] = L;
    nlevel = std::max(nlevel, L + 1);
  }
  plan.levelStart.assign(nlevel + 1, 0);
  for (int k = 0; k < ntask; ++k) ++plan.levelStart[level[k] + 1];
  for (int L = 0; L < nlevel; ++L) plan.levelStart[L + 1] += plan.levelStart[L];
  plan.levelTasks.resize(ntask);
  std::vector<int> fill(plan.levelStart.begin(), plan.levelStart.end() - 1);
  for (int k = 0; k < ntask; ++k) plan.levelTasks[fill[level[k]]++] = k;
  return plan;
}

double Energies::errorFraction() const {
  const double scale = std::max({initial + std::fabs(externalWork), kinetic + internal + hourglass,
                                 1e-30});
  return std::fabs(balanceError()) / scale;
}

ExplicitSolver::ExplicitSolver(const Mesh& mesh, LoadCase loads, SolverOptions options)
    : mesh_(mesh), loads_(std::move(loads)), options_(options) {
  const int n = mesh_.nodeCount();
  auto checkNode = [n](int node, const char* what) {
    if (node < 0 || node >= n)
      throw InputError(std::string(what) + ": node index " + std::to_string(node) +
                       " does not exist");
  };
  auto checkDof = [](int dof, const char* what) {
    if (dof < 0 || dof > 2) throw InputError(std::string(what) + ": dof must be 0, 1 or 2");
  };
  dofKind_.assign(3 * n, 0);
  dofMotion_.assign(3 * n, -1);
  for (const auto& f : loads_.fixed) {
    checkNode(f[0], "fixed node");
    if (f[1] < -1 || f[1] > 2) throw InputError("fixed node: dof must be -1, 0, 1 or 2");
    for (int d = 0; d < 3; ++d)
      if (f[1] == -1 || f[1] == d) dofKind_[3 * f[0] + d] = 1;
  }
  erodeInverted_.assign(mesh_.parts.size(), 0);
  for (const int p : options_.erodeInvertedParts) {
    if (p < 0 || p >= static_cast<int>(mesh_.parts.size()))
      throw InputError("solver options: erodeInvertedParts: part index " + std::to_string(p) +
                       " out of range (the mesh has " + std::to_string(mesh_.parts.size()) +
                       " parts)");
    erodeInverted_[p] = 1;
  }
  rotationFixed_.assign(mesh_.rotaryInertia.empty() ? 0 : 3 * n, 0);
  for (const auto& f : loads_.fixedRotations) {
    checkNode(f[0], "fixed rotation");
    if (f[1] < -1 || f[1] > 2) throw InputError("fixed rotation: axis must be -1, 0, 1 or 2");
    if (mesh_.rotaryInertia.empty())
      throw InputError("fixed rotation: the mesh has no beams or shells (no rotations)");
    for (int d = 0; d < 3; ++d)
      if (f[1] == -1 || f[1] == d) rotationFixed_[3 * f[0] + d] = 1;
  }
  for (int i = 0; i < static_cast<int>(loads_.prescribed.size()); ++i) {
    const auto& p = loads_.prescribed[i];
    checkNode(p.node, "prescribed motion");
    checkDof(p.dof, "prescribed motion");
    if (p.curve.empty()) throw InputError("prescribed motion: empty curve");
    dofKind_[3 * p.node + p.dof] = 2;
    dofMotion_[3 * p.node + p.dof] = i;
  }
  for (const auto& l : loads_.loads) {
    checkNode(l.node, "nodal load");
    checkDof(l.dof, "nodal load");
    if (l.curve.empty()) throw InputError("nodal load: empty curve");
  }
  for (const auto& iv : loads_.initialVelocity) checkNode(iv.first, "initial velocity");
  partNodes_.assign(mesh_.parts.size(), {});
  for (const ElementBlock& blk : mesh_.blocks) {
    std::vector<int>& nodes = partNodes_[blk.part];
    nodes.insert(nodes.end(), blk.conn.begin(), blk.conn.end());
    std::sort(nodes.begin(), nodes.end());
    nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  }
  for (const FluidCavity& c : mesh_.fluidCavities) {  // the cavity's part owns its surface nodes too
    if (c.part < 0) continue;
    std::vector<int>& nodes = partNodes_[c.part];
    nodes.insert(nodes.end(), c.nodes.begin(), c.nodes.end());
    std::sort(nodes.begin(), nodes.end());
    nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  }
  plan_ = buildExecutionPlan(mesh_);
  for (const ElementBlock& blk : mesh_.blocks) elementCount_ += blk.size();
  discreteSlope_.assign(mesh_.blocks.size(), 0.0);
  for (std::size_t b = 0; b < mesh_.blocks.size(); ++b) {
    const ElementBlock& blk = mesh_.blocks[b];
    if (blk.type != ElementType::kDiscrete) continue;
    const DiscreteProperty& d = mesh_.discretes[mesh_.parts[blk.part].section];
    discreteSlope_[b] = d.curve.empty() ? 0.0 : discrete::maxSlope(d.curve);
  }
  // The one-point hexes' reference gradients (ElementBlock::refGradient) must be those of
  // mesh.X now, bitwise: the kernel reads them instead of recomputing them every step.
  for (int b = 0; b < static_cast<int>(mesh_.blocks.size()); ++b) {
    if (!needsReferenceGradient(mesh_, b)) continue;
    const ElementBlock& blk = mesh_.blocks[b];
    const std::string part = "part '" + mesh_.parts[blk.part].name + "'";
    if (blk.refGradient.size() != 24 * static_cast<std::size_t>(blk.size()))
      throw InputError(part + ": ElementBlock::refGradient holds " +
                       std::to_string(blk.refGradient.size()) + " values, expected 24 per element (" +
                       std::to_string(blk.size()) + " elements): build the mesh with MeshBuilder::build "
                       "or call fe::refreshReferenceGradients");
    double b0[24];
    for (int e = 0; e < blk.size(); ++e) {
      hex8::referenceGradient(mesh_.X.data(), &blk.conn[8 * e], b0);
      if (!std::equal(b0, b0 + 24, blk.refGradient.begin() + 24 * static_cast<std::ptrdiff_t>(e)))
        throw InputError(part + " element " + std::to_string(blk.elementIds[e]) +
                         ": ElementBlock::refGradient is not the gradient of the reference coordinates "
                         "Mesh::X (X changed after MeshBuilder::build): call fe::refreshReferenceGradients");
    }
  }
  if (!(options_.dtSafety > 0 && options_.dtSafety <= 1))
    throw InputError("solver: dtSafety must be in (0, 1]");
  for (int i = 0; i < n; ++i)
    if (!(mesh_.mass[i] > 0) && std::any_of(dofKind_.begin() + 3 * i, dofKind_.begin() + 3 * i + 3,
                                            [](std::uint8_t k) { return k == 0; }))
      throw InputError("node " + std::to_string(mesh_.nodeIds[i]) +
                       " has no mass (belongs to no element) and is not constrained");
}

std::string ExplicitSolver::describeControlling(const State& s) const {
  if (s.controlling.cavity >= 0)
    return "fluid cavity '" + mesh_.fluidCavities[s.controlling.cavity].name + "'";
  if (s.controlling.element >= 0)
    return describeElement(mesh_, s.controlling.block, s.controlling.element);
  return "no live elements and no dtMax";
}

int ExplicitSolver::threadCount() const {
#ifdef _OPENMP
  return options_.threads > 0 ? options_.threads : omp_get_max_threads();
#else
  return 1;
#endif
}

State ExplicitSolver::initialState() const {
  State s;
  const int n = mesh_.nodeCount();
  s.x = mesh_.X;
  s.v.assign(3 * n, 0.0);
  for (int i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d) s.v[3 * i + d] = loads_.initialVelocityAll[d];
  for (const auto& iv : loads_.initialVelocity)
    for (int d = 0; d < 3; ++d) s.v[3 * iv.first + d] = iv.second[d];
  for (int i = 0; i < 3 * n; ++i)
    if (dofKind_[i] == 1) s.v[i] = 0.0;
  s.a.assign(3 * n, 0.0);
  s.fInt.assign(3 * n, 0.0);
  s.fExt.assign(3 * n, 0.0);
  s.w.assign(mesh_.rotaryInertia.empty() ? 0 : 3 * n, 0.0);
  s.mInt.assign(s.w.size(), 0.0);
  int chunks = chunkCount(n, kNodeChunk);
  for (const auto& blk : mesh_.blocks) {
    BlockState bs;
    const int points = blk.size() * blk.pointsPerElement;
    bs.history = makeHistories(mesh_.materials[mesh_.parts[blk.part].material], points);
    bs.stress.assign(points, Voigt6{});
    bs.hourglass.assign(blk.type == ElementType::kHex8OnePoint ? 12 * blk.size()
                        : blk.type == ElementType::kShell4     ? 5 * blk.size()
                                                               : 0,
                        0.0);
    bs.frame = blk.orientation;
    bs.axialForce.assign(blk.type == ElementType::kDiscrete ? blk.size() : 0, 0.0);
    bs.internalEnergy.assign(blk.size(), 0.0);
    bs.hourglassEnergy.assign(blk.size(), 0.0);
    bs.dampingEnergy.assign(blk.size(), 0.0);
    bs.status.assign(blk.size(), 0);
    s.blocks.push_back(std::move(bs));
  }
  std::size_t gradSize = 0;
  for (const FluidCavity& c : mesh_.fluidCavities) {
    CavityState cs;
    cs.volume = c.refVolume_m3;
    cs.pressure = c.initialPressure_Pa;
    s.cavities.push_back(cs);
    gradSize = std::max(gradSize, 3 * c.nodes.size());
  }
  s.cavityGrad.assign(gradSize, 0.0);
  chunks = std::max(chunks, static_cast<int>(plan_.tasks.size()));
  s.chunks.assign(chunks, ChunkSum{});
  double ke = 0;
  for (int i = 0; i < 3 * n; ++i) ke += 0.5 * mesh_.mass[i / 3] * s.v[i] * s.v[i];
  s.energy.kinetic = s.energy.initial = ke;
  s.erodedInvertedPerPart.assign(mesh_.parts.size(), 0);
  partEnergies(s, s.partEnergyOlder);
  s.partEnergyNewer = s.partEnergyOlder;
  return s;
}

void ExplicitSolver::step(State& s) const {
  internalForces(s);
  stableTimeStep(s);
  externalForces(s);
  accelerations(s);
  boundaryConditions(s);
  updateVelocities(s);
  updateRotations(s);
  updatePositions(s);
  s.time += s.dt;
  s.dtPrevious = s.dt;
  ++s.steps;
  checkEnergy(s);
  if (s.steps % kEnergyCheckpointSteps == 0) {
    std::swap(s.partEnergyOlder, s.partEnergyNewer);
    s.partEnergyOlderTime = s.partEnergyNewerTime;
    partEnergies(s, s.partEnergyNewer);  // no allocation: the vector keeps its size
    s.partEnergyNewerTime = s.time;
  }
}

// --- internal forces -------------------------------------------------------------------------
void ExplicitSolver::runTask(const ElementTask& t, State& s, ChunkSum& cs) const {
  double* f = s.fInt.data();
  double* mom = s.mInt.data();      // nodal moments (beams, shells)
  const double* w = s.w.data();     // angular velocities ω^{n−½}
  const ElementBlock& blk = mesh_.blocks[t.block];
  const Part& part = mesh_.parts[blk.part];
  BlockState& bs = s.blocks[t.block];
  const SolidStepInputs in{mesh_.X.data(), s.x.data(), s.v.data(), s.dtPrevious,
                           part.bulkViscosityLinear, part.bulkViscosityQuadratic,
                           part.hourglassCoefficient, options_.hexFaceAreaLength};
  // Dispatch once per task: material type, element type, hourglass form.
  std::visit(
      [&](const auto& card) {
        using M = typename std::decay_t<decltype(card)>::Material;
        auto& hist = std::get<std::vector<typename M::History>>(bs.history);
        const auto& p = card.params;
        switch (blk.type) {
          case ElementType::kHex8OnePoint:
            if (part.hourglass == HourglassForm::kViscous)
              return forEachHexBatch<M, HourglassForm::kViscous>(blk, bs, t, cs, p, hist, in, f);
            if (part.hourglass == HourglassForm::kShearStiffness)
              return forEachHexBatch<M, HourglassForm::kShearStiffness>(blk, bs, t, cs, p, hist,
                                                                        in, f);
            if (part.hourglass == HourglassForm::kAssumedStrain)
              return forEachHexBatch<M, HourglassForm::kAssumedStrain>(blk, bs, t, cs, p, hist,
                                                                       in, f);
            return forEachHexBatch<M, HourglassForm::kStiffness>(blk, bs, t, cs, p, hist, in, f);
          case ElementType::kHex8Selective:
            return forEachElement(blk, bs, t, cs, [&](int e) {
              return hex8::selectiveForce<M>(p, &hist[8 * e], &bs.stress[8 * e],
                                             &blk.conn[8 * e], blk.refVolume[e], in, f);
            });
          case ElementType::kTet4:
            return forEachElement(blk, bs, t, cs, [&](int e) {
              return tet4::force<M>(p, hist[e], bs.stress[e], &blk.conn[4 * e],
                                    blk.refVolume[e], in, f);
            });
          case ElementType::kBeam2: {
            const BeamSection& sec = mesh_.beamSections[part.section];
            const int np = blk.pointsPerElement;
            const int erodeAt = erosionThreshold(part, np);
            return forEachElement(blk, bs, t, cs, [&](int e) {
              bool allFailed = false;
              ElementResult r = beam2::force<M>(p, &hist[np * e], &bs.stress[np * e],
                                                &bs.frame[3 * e], &blk.conn[2 * e],
                                                blk.refVolume[e], sec, in, w, f, mom, allFailed);
              // The whole section has failed, or the part's fraction of its points; never with
              // crack closure (a cracked fibre still carries compression: elastic_failure.h).
              r.failedPoints = failedPoints<M>(&hist[np * e], np);
              r.materialFailed = !crackClosure<M>(p) &&
                                 (allFailed || (erodeAt <= np && r.failedPoints >= erodeAt));
              return r;
            });
          }
          case ElementType::kShell4: {
            const ShellSection& sec = mesh_.shellSections[part.section];
            const int np = blk.pointsPerElement;
            const int erodeAt = erosionThreshold(part, np);
            return forEachElement(blk, bs, t, cs, [&](int e) {
              bool allFailed = false;
              ElementResult r = shell4::force<M>(
                  p, &hist[np * e], &bs.stress[np * e], &bs.hourglass[5 * e], &blk.conn[4 * e],
                  blk.refVolume[e], sec, part.hourglassCoefficient, in, w, f, mom, allFailed);
              r.failedPoints = failedPoints<M>(&hist[np * e], np);
              r.materialFailed = allFailed || (erodeAt <= np && r.failedPoints >= erodeAt);
              return r;
            });
          }
          case ElementType::kDiscrete: {
            const DiscreteProperty& d = mesh_.discretes[part.section];
            const double slope = discreteSlope_[t.block];
            return forEachElement(blk, bs, t, cs, [&](int e) {
              return discrete::force(d, slope, &blk.conn[2 * e], blk.refVolume[e], in,
                                     mesh_.mass.data(), f, bs.axialForce[e]);
            });
          }
        }
      },
      mesh_.materials[part.material]);
}

void ExplicitSolver::internalForces(State& s) const {
  const int threads = threadCount();
  const int ndof = static_cast<int>(s.fInt.size());
  double* f = s.fInt.data();
#pragma omp parallel for num_threads(threads) schedule(static) if (ndof >= kParallelDofs)
  for (int i = 0; i < ndof; ++i) f[i] = 0.0;
  std::fill(s.mInt.begin(), s.mInt.end(), 0.0);

  // All element tasks of all blocks in one parallel region, level by level (ExecutionPlan:
  // the tasks of a level share no node; a node's contributions arrive in the serial order).
  const ExecutionPlan& plan = plan_;
  const int ntask = static_cast<int>(plan.tasks.size());
  if (static_cast<int>(s.chunks.size()) < ntask)
    throw SimulationError("solver: State::chunks smaller than the element task count (State "
                          "not made by initialState)");
  ChunkSum* chunks = s.chunks.data();
  auto run = [&](int k) {
    ChunkSum cs;
    cs.dtMin = kInf;
    runTask(plan.tasks[k], s, cs);
    chunks[k] = cs;
  };
  const int nlevel = static_cast<int>(plan.levelStart.size()) - 1;
  if (threads > 1 && ntask > 1 && elementCount_ >= options_.parallelMinElements) {
#pragma omp parallel num_threads(threads)
    {
      for (int L = 0; L < nlevel; ++L) {
        const int begin = plan.levelStart[L], end = plan.levelStart[L + 1];
        if (end - begin == 1) {  // one task: no work sharing, only the barrier
#pragma omp single
          run(plan.levelTasks[begin]);
        } else {
#pragma omp for schedule(dynamic, 1)
          for (int i = begin; i < end; ++i) run(plan.levelTasks[i]);
        }
      }
    }
  } else {
    for (int k = 0; k < ntask; ++k) run(k);
  }

  // Deterministic reduction in task order (block by block, chunk order inside a block).
  double dtMin = kInf;
  ControllingElement ctrl;
  int failed = 0;
  for (BlockState& bs : s.blocks) bs.failedPoints = 0;
  for (int k = 0; k < ntask; ++k) {
    const ChunkSum& cs = chunks[k];
    s.blocks[plan.tasks[k].block].failedPoints += cs.failedPoints;
    s.energy.internal += cs.internal;
    s.energy.hourglass += cs.hourglass;
    s.energy.damping += cs.damping;
    failed += cs.failed;
    if (cs.dtMin < dtMin) {
      dtMin = cs.dtMin;
      ctrl = {plan.tasks[k].block, cs.argMin, cs.dtMin};
    }
  }
  ctrl.elementDt = ctrl.dt;
  s.controlling = ctrl;
  if (failed > 0) handleFailures(s);
  if (!mesh_.fluidCavities.empty()) cavityForces(s);
}

void ExplicitSolver::cavityForces(State& s) const {
  // Serial, in cavity order (a cavity has a few hundred faces): bitwise the same for any
  // thread count. f_int,a += −p ∂V/∂x_a (elements/fluid_cavity.h); E(V) into the internal energy.
  double* f = s.fInt.data();
  double* g = s.cavityGrad.data();
  for (std::size_t ci = 0; ci < mesh_.fluidCavities.size(); ++ci) {
    const FluidCavity& c = mesh_.fluidCavities[ci];
    CavityState& cs = s.cavities[ci];
    const double V = cavity::volume(c, s.x.data(), g);
    if (!(V > 0) || !std::isfinite(V)) {
      char buf[256];
      std::snprintf(buf, sizeof buf,
                    ", step %ld: fluid cavity '%s': volume V = %.6g m^3 (V0 = %.6g m^3) is not "
                    "positive or not finite: its surface folded through itself or the run is "
                    "unstable",
                    s.steps, c.name.c_str(), V, c.refVolume_m3);
      throw SimulationError(timeLabel(s.time) + buf);
    }
    const double p = cavity::pressure(c, V), E = cavity::energy(c, V);
    // Stable step of the rank-one fluid stiffness (K/V) g gᵀ against the lumped masses.
    const double w2 = cavity::omegaSquared(c, V, g, mesh_.mass.data(), dofKind_.data());
    const double w = std::sqrt(w2);
    // Viscous pressure q = −(2ζ/ω)(K/V) V̇ with V̇ = g·v^{n−½}.
    double q = 0;
    if (c.dampingRatio > 0 && w > 0) {
      double Vdot = 0;
      for (std::size_t a = 0; a < c.nodes.size(); ++a) {
        const double* va = &s.v[3 * c.nodes[a]];
        Vdot += g[3 * a] * va[0] + g[3 * a + 1] * va[1] + g[3 * a + 2] * va[2];
      }
      q = -2.0 * c.dampingRatio / w * (c.bulkModulus_Pa / V) * Vdot;
    }
    // Its work over [t^{n−1}, tⁿ] by the trapezoid rule in V (second order, like E(V)).
    s.energy.damping += -0.5 * (cs.viscousPressure + q) * (V - cs.volume);
    const double pq = p + q;
    for (std::size_t a = 0; a < c.nodes.size(); ++a) {
      double* fa = &f[3 * c.nodes[a]];
      for (int d = 0; d < 3; ++d) fa[d] -= pq * g[3 * a + d];
    }
    s.energy.internal += E - cs.energy;
    cs.volume = V;
    cs.pressure = p;
    cs.viscousPressure = q;
    cs.energy = E;
    const double z = c.dampingRatio;
    cs.dt = w > 0 ? 2.0 / w * (std::sqrt(1 + z * z) - z) : kInf;
    if (cs.dt < s.controlling.dt || (s.controlling.element < 0 && s.controlling.cavity < 0)) {
      s.controlling.dt = cs.dt;
      s.controlling.cavity = static_cast<int>(ci);
    }
  }
}

void ExplicitSolver::handleFailures(State& s) const {
  for (int b = 0; b < static_cast<int>(mesh_.blocks.size()); ++b) {
    BlockState& bs = s.blocks[b];
    for (int e = 0; e < mesh_.blocks[b].size(); ++e) {
      if (bs.status[e] != 2 && bs.status[e] != 3) continue;
      const int part = mesh_.blocks[b].part;
      if (bs.status[e] == 2 && !options_.erodeFailedElements && !erodeInverted_[part])
        throw SimulationError(timeLabel(s.time) + ", step " + std::to_string(s.steps) + ": " +
                              describeElement(mesh_, b, e) +
                              ": volume non-positive or not finite (element inverted or the "
                              "run unstable); set erodeFailedElements, or list the part in "
                              "erodeInvertedParts, to erode such elements");
      if (bs.status[e] == 2 && part < static_cast<int>(s.erodedInvertedPerPart.size()))
        ++s.erodedInvertedPerPart[part];
      // Erosion (material failure always; inversion when enabled): the element's stored
      // energy leaves the internal/hourglass totals.
      bs.status[e] = 1;
      ++s.erodedCount;
      s.energy.internal -= bs.internalEnergy[e];
      s.energy.hourglass -= bs.hourglassEnergy[e];
      s.energy.eroded += bs.internalEnergy[e] + bs.hourglassEnergy[e];
      const int npts = mesh_.blocks[b].pointsPerElement;
      for (int g = 0; g < npts; ++g) bs.stress[e * npts + g] = Voigt6{};
    }
  }
}

// --- time step -------------------------------------------------------------------------------
void ExplicitSolver::stableTimeStep(State& s) const {
  double dt = options_.dtMax;
  if (s.controlling.element >= 0 || s.controlling.cavity >= 0)
    dt = std::min(dt, options_.dtSafety * s.controlling.dt);
  if (!(dt > 0) || !std::isfinite(dt))
    throw SimulationError(timeLabel(s.time) + ": no finite stable time step (" +
                          describeControlling(s) + ")");
  s.dt = dt;
}

// --- external forces, accelerations, boundary conditions -------------------------------------
void ExplicitSolver::externalForces(State& s) const {
  const int n = mesh_.nodeCount();
  const auto& g = loads_.gravity;
  double* fe = s.fExt.data();
  const double* m = mesh_.mass.data();
#pragma omp parallel for num_threads(threadCount()) schedule(static) if (3 * n >= kParallelDofs)
  for (int i = 0; i < n; ++i) {
    fe[3 * i] = m[i] * g[0];
    fe[3 * i + 1] = m[i] * g[1];
    fe[3 * i + 2] = m[i] * g[2];
  }
  for (const auto& l : loads_.loads) fe[3 * l.node + l.dof] += l.scale * l.curve.value(s.time);
}

void ExplicitSolver::accelerations(State& s) const {
  const int ndof = static_cast<int>(s.a.size());
  const double* m = mesh_.mass.data();
  double* a = s.a.data();
  const double* fe = s.fExt.data();
  const double* fi = s.fInt.data();
#pragma omp parallel for num_threads(threadCount()) schedule(static) if (ndof >= kParallelDofs)
  for (int i = 0; i < ndof; ++i) a[i] = m[i / 3] > 0 ? (fe[i] - fi[i]) / m[i / 3] : 0.0;
}

void ExplicitSolver::boundaryConditions(State& s) const {
  const double dtAvg = averageDt(s);
  const double tHalf = s.time + 0.5 * s.dt, tNext = s.time + s.dt;
  for (int i = 0; i < static_cast<int>(dofKind_.size()); ++i) {
    if (dofKind_[i] == 0) continue;
    double target = 0.0;  // v^{n+½} the dof must reach
    if (dofKind_[i] == 2) {
      const PrescribedMotion& p = loads_.prescribed[dofMotion_[i]];
      if (p.kind == PrescribedMotion::Kind::kVelocity)
        target = p.scale * p.curve.value(tHalf);
      else
        target = (mesh_.X[i] + p.scale * p.curve.value(tNext) - s.x[i]) / s.dt;
    }
    s.a[i] = (target - s.v[i]) / dtAvg;
  }
}

// --- velocities, positions -------------------------------------------------------------------
void ExplicitSolver::updateVelocities(State& s) const {
  const int n = mesh_.nodeCount();
  const double dtAvg = averageDt(s);
  const int nch = chunkCount(n, kNodeChunk);
  double* v = s.v.data();
  const double* a = s.a.data();
  const double* fi = s.fInt.data();
  const double* m = mesh_.mass.data();
  ChunkSum* chunks = s.chunks.data();
#pragma omp parallel for num_threads(threadCount()) schedule(static) if (3 * n >= kParallelDofs)
  for (int ch = 0; ch < nch; ++ch) {
    ChunkSum cs;
    const int last = std::min(n, (ch + 1) * kNodeChunk);
    for (int i = ch * kNodeChunk; i < last; ++i) {
      for (int d = 0; d < 3; ++d) {
        const int k = 3 * i + d;
        const double vOld = v[k], vNew = vOld + dtAvg * a[k];
        const double vBar = 0.5 * (vOld + vNew);  // v̄ⁿ (first step: v⁰ and v^½)
        v[k] = vNew;
        cs.kinetic += 0.5 * m[i] * vBar * vBar;
        // Work of external forces and reactions: (m a + f_int) · (dt_avg v̄) [J].
        cs.work += (m[i] * a[k] + fi[k]) * dtAvg * vBar;
        if (!std::isfinite(vNew)) ++cs.nonFinite;
      }
    }
    chunks[ch] = cs;
  }
  double ke = 0, work = 0;
  int bad = 0;
  for (int ch = 0; ch < nch; ++ch) {
    ke += chunks[ch].kinetic;
    work += chunks[ch].work;
    bad += chunks[ch].nonFinite;
  }
  if (bad > 0) {
    int node = 0;
    while (node < n && std::isfinite(v[3 * node]) && std::isfinite(v[3 * node + 1]) &&
           std::isfinite(v[3 * node + 2]))
      ++node;
    throw SimulationError(timeLabel(s.time) + ", step " + std::to_string(s.steps) + ": " +
                          std::to_string(bad) + " non-finite velocities (NaN/Inf), first at node " +
                          std::to_string(mesh_.nodeIds[std::min(node, n - 1)]) +
                          "; the run is unstable (time step, material or boundary data)");
  }
  s.energy.kinetic = ke;
  s.energy.externalWork += work;
}

void ExplicitSolver::updateRotations(State& s) const {
  if (s.w.empty()) return;
  // ω^{n+½} = ω^{n−½} − dt_avg m_int / J (no external moments); fixed rotations stay 0.
  // Rotational kinetic energy ½ J |ω̄|² and the work of the fixing moments, in node order.
  const int n = mesh_.nodeCount();
  const double dtAvg = averageDt(s);
  const double* J = mesh_.rotaryInertia.data();
  double ke = 0, work = 0;
  for (int i = 0; i < n; ++i) {
    if (!(J[i] > 0)) continue;
    for (int d = 0; d < 3; ++d) {
      const int k = 3 * i + d;
      const double wOld = s.w[k];
      const double wNew = rotationFixed_[k] ? 0.0 : wOld - dtAvg * s.mInt[k] / J[i];
      const double wBar = 0.5 * (wOld + wNew);
      s.w[k] = wNew;
      ke += 0.5 * J[i] * wBar * wBar;
      // Reaction moment J α + m_int of a fixed rotation times its rotation increment.
      if (rotationFixed_[k]) work += (J[i] * (wNew - wOld) / dtAvg + s.mInt[k]) * dtAvg * wBar;
    }
  }
  s.energy.kinetic += ke;
  s.energy.externalWork += work;
}

void ExplicitSolver::updatePositions(State& s) const {
  const int ndof = static_cast<int>(s.x.size());
  const double dt = s.dt;
  double* x = s.x.data();
  const double* v = s.v.data();
#pragma omp parallel for num_threads(threadCount()) schedule(static) if (ndof >= kParallelDofs)
  for (int i = 0; i < ndof; ++i) x[i] += dt * v[i];
}

void ExplicitSolver::partEnergies(const State& s, std::vector<double>& out) const {
  out.assign(mesh_.parts.size(), 0.0);
  for (std::size_t p = 0; p < partNodes_.size(); ++p)
    for (int n : partNodes_[p]) {
      const double* v = &s.v[3 * n];
      out[p] += 0.5 * mesh_.mass[n] * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
      if (!s.w.empty() && !mesh_.rotaryInertia.empty()) {
        const double* w = &s.w[3 * n];
        out[p] += 0.5 * mesh_.rotaryInertia[n] * (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
      }
    }
  for (std::size_t b = 0; b < mesh_.blocks.size(); ++b) {
    const BlockState& bs = s.blocks[b];
    double& e = out[mesh_.blocks[b].part];
    for (int k = 0; k < mesh_.blocks[b].size(); ++k)
      if (bs.status[k] == 0) e += bs.internalEnergy[k] + bs.hourglassEnergy[k];
  }
  for (std::size_t c = 0; c < mesh_.fluidCavities.size() && c < s.cavities.size(); ++c)
    if (mesh_.fluidCavities[c].part >= 0) out[mesh_.fluidCavities[c].part] += s.cavities[c].energy;
}

void ExplicitSolver::checkEnergy(const State& s) const {
  // Energy blow-up (SolverOptions::energyBlowupFraction): energy created E_err = total −
  // (initial + work) against the scale max(|total|, initial + |work|).
  const Energies& e = s.energy;
  const double total = e.kinetic + e.internal + e.hourglass + e.damping + e.eroded;
  const double created = e.balanceError();
  const double scale = std::max(std::fabs(total), e.initial + std::fabs(e.externalWork));
  if (!(created > options_.energyBlowupFraction * scale && total > 1e-9)) return;
  // Diagnosis: the part whose energy grew most since the older checkpoint.
  std::vector<double> now;
  partEnergies(s, now);
  int worst = -1;
  double growth = -kInf;
  for (std::size_t p = 0; p < now.size(); ++p) {
    const double g = now[p] - (p < s.partEnergyOlder.size() ? s.partEnergyOlder[p] : 0.0);
    if (g > growth) {
      growth = g;
      worst = static_cast<int>(p);
    }
  }
  char buf[512];
  std::snprintf(buf, sizeof buf,
                ", step %ld: energy blow-up: energy created %.6g J (total %.6g J − initial %.6g J "
                "− external work %.6g J) > %.3g x max(|total|, initial + |work|) = %.6g J "
                "(kinetic %.4g, internal %.4g, hourglass %.4g J); ",
                s.steps, created, total, e.initial, e.externalWork, options_.energyBlowupFraction,
                options_.energyBlowupFraction * scale, e.kinetic, e.internal, e.hourglass);
  std::string where;
  if (worst >= 0) {
    char g[160];
    std::snprintf(g, sizeof g, " grew most: %.6g J since t = %.6g s (½mv² of its nodes at t^{n+½} + internal + hourglass); ",
                  growth, s.partEnergyOlderTime);
    where = "part '" + mesh_.parts[worst].name + "'" + g;
  }
  where += s.controlling.cavity >= 0    ? "controlling: " + describeControlling(s)
           : s.controlling.element >= 0 ? "controlling element: " + describeControlling(s)
                                        : std::string("no controlling element");
  throw SimulationError(timeLabel(s.time) + buf + where +
                        "; the run is unstable (time step, material or contact)");
}

}  // namespace costa::fe
