// Shell master segments in the surface contact (couplings/surface_contact.h, "SHELL MASTERS"):
// two-sided, the contact surfaces half the shell thickness t/2 off the mid-surface, the side kept
// per slave. Closed forms: the contact patch test on a shell plate, a node's bounce (energy), the
// far side, and the same forces as a hex master whose face lies where the shell's contact surface is.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "coupling_test_util.h"
#include "couplings/coupled_simulation.h"
#include "tests/common/block_mesh.h"

namespace costa::couplings {
namespace {

using test_mesh::elasticPart;

const std::vector<std::uint8_t>& allLive(const fe::Mesh& mesh) {
  static std::vector<std::uint8_t> live;
  live.assign(static_cast<std::size_t>(mesh.nodeCount()), 1);
  return live;
}

using Plate = test::ShellPlate;
Plate addShellPlate(fe::MeshBuilder& b, double x0, double y0, double L, double z, int n, double t, double rho,
                    double E, bool flip = false) {
  return test::addShellPlate(b, "plate", x0, y0, L, z, n, t, rho, E, flip);
}

// ---- The contact patch test (test::runContactPatch, coupling_test_util.h; its hex-master numbers
// in SegmentContact.PatchTestNonMatchingMeshes are the reference): the slave block on a shell
// plate of thickness t = 2 mm whose mid-surface is at H − t/2 (contact surface at z = H, where
// the hex master's face is), all its nodes fixed.
using Patch = test::PatchResult;
Patch runPatch(bool shell, int n_master, int n_slave, SlavePoints mode, int order) {
  test::PatchSetup w;
  w.n_master = n_master;
  w.n_slave = n_slave;
  w.mode = mode;
  w.order = order;
  w.shell_master = shell;
  return test::runContactPatch(w);
}

// Bounds: those of SegmentContact.PatchTestNonMatchingMeshes for the hex master (the node-to-
// segment contact fails the patch test, spread > 0.5; 2×2 Gauss points pass within 3 % for a
// finer slave, 4×4 within 8 % for a coarser one, 2×2 within 50 %), and the equilibrium (total
// = p·L², 0.5 %). Same surface, shell or hex master: the per-node pressures of the Gauss-point
// rows agree within 0.1 p (measured 0.002, 0.038, 0.006 p: the hex master block deforms under the
// load, the shell plate is held fixed; the exact same-force check is SameForceAsAHexMaster...).
// The relaxed slave lies up to 1.15 mm deep (measured) into the 2 mm plate's upper contact
// surface, past its mid-surface: held on its side by the kept side.
TEST(ShellContact, PatchTestOnAShellPlate) {
  struct Row {
    int nm, ns;
    SlavePoints mode;
    int order;
    double max_spread;  // < 0: must FAIL the patch test (spread > 0.5)
  };
  const Row rows[] = {{3, 4, SlavePoints::kNodes, 2, -1},
                      {3, 4, SlavePoints::kFaceGauss, 2, 0.03},
                      {4, 3, SlavePoints::kFaceGauss, 2, 0.5},
                      {4, 3, SlavePoints::kFaceGauss, 4, 0.08}};
  for (const Row& w : rows) {
    const Patch sh = runPatch(true, w.nm, w.ns, w.mode, w.order);
    const Patch hx = runPatch(false, w.nm, w.ns, w.mode, w.order);
    double diff = 0;
    for (std::size_t k = 0; k < sh.pb.size(); ++k) diff = std::max(diff, std::fabs(sh.pb[k] - hx.pb[k]));
    std::printf("shell patch master %dx%d slave %dx%d %s order %d: spread %.4f (hex master %.4f), total %.5f "
                "(hex %.5f) of p*L^2, active %d, depth %.3g mm (t/2 = 1 mm), max |p_b shell - p_b hex| %.4f p\n",
                w.nm, w.nm, w.ns, w.ns, w.mode == SlavePoints::kNodes ? "node-to-segment" : "Gauss points", w.order,
                sh.spread, hx.spread, sh.total_ratio, hx.total_ratio, sh.active, sh.depth * 1e3, diff);
    ASSERT_GT(sh.active, 0);
    EXPECT_NEAR(sh.total_ratio, 1.0, 5e-3);
    if (w.max_spread < 0) {
      EXPECT_GT(sh.spread, 0.5);
    } else {
      EXPECT_LT(sh.spread, w.max_spread);
      EXPECT_LT(diff, 0.1);
    }
  }
}

// ---- One slave node against a fixed shell plate (its nodes heavy: 1/μ → 1/m_s), integrated by
// hand with the central difference, the pass's forces only: a 1-dof penalty oscillator, k =
// SOFSCL·m_s/dt₀² (ω dt₀ = √SOFSCL), the contact surface at z_mid ± t/2.
struct Bounce {
  double v_out = 0;          ///< the node's z velocity after the contact [m/s]
  double ke_in = 0, ke_out = 0, dissipated = 0;  ///< dissipated: the pass's own count [J]
  double w_spring = 0, w_damp = 0;  ///< work of k δ and of the rest of F_n on the node (trapezoid) [J]
  double z_min = 1e300, z_max = -1e300;  ///< the node's extreme z during the run [m]
  double contact_time = 0;   ///< time with an active contact [s]
  double peak_depth = 0;
  int steps_active = 0;
};

// The plate: 2×2 shells of 20 mm on [0, 0.04]², mid-surface z = 0, thickness t; the slave is the
// lone corner node of a 1-hex block placed so that it starts at (x, y, z0), moving at vz0.
Bounce runBounce(double t, double z0, double vz0, double zeta, bool flip) {
  fe::MeshBuilder b;
  const Plate plate = addShellPlate(b, 0, 0, 0.04, 0, 2, t, 1e6, 1e6, flip);  // ρ 1e6: heavy master nodes
  const int B = b.addPart(elasticPart(b, "slave", 1000, 1e6, 0.3));
  const double a = 0.01;
  const double zb = vz0 < 0 ? z0 : z0 - a;  // the block above (falling) or below (rising) its node
  const fe::StructuredBlock gb = fe::addBoxMesh(b, B, fe::ElementType::kHex8OnePoint, {0.013, 0.017, zb}, {a, a, a}, 1, 1, 1);
  const fe::Mesh mesh = b.build();
  const int node = vz0 < 0 ? gb.at(0, 0, 0) : gb.at(0, 0, 1);
  fe::ExplicitSolver solver(mesh, {});
  fe::State s = solver.initialState();
  const double dt = 1e-5;
  s.dt = dt;
  for (int i = 0; i < mesh.nodeCount(); ++i) s.v[3 * i + 2] = i == node ? vz0 : 0.0;
  SurfaceContactSpec spec = test::surfaceSpec("bounce", B, plate.part, SlavePoints::kNodes, 2, false);
  spec.damping_ratio = zeta;
  NodeToSegmentPass pass(mesh, {node}, contactSegments(mesh, plate.part), spec);
  const double m = mesh.mass[node];
  Bounce r;
  r.ke_in = 0.5 * m * vz0 * vz0;
  // Leapfrog: v^{n+½} = v^{n−½} + f(x^n)/m dt, x^{n+1} = x^n + v^{n+½} dt; the pass sees v^{n−½}
  // (as CoupledSimulation gives it). 0.06 s: several contact durations π/ω ≈ 18 steps.
  for (int step = 0; step < 6000; ++step) {
    std::fill(s.fExt.begin(), s.fExt.end(), 0.0);
    int active = 0;
    double depth = 0, diss = 0, elastic = 0;
    pass.apply(s, allLive(mesh), dt, dt, &active, &depth, &elastic, &diss);
    r.dissipated += diss;
    const double fz = s.fExt[3 * node + 2], v_before = s.v[3 * node + 2];
    // The spring part k δ (from the pass's ½kδ², one slave) along the contact normal ±z.
    const double fs = active ? std::copysign(2 * elastic / depth, fz) : 0.0;
    if (active) {
      ++r.steps_active;
      r.contact_time += dt;
      r.peak_depth = std::max(r.peak_depth, depth);
    }
    for (int d = 0; d < 3; ++d) {
      s.v[3 * node + d] += s.fExt[3 * node + d] / m * dt;
      s.x[3 * node + d] += s.v[3 * node + d] * dt;
    }
    const double v_mid = 0.5 * (v_before + s.v[3 * node + 2]);  // leapfrog: ΔKE = F v_mid dt exactly
    r.w_spring += fs * v_mid * dt;
    r.w_damp += (fz - fs) * v_mid * dt;
    r.z_min = std::min(r.z_min, s.x[3 * node + 2]);
    r.z_max = std::max(r.z_max, s.x[3 * node + 2]);
    ++s.steps;
  }
  r.v_out = s.v[3 * node + 2];
  r.ke_out = 0.5 * m * s.v[3 * node + 2] * s.v[3 * node + 2];
  return r;
}

// ζ = 0: the node leaves at its arrival speed; the energy error |KE_out − KE_in|/KE_in is the
// leapfrog's on a spring switched on between steps (measured 0.4 %, asserted < 2 %); the contact
// lasts π/ω (ω = √SOFSCL/dt₀) within one step on each side; the node turns at the contact
// surface z = t/2 less the peak depth v0/ω (±10 %: the onset between steps). ζ = 0.2: the energy
// lost is the damping's work (the pass's `dissipated`), KE_in − KE_out − D within 2 % of KE_in,
// and it is lost (KE_out < 0.8 KE_in; a linear spring-dashpot gives e² = exp(−2πζ/√(1−ζ²)) =
// 0.28 without the tension cut-off, more with it). The plate's node order does not matter
// (flipped: the same numbers to round-off).
TEST(ShellContact, NodeBouncesOffAShellWithEnergyConserved) {
  const double t = 0.002, v0 = 0.5, dt = 1e-5, sofscl = 0.1;
  const double omega = std::sqrt(sofscl) / dt;
  for (const bool flip : {false, true}) {
    const Bounce r = runBounce(t, 0.005, -v0, 0.0, flip);
    const double err = std::fabs(r.ke_out - r.ke_in) / r.ke_in;
    std::printf("shell bounce zeta 0%s: v_out %.5f m/s (in %.3f), energy error %.3g, contact %.4g s (pi/omega %.4g), "
                "turning z %.4g mm (t/2 - v0/omega %.4g mm)\n",
                flip ? " (flipped plate)" : "", r.v_out, -v0, err, r.contact_time, M_PI / omega, r.z_min * 1e3,
                (0.5 * t - v0 / omega) * 1e3);
    EXPECT_GT(r.v_out, 0.0);
    EXPECT_LT(err, 0.02);
    EXPECT_NEAR(r.contact_time, M_PI / omega, 2 * dt);
    EXPECT_NEAR(0.5 * t - r.z_min, v0 / omega, 0.1 * v0 / omega);
  }
  const Bounce a = runBounce(t, 0.005, -v0, 0.0, false), bflip = runBounce(t, 0.005, -v0, 0.0, true);
  EXPECT_NEAR(a.v_out, bflip.v_out, 1e-12);
  const Bounce d = runBounce(t, 0.005, -v0, 0.2, false);
  std::printf("shell bounce zeta 0.2: KE out/in %.4f, damping work %.4g of KE in (the pass's count %.4g), "
              "spring work %.3g of KE in\n",
              d.ke_out / d.ke_in, -d.w_damp / d.ke_in, d.dissipated / d.ke_in, d.w_spring / d.ke_in);
  EXPECT_GT(d.v_out, 0.0);
  EXPECT_LT(d.ke_out, 0.8 * d.ke_in);
  // KE_in − KE_out = −(W_spring + W_damp) exactly (leapfrog); the spring gives back what it took
  // (|W_spring| < 2 % KE_in, as ζ = 0), so the loss is the damping's.
  EXPECT_LT(std::fabs(d.w_spring), 0.02 * d.ke_in);
  EXPECT_NEAR(d.ke_in - d.ke_out, -d.w_damp, 0.02 * d.ke_in);
  // The pass's own count (c δ̇² dt with δ̇ at v^{n−½}) is the half-step-lagged estimate of it.
  EXPECT_NEAR(d.dissipated, -d.w_damp, 0.15 * d.ke_in);
}

// The far side: a node rising from BELOW the plate (against its normal) bounces back down off
// the lower contact surface z = −t/2, energy conserved as on the top (two-sided). And no snag
// through: a node falling fast enough that its penetration v0/ω reaches 1.5 t (past the mid-
// surface, below the half-edge depth limit 10 mm) is pushed back UP by its kept side, and never
// goes below the mid-surface by more than the penetration. Without the kept side (σ = sign g
// every step) it was pushed down, through the plate, once past the mid-surface (both checked:
// z after the run above the plate, v_out > 0).
TEST(ShellContact, FarSideAndNoSnagThrough) {
  const double t = 0.002, dt = 1e-5, sofscl = 0.1, omega = std::sqrt(sofscl) / dt;
  const Bounce below = runBounce(t, -0.005, 0.5, 0.0, false);
  const double err = std::fabs(below.ke_out - below.ke_in) / below.ke_in;
  std::printf("far side: v_out %.5f m/s (in +0.5), energy error %.3g, highest z %.4g mm (-t/2 + v0/omega %.4g mm)\n",
              below.v_out, err, below.z_max * 1e3, (-0.5 * t + 0.5 / omega) * 1e3);
  EXPECT_LT(below.v_out, 0.0);
  EXPECT_LT(err, 0.02);
  EXPECT_NEAR(below.z_max + 0.5 * t, 0.5 / omega, 0.1 * 0.5 / omega);
  const double v_fast = 1.5 * t * omega;  // penetration v0/ω = 1.5 t: 1 t past the mid-surface
  for (const bool flip : {false, true}) {
    const Bounce r = runBounce(t, 0.005, -v_fast, 0.0, flip);
    std::printf("fast node (%.3g m/s)%s: v_out %.4g m/s, lowest z %.4g mm (mid-surface 0, t/2 - v0/omega %.4g mm), "
                "peak depth %.4g mm\n",
                v_fast, flip ? " flipped plate" : "", r.v_out, r.z_min * 1e3, (0.5 * t - v_fast / omega) * 1e3,
                r.peak_depth * 1e3);
    EXPECT_GT(r.v_out, 0.0);
    EXPECT_LT(r.z_min, 0.0);                        // it did pass the mid-surface
    EXPECT_GT(r.z_min, 0.5 * t - 1.1 * v_fast / omega);
    EXPECT_NEAR(std::fabs(r.v_out), v_fast, 0.02 * v_fast);
  }
}

// ---- The same surface as a hex master or as a shell: a slave block whose bottom nodes are
// pressed to depths d_a below the plane z = 0, against (a) a hex block [−..]×[−h, 0] (face at 0)
// and (b) a shell plate of thickness t whose mid-surface is at z = −t/2 (contact surface at 0),
// both of the same in-plane mesh, their nodes heavy (ρ = 1e6, so k takes the slave's mass):
// one pass, both slave kinds. The slave nodes' forces agree to round-off (1e-9 of the total);
// a shell taken one-sided at its mid-surface would differ by k·t/2 per node.
TEST(ShellContact, SameForceAsAHexMasterOfTheSameSurface) {
  const double t = 0.004, dt0 = 1e-5, d[4] = {1e-4, 2e-4, 4e-4, 3e-4};
  for (const SlavePoints mode : {SlavePoints::kNodes, SlavePoints::kFaceGauss}) {
    double f[2][4], res[2], deepest[2];
    for (const bool shell : {false, true}) {
      fe::MeshBuilder b;
      int A = -1;
      if (shell)
        A = addShellPlate(b, -0.01, -0.01, 0.06, -0.5 * t, 3, t, 1e6, 1e6).part;
      else {
        A = b.addPart(elasticPart(b, "master", 1e6, 1e6, 0.3));
        fe::addBoxMesh(b, A, fe::ElementType::kHex8OnePoint, {-0.01, -0.01, -0.02}, {0.06, 0.06, 0.02}, 3, 3, 1);
      }
      const int B = b.addPart(elasticPart(b, "slave", 1000, 1e6, 0.3));
      const fe::StructuredBlock gs = fe::addBoxMesh(b, B, fe::ElementType::kHex8OnePoint, {0.003, 0.004, 0}, {0.03, 0.03, 0.03}, 1, 1, 1);
      const fe::Mesh mesh = b.build();
      fe::ExplicitSolver solver(mesh, {});
      fe::State s = solver.initialState();
      s.dt = dt0;
      const int bottom[4] = {gs.at(0, 0, 0), gs.at(1, 0, 0), gs.at(1, 1, 0), gs.at(0, 1, 0)};
      for (int k = 0; k < 4; ++k) s.x[3 * bottom[k] + 2] = -d[k];
      const SurfaceContactSpec spec = test::surfaceSpec("same", B, A, mode, 2, false);
      int active = 0;
      double depth = 0;
      const std::vector<SurfaceSegment> segs = contactSegments(mesh, A);
      EXPECT_EQ(segs.size(), shell ? 9u : 9u * 2 + 12);
      Vec3 r;
      if (mode == SlavePoints::kFaceGauss)
        r = FaceToSegmentPass(mesh, surfaceSegments(mesh, B), segs, spec).apply(s, allLive(mesh), dt0, dt0, &active, &depth);
      else
        r = NodeToSegmentPass(mesh, surfaceNodes(mesh, B), segs, spec).apply(s, allLive(mesh), dt0, dt0, &active, &depth);
      for (int k = 0; k < 4; ++k) f[shell][k] = s.fExt[3 * bottom[k] + 2];
      res[shell] = r.z();
      deepest[shell] = depth;
      EXPECT_EQ(active, 4);  // 4 nodes, or the bottom face's 2×2 points
      if (mode == SlavePoints::kNodes) {
        EXPECT_NEAR(depth, 4e-4, 1e-12);
      }
    }
    std::printf("%s: slave node forces hex %.6g %.6g %.6g %.6g N, shell %.6g %.6g %.6g %.6g N\n",
                mode == SlavePoints::kNodes ? "node-to-segment" : "Gauss points", f[0][0], f[0][1], f[0][2], f[0][3],
                f[1][0], f[1][1], f[1][2], f[1][3]);
    const double total = std::fabs(res[0]);
    ASSERT_GT(total, 0);
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(f[1][k], f[0][k], 1e-9 * total) << k;
    EXPECT_NEAR(res[1], res[0], 1e-9 * total);
    EXPECT_NEAR(deepest[1], deepest[0], 1e-12);
  }
}

// Rounded shell edges: beside a plate's free edge (its projection outside the quad) a node at
// distance r < t/2 from the edge penetrates by t/2 − r along (p − x_edge)/r, the same depth as
// just inside the quad (continuous: no jump of the penetration when a node crosses from one
// shell's projection into the next one's across a convex crease, where the t/2-offset surfaces
// leave a gap; before the rounding a lung point entering the aorta wall's projection there met
// up to t/2 at once: one point took 2.6 kN in the viano-thorax run). k = SOFSCL·m_s/dt₀² (heavy
// plate nodes).
TEST(ShellContact, RoundedShellEdgeIsContinuous) {
  const double t = 0.002, dt0 = 1e-5, L = 0.04;
  fe::MeshBuilder b;
  const Plate plate = addShellPlate(b, 0, 0, L, 0, 2, t, 1e6, 1e6);
  const int B = b.addPart(elasticPart(b, "slave", 1000, 1e6, 0.3));
  const fe::StructuredBlock gb = fe::addBoxMesh(b, B, fe::ElementType::kHex8OnePoint, {0.05, 0.02, 0.01}, {0.01, 0.01, 0.01}, 1, 1, 1);
  const fe::Mesh mesh = b.build();
  const int node = gb.at(0, 0, 0);
  fe::ExplicitSolver solver(mesh, {});
  const SurfaceContactSpec spec = test::surfaceSpec("edge", B, plate.part, SlavePoints::kNodes, 2, false);
  const double k = spec.soft_scale * mesh.mass[node] / (dt0 * dt0);
  struct Probe {
    double dx, dz;  // node at (L + dx, 0.025, dz)
  };
  double f_inside = 0, f_outside = 0;
  for (const Probe pr : {Probe{0.4e-3, 0.3e-3}, Probe{-1e-7, 0.5e-3}, Probe{1e-7, 0.5e-3}, Probe{0.9e-3, 0.5e-3}}) {
    fe::State s = solver.initialState();
    s.dt = dt0;
    s.x[3 * node] = L + pr.dx;
    s.x[3 * node + 1] = 0.025;
    s.x[3 * node + 2] = pr.dz;
    NodeToSegmentPass pass(mesh, {node}, contactSegments(mesh, plate.part), spec);
    int active = 0;
    double depth = 0;
    pass.apply(s, allLive(mesh), dt0, dt0, &active, &depth);
    const Vec3 f(s.fExt[3 * node], s.fExt[3 * node + 1], s.fExt[3 * node + 2]);
    const double r = pr.dx > 0 ? std::hypot(pr.dx, pr.dz) : pr.dz;
    const double expect = std::max(0.0, 0.5 * t - r);
    std::printf("node at edge + (%.3g, %.3g) mm: active %d, depth %.4g mm (t/2 - r = %.4g mm), F (%.4g, %.4g, %.4g) N\n",
                pr.dx * 1e3, pr.dz * 1e3, active, depth * 1e3, expect * 1e3, f.x(), f.y(), f.z());
    if (expect == 0) {
      EXPECT_EQ(active, 0);
      continue;
    }
    ASSERT_EQ(active, 1);
    EXPECT_NEAR(depth, expect, 1e-9);
    const Vec3 dir = pr.dx > 0 ? Vec3(pr.dx, 0, pr.dz).normalized() : Vec3(0, 0, 1);
    EXPECT_NEAR((f - k * expect * dir).norm(), 0.0, 1e-6 * k * expect);
    if (pr.dx == -1e-7) f_inside = f.norm();
    if (pr.dx == 1e-7) f_outside = f.norm();
  }
  EXPECT_NEAR(f_outside, f_inside, 1e-5 * f_inside);
}

// The wiring: CoupledSimulation takes a shell part as the master (one-way); `symmetric` with a
// shell master is refused (a shell part cannot be a slave), naming the contact.
TEST(ShellContact, CoupledSimulationTakesShellMastersOneWay) {
  rigid::Skeleton sk = test::oneBody("dummy_shell_wire", 1.0, Vec3(1e-3, 1e-3, 1e-3), Vec3(0, 0, 5));
  fe::MeshBuilder b;
  const Plate plate = addShellPlate(b, 0, 0, 0.04, 0, 2, 0.002, 1000, 1e6);
  const int B = b.addPart(elasticPart(b, "slave", 1000, 1e6, 0.3));
  fe::addBoxMesh(b, B, fe::ElementType::kHex8OnePoint, {0.013, 0.017, 0.0015}, {0.01, 0.01, 0.01}, 1, 1, 1);
  const fe::Mesh mesh = b.build();
  fe::ExplicitSolver solver(mesh, {});
  CoupledSimulation sim(solver, sk, solver.initialState(), {}, {});
  SurfaceContactSpec c = test::surfaceSpec("block_on_shell", B, plate.part);
  c.symmetric = true;
  try {
    sim.addSurfaceContact(c);
    ADD_FAILURE() << "symmetric with a shell master accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("block_on_shell"), std::string::npos) << e.what();
  }
  c.symmetric = false;
  EXPECT_NO_THROW(sim.addSurfaceContact(c));
  // A shell part as the slave: no slave nodes (nor faces): refused.
  c.master_part = B;
  c.slave_part = plate.part;
  EXPECT_THROW(sim.addSurfaceContact(c), InputError);
}

}  // namespace
}  // namespace costa::couplings
