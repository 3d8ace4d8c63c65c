// Segment-based (Gauss-point) surface contact: SurfaceContactSpec::slave_points = kFaceGauss
// (couplings/surface_contact.h, "SEGMENT-BASED OPTION"), against the node-to-segment default.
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

Vec3 nodeF(const fe::State& s, int i) { return Vec3(s.fExt[3 * i], s.fExt[3 * i + 1], s.fExt[3 * i + 2]); }

const double kG = 1 / std::sqrt(3.0);  // 2×2 Gauss abscissa

// ---- The contact patch test: hex master block under a hex slave block, non-matching meshes
// (test::runContactPatch, coupling_test_util.h).
using Patch = test::PatchResult;

Patch runPatch(int n_master, int n_slave, SlavePoints mode, int order, bool symmetric) {
  test::PatchSetup w;
  w.n_master = n_master;
  w.n_slave = n_slave;
  w.mode = mode;
  w.order = order;
  w.symmetric = symmetric;
  return test::runContactPatch(w);
}

// Measured (this test's output, 2026-12-13): master 3×3 faces under a 4×4 slave (slave finer):
// node-to-segment spread 1.58 (its slave nodes on the blocks' flush rim take nothing, 0.14 p at
// the master's corners, 1.72 p inside), 2×2 Gauss points 0.016; master 4×4 under a 3×3 slave
// (slave coarser, as the heart under the wall): node-to-segment 1.78 (4 active nodes), 2×2
// points 0.31, 4×4 points 0.045, 2×2 symmetric 0.13 (node-to-segment symmetric 2.05).
// The Gauss-point contact does not pass the patch test exactly (its quadrature ignores the
// master's element edges inside a slave face; only a mortar segmentation does, Puso & Laursen
// 2004): asserted are bounds about 2× the measured spreads, and the equilibrium (total
// transmitted = p·L², 0.5 %).
TEST(SegmentContact, PatchTestNonMatchingMeshes) {
  struct Row {
    int nm, ns;
    SlavePoints mode;
    int order;
    bool sym;
  };
  const Row rows[] = {{3, 4, SlavePoints::kNodes, 2, false},     {3, 4, SlavePoints::kFaceGauss, 2, false},
                      {4, 3, SlavePoints::kNodes, 2, false},     {4, 3, SlavePoints::kFaceGauss, 2, false},
                      {4, 3, SlavePoints::kFaceGauss, 4, false}, {4, 3, SlavePoints::kNodes, 2, true},
                      {4, 3, SlavePoints::kFaceGauss, 2, true}};
  Patch res[7];
  for (int k = 0; k < 7; ++k) {
    const Row& w = rows[k];
    res[k] = runPatch(w.nm, w.ns, w.mode, w.order, w.sym);
    std::printf("patch master %dx%d slave %dx%d %s order %d%s: pressure spread %.4f of p, total %.5f of p*L^2, "
                "active %d\n",
                w.nm, w.nm, w.ns, w.ns, w.mode == SlavePoints::kNodes ? "node-to-segment" : "Gauss points", w.order,
                w.sym ? " symmetric" : "", res[k].spread, res[k].total_ratio, res[k].active);
    EXPECT_NEAR(res[k].total_ratio, 1.0, 5e-3) << k;
  }
  EXPECT_GT(res[0].spread, 0.5);   // node-to-segment fails it (baseline)
  EXPECT_GT(res[2].spread, 0.5);
  EXPECT_LT(res[1].spread, 0.03);  // slave finer: 2×2 Gauss points pass within 3 %
  EXPECT_LT(res[3].spread, 0.5);   // slave coarser, 2×2: a 31 % spread, poor but 6× less
  EXPECT_LT(res[4].spread, 0.08);  // slave coarser: 4×4 points pass within 8 %
  EXPECT_LT(res[6].spread, 0.25);  // slave coarser, 2×2, symmetric (two-pass): 13 %
}

// ---- One coarse slave face pressed by a finer master, and the reverse: the closed-form split.
// Slave: one hex [0, a]³ (ρ_s); master: a fine one-layer block below z = 0. The slave's bottom
// nodes are moved to depths d_a (a tilted face): at Gauss point p the depth is Σ N_a(ξ_p) d_a
// (the master is flat, normal +z), k_p = SOFSCL·min(m_p, m̄_p, μ_p/SOFSCL)/dt₀² with, by the
// header's rule, ρ_a = (ρ_s a³/8)/(3 a²/4) = ρ_s a/6 (a corner node's mass over its three
// faces' area, for the cap), the slave face's ρ_f = (ρ_s a³/2)/a² = ρ_s a/2, m_p = (a²/4)·ρ_s a/2,
// the master faces' ρ_g = (ρ_m h² t/2)/h² = ρ_m t/2, m̄_p = (a²/4)·ρ_m t/2, and (not binding
// here) 1/μ_p = (6/(ρ_s a) + 2/(ρ_m t))/(a²/4) with the master's interior ρ_b = ρ_m t/2. Node a
// gets Σ_p N_a(ξ_p) F_p.
TEST(SegmentContact, CoarseSlaveFaceSplitsItsLoadByShapeFunctions) {
  const double a = 0.03, t = 0.008, rho = 1000, dt0 = 1e-5, sofscl = 0.1;
  for (const bool narrow : {false, true}) {
    // narrow: the master covers only [0.15a, 0.85a]² (no slave NODE over it, all 4 points).
    fe::MeshBuilder b;
    const int A = b.addPart(elasticPart(b, "master", rho, 1e6, 0.3));
    const int B = b.addPart(elasticPart(b, "slave", rho, 1e6, 0.3));
    if (narrow)
      fe::addBoxMesh(b, A, fe::ElementType::kHex8OnePoint, {0.15 * a, 0.15 * a, -t}, {0.7 * a, 0.7 * a, t}, 3, 3, 1);
    else
      fe::addBoxMesh(b, A, fe::ElementType::kHex8OnePoint, {-0.015, -0.015, -t}, {0.06, 0.06, t}, 6, 6, 1);
    const fe::StructuredBlock gs = fe::addBoxMesh(b, B, fe::ElementType::kHex8OnePoint, {0, 0, 0}, {a, a, a}, 1, 1, 1);
    const fe::Mesh mesh = b.build();
    fe::ExplicitSolver solver(mesh, {});
    const double d[4] = {1e-4, 2e-4, 4e-4, 3e-4};  // depths at (0,0), (a,0), (a,a), (0,a)
    const int bottom[4] = {gs.at(0, 0, 0), gs.at(1, 0, 0), gs.at(1, 1, 0), gs.at(0, 1, 0)};
    const double xi_a[4] = {-1, 1, 1, -1}, eta_a[4] = {-1, -1, 1, 1};
    for (const SlavePoints mode : {SlavePoints::kNodes, SlavePoints::kFaceGauss}) {
      fe::State s = solver.initialState();
      s.dt = dt0;
      for (int k = 0; k < 4; ++k) s.x[3 * bottom[k] + 2] = -d[k];
      SurfaceContactSpec spec = test::surfaceSpec("split", B, A, mode, 2, false);
      spec.soft_scale = sofscl;
      int active = 0;
      double depth = 0;
      Vec3 res;
      if (mode == SlavePoints::kFaceGauss)
        res = FaceToSegmentPass(mesh, surfaceSegments(mesh, B), surfaceSegments(mesh, A), spec)
                  .apply(s, allLive(mesh), dt0, dt0, &active, &depth);
      else
        res = NodeToSegmentPass(mesh, surfaceNodes(mesh, B), surfaceSegments(mesh, A), spec)
                  .apply(s, allLive(mesh), dt0, dt0, &active, &depth);
      double fz[4];
      for (int k = 0; k < 4; ++k) fz[k] = s.fExt[3 * bottom[k] + 2];
      std::printf("%s master, %s: active %d, slave node forces %.4g %.4g %.4g %.4g N\n", narrow ? "narrow" : "wide",
                  mode == SlavePoints::kNodes ? "node-to-segment" : "Gauss points", active, fz[0], fz[1], fz[2], fz[3]);
      if (mode == SlavePoints::kNodes) {
        if (narrow) {
          EXPECT_EQ(active, 0);  // the master passes between the slave's nodes unseen
        }
        continue;
      }
      // Closed form.
      const double w = a * a / 4, ms = w * rho * a / 2, mm = w * rho * t / 2;
      const double mu = w / (6 / (rho * a) + 2 / (rho * t));
      const double kp = sofscl * std::min({ms, mm, mu / sofscl}) / (dt0 * dt0);
      double expect[4] = {0, 0, 0, 0}, total = 0, max_delta = 0;
      for (const double xi : {-kG, kG})
        for (const double eta : {-kG, kG}) {
          double N[4], delta = 0;
          for (int k = 0; k < 4; ++k) {
            N[k] = 0.25 * (1 + xi * xi_a[k]) * (1 + eta * eta_a[k]);
            delta += N[k] * d[k];
          }
          max_delta = std::max(max_delta, delta);
          for (int k = 0; k < 4; ++k) expect[k] += N[k] * kp * delta;
          total += kp * delta;
        }
      EXPECT_EQ(active, 4);
      for (int k = 0; k < 4; ++k) EXPECT_NEAR(fz[k], expect[k], 1e-9 * total) << k;
      EXPECT_NEAR(res.z(), -total, 1e-9 * total);
      EXPECT_NEAR(depth, max_delta, 1e-12);  // the deepest point's depth
    }
  }
}

// The reverse: a fine slave block (5×4 faces, ρ_s dense so the master's share governs) over part of
// ONE coarse master face [0, a]² (ρ_g = (ρ_m a³/2)/a² = ρ_m a/2), pressed in uniformly by δ. Then
// k_p = SOFSCL·w_p ρ_g/dt₀², and master node b gets SOFSCL ρ_g δ/dt₀² Σ_p w_p N_b(x_p) =
// SOFSCL ρ_g δ/dt₀² ∫_R N_b dA exactly (2×2 Gauss is exact for the bilinear N_b over each slave
// face inside the master face), R = [x1, x2]×[y1, y2] the slave's footprint.
TEST(SegmentContact, FineSlaveOnCoarseMasterFaceClosedForm) {
  const double a = 0.03, rho_m = 1000, rho_s = 20000, dt0 = 1e-5, sofscl = 0.1, delta = 2e-4;
  const double x1 = 0.2 * a, x2 = 0.9 * a, y1 = 0.1 * a, y2 = 0.6 * a;
  fe::MeshBuilder b;
  const int A = b.addPart(elasticPart(b, "master", rho_m, 1e6, 0.3));
  const int B = b.addPart(elasticPart(b, "slave", rho_s, 1e6, 0.3));
  const fe::StructuredBlock gm = fe::addBoxMesh(b, A, fe::ElementType::kHex8OnePoint, {0, 0, -a}, {a, a, a}, 1, 1, 1);
  fe::addBoxMesh(b, B, fe::ElementType::kHex8OnePoint, {x1, y1, -delta}, {x2 - x1, y2 - y1, 0.01}, 5, 4, 1);
  const fe::Mesh mesh = b.build();
  fe::ExplicitSolver solver(mesh, {});
  fe::State s = solver.initialState();
  s.dt = dt0;
  SurfaceContactSpec spec = test::surfaceSpec("reverse", B, A, SlavePoints::kFaceGauss, 2, false);
  spec.soft_scale = sofscl;
  FaceToSegmentPass pass(mesh, surfaceSegments(mesh, B), surfaceSegments(mesh, A), spec);
  EXPECT_EQ(pass.pointCount(), 4 * static_cast<int>(surfaceSegments(mesh, B).size()));
  int active = 0;
  double depth = 0;
  pass.apply(s, allLive(mesh), dt0, dt0, &active, &depth);
  EXPECT_EQ(active, 4 * 5 * 4);  // the slave's bottom faces' points
  EXPECT_NEAR(depth, delta, 1e-12);
  const double rho_b = rho_m * a / 2;
  // ∫ N_b over R for the bilinear N_b of [0, a]²: the product of 1-D integrals of (1 ∓ ξ)/2.
  const auto I = [&](double lo, double hi, double sign) {  // ∫ ½(1 + sign·ξ(x)) dx, ξ = 2x/a − 1
    const auto F = [&](double x) { return 0.5 * (x + sign * (x * x / a - x)); };
    return F(hi) - F(lo);
  };
  const int top[4] = {gm.at(0, 0, 1), gm.at(1, 0, 1), gm.at(1, 1, 1), gm.at(0, 1, 1)};
  const double sx[4] = {-1, 1, 1, -1}, sy[4] = {-1, -1, 1, 1};
  double sum = 0;
  for (int k = 0; k < 4; ++k) {
    const double expect = -sofscl * rho_b * delta / (dt0 * dt0) * I(x1, x2, sx[k]) * I(y1, y2, sy[k]);
    const double got = s.fExt[3 * top[k] + 2];
    std::printf("coarse master node %d: %.6g N (closed form %.6g N)\n", k, got, expect);
    EXPECT_NEAR(got, expect, 1e-9 * std::fabs(expect));
    sum += got;
  }
  double slave_sum = 0;
  for (int i = 0; i < mesh.nodeCount(); ++i)
    if (std::find(std::begin(top), std::end(top), i) == std::end(top)) slave_sum += s.fExt[3 * i + 2];
  EXPECT_NEAR(slave_sum, -sum, 1e-12 * std::fabs(sum));
}

// ---- Momentum, gap, frictionless sliding, friction: one pass on a tilted, sliding pair.
// A fine slave block (4×3×1) over a coarser master block (2×2×1), both rotated by 20° about x
// and 10° about y, the slave 0.3 mm into the master along its normal, sliding at 1 m/s along
// the surface and closing at 0.1 m/s.
struct Sliding {
  Vec3 slave = Vec3::Zero(), master = Vec3::Zero(), resultant = Vec3::Zero();
  double scale = 0, fn = 0, ft = 0;
  int active = 0;
};

Sliding runSliding(double offset_m, double mu, double zeta) {
  fe::MeshBuilder b;
  const int A = b.addPart(elasticPart(b, "master", 1000, 1e6, 0.3));
  const int B = b.addPart(elasticPart(b, "slave", 1000, 1e6, 0.3));
  fe::addBoxMesh(b, A, fe::ElementType::kHex8OnePoint, {0, 0, -0.02}, {0.06, 0.06, 0.02}, 2, 2, 1);
  fe::addBoxMesh(b, B, fe::ElementType::kHex8OnePoint, {0.007, 0.011, 0}, {0.04, 0.03, 0.01}, 4, 3, 1);
  const fe::Mesh mesh = b.build();
  fe::ExplicitSolver solver(mesh, {});
  fe::State s = solver.initialState();
  s.dt = 1e-4;
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.35, Vec3::UnitX()) * Eigen::AngleAxisd(0.17, Vec3::UnitY())).toRotationMatrix();
  const Vec3 n = R * Vec3::UnitZ(), t = R * Vec3::UnitX();
  const int nA = static_cast<int>(3 * 3 * 2);
  for (int i = 0; i < mesh.nodeCount(); ++i) {
    Vec3 x(mesh.X[3 * i], mesh.X[3 * i + 1], mesh.X[3 * i + 2]);
    if (i >= nA) x.z() -= offset_m;
    x = R * x;
    const Vec3 v = i >= nA ? Vec3(1.0 * t - 0.1 * n) : Vec3::Zero();
    for (int d = 0; d < 3; ++d) {
      s.x[3 * i + d] = x[d];
      s.v[3 * i + d] = v[d];
    }
  }
  SurfaceContactSpec spec = test::surfaceSpec("sliding", B, A, SlavePoints::kFaceGauss, 2, false);
  spec.mu_static = spec.mu_dynamic = mu;
  spec.damping_ratio = zeta;
  FaceToSegmentPass pass(mesh, surfaceSegments(mesh, B), surfaceSegments(mesh, A), spec);
  Sliding r;
  double depth = 0;
  r.resultant = pass.apply(s, allLive(mesh), 1e-4, 1e-4, &r.active, &depth);
  for (int i = 0; i < mesh.nodeCount(); ++i) {
    (i >= nA ? r.slave : r.master) += nodeF(s, i);
    r.scale += nodeF(s, i).norm();
  }
  r.fn = r.slave.dot(n);
  r.ft = (r.slave - r.fn * n).norm();
  return r;
}

TEST(SegmentContact, MomentumGapAndSliding) {
  const Sliding r = runSliding(3e-4, 0, 0.2);  // damped, frictionless
  std::printf("sliding pair: %d points, slave force %.6g N normal, %.3g N tangential; |sum| %.3g N\n", r.active, r.fn,
              r.ft, (r.slave + r.master).norm());
  ASSERT_GT(r.active, 0);
  EXPECT_GT(r.fn, 0);
  EXPECT_LT((r.slave + r.master).norm(), 1e-13 * r.scale);  // Σ slave = −Σ master
  EXPECT_LT((r.resultant + r.slave).norm(), 1e-13 * r.scale);
  EXPECT_LT(r.ft, 1e-12 * r.fn);  // frictionless: no tangential force while sliding
  const Sliding f = runSliding(3e-4, 0.3, 0);
  std::printf("with mu = 0.3: tangential / normal = %.6f\n", f.ft / f.fn);
  EXPECT_NEAR(f.ft / f.fn, 0.3, 1e-9);  // the one-step slip cap does not bind (dt₀ = 0.1 ms)
  const Sliding g = runSliding(-1e-6, 0, 0.2);  // 1 µm apart, closing: nothing before contact
  EXPECT_EQ(g.active, 0);
  EXPECT_EQ(g.scale, 0.0);
}

// ---- Energy: block B (0.32 kg) dropped at 0.5 m/s on a free block A (0.5 kg; elastic, E = 1 MPa,
// non-matching 3×3 on 4×4 faces, no gravity); the contact counted as springs ½kδ²
// (CoupledEnergy::springErrorFraction). Rebound = relative velocity of B to A after / before
// (−1 for a perfectly elastic collision of rigid blocks; less, the blocks keep vibrating).
struct Drop {
  double spring_error = 0, rebound = 0, p_error = 0, p_scale = 0, peak_depth = 0;
  bool touched = false, finite = true;
};

Drop runDrop(SlavePoints mode, bool symmetric, double dt_fraction, double soft_scale) {
  rigid::Skeleton sk = test::oneBody("dummy_drop", 1.0, Vec3(1e-3, 1e-3, 1e-3), Vec3(0, 0, 5));
  const double L = 0.1;
  fe::MeshBuilder b;
  const int A = b.addPart(elasticPart(b, "A", 1000, 1e6, 0.3));
  const int B = b.addPart(elasticPart(b, "B", 1000, 1e6, 0.3));
  fe::addBoxMesh(b, A, fe::ElementType::kHex8OnePoint, {0, 0, 0}, {L, L, L / 2}, 4, 4, 2);
  fe::addBoxMesh(b, B, fe::ElementType::kHex8OnePoint, {0.01, 0.005, L / 2 + 2e-4}, {0.08, 0.08, L / 2}, 3, 3, 2);
  const fe::Mesh mesh = b.build();
  const int nA = 5 * 5 * 3;
  fe::LoadCase lc;
  for (int i = nA; i < mesh.nodeCount(); ++i) lc.initialVelocity.push_back({i, {0, 0, -0.5}});
  fe::SolverOptions so;
  if (dt_fraction < 1) so.dtMax = dt_fraction * 4e-4;
  fe::ExplicitSolver solver(mesh, lc, so);
  CoupledSimulation sim(solver, sk, solver.initialState(), {}, {});
  SurfaceContactSpec c = test::surfaceSpec("drop", B, A, mode);
  c.symmetric = symmetric;
  c.soft_scale = soft_scale;
  sim.addSurfaceContact(c);
  const auto pz = [&](bool relative, double* scale) {  // relative: v_B − v_A (mean z velocities)
    double p = 0, sc = 0, pa = 0, ma = 0, pb = 0, mb = 0;
    for (int i = 0; i < mesh.nodeCount(); ++i) {
      const double m = mesh.mass[i], v = sim.feState().v[3 * i + 2];
      p += m * v;
      sc += m * std::fabs(v);
      (i < nA ? pa : pb) += m * v;
      (i < nA ? ma : mb) += m;
    }
    if (scale) *scale = sc;
    return relative ? pb / mb - pa / ma : p;
  };
  Drop r;
  const double v0 = pz(true, nullptr), p0 = pz(false, &r.p_scale);
  try {
    while (sim.time() < 0.02) {
      sim.step();
      r.spring_error = std::max(r.spring_error, std::fabs(sim.energy().springErrorFraction()));
      if (sim.interfaces()[0].active_nodes > 0) r.touched = true;
    }
  } catch (const std::exception& e) {
    std::printf("drop run stopped: %s\n", e.what());
    r.finite = false;
  }
  r.rebound = pz(true, nullptr) / v0;
  r.p_error = std::fabs(pz(false, nullptr) - p0);
  r.peak_depth = sim.interfaces()[0].peak_depth_m;
  return r;
}

// Measured (this output): Gauss points, one-way, at the stable step: spring-energy error 1.1 %,
// rebound −0.86 (node-to-segment: 1.0 %, −0.77); symmetric 1.3 %. Asserted < 3 % (issue 4's
// bound for the node version), the bounce, exact momentum, penetration < 10 % of the element.
TEST(SegmentContact, DroppedBlockBouncesWithEnergyConserved) {
  const Drop nts = runDrop(SlavePoints::kNodes, false, 1.0, 0.1);
  const Drop one = runDrop(SlavePoints::kFaceGauss, false, 1.0, 0.1);
  const Drop sym = runDrop(SlavePoints::kFaceGauss, true, 1.0, 0.1);
  for (const auto& [name, r] : {std::pair<const char*, const Drop&>{"node-to-segment", nts}, {"Gauss points", one},
                                {"Gauss points symmetric", sym}})
    std::printf("drop %s: spring-energy error %.4f, rebound %.3f, peak depth %.3g m, |dp| %.3g of %.3g\n", name,
                r.spring_error, r.rebound, r.peak_depth, r.p_error, r.p_scale);
  for (const Drop* r : {&one, &sym}) {
    ASSERT_TRUE(r->touched);
    ASSERT_TRUE(r->finite);
    EXPECT_LT(r->spring_error, 0.03);
    EXPECT_LT(r->rebound, -0.5);
    EXPECT_GT(r->rebound, -1.0);
    EXPECT_LT(r->p_error, 1e-12 * r->p_scale);
    EXPECT_LT(r->peak_depth, 0.1 * 0.025);  // 10 % of the element (issue 4's bound)
  }
}

// ---- Stability at the cap. (a) One pass: a master node 100× lighter than its neighbours under a
// point: k_p is capped so (ω_p dt₀)² = k_p/μ_p·dt₀² ≤ 1 with the header's μ_p (computed here
// from the masses and areas); without the cap (k = SOFSCL·min(m_p, m̄_p)/dt₀² alone) it would
// be 3.3 here (printed). (b) below.
TEST(SegmentContact, CapKeepsLightMasterNodeStable) {
  const double h = 0.02, dt0 = 1e-6;
  fe::MeshBuilder b;
  const int A = b.addPart(elasticPart(b, "A", 1000, 1e6, 0.3));
  const int B = b.addPart(elasticPart(b, "B", 1000, 1e6, 0.3));
  const fe::StructuredBlock ga = fe::addBoxMesh(b, A, fe::ElementType::kHex8OnePoint, {0, 0, 0}, {2 * h, 2 * h, h}, 2, 2, 1);
  const fe::StructuredBlock gs = fe::addBoxMesh(b, B, fe::ElementType::kHex8OnePoint, {0.55 * h, 0.55 * h, h - 5e-4}, {0.5 * h, 0.5 * h, h}, 1, 1, 1);
  fe::Mesh mesh = b.build();
  const int light = ga.at(1, 1, 1);  // the master's top centre node, under the slave face
  mesh.mass[light] *= 1e-2;
  fe::ExplicitSolver solver(mesh, {});
  fe::State s = solver.initialState();
  s.dt = dt0;
  // order 1: one point at the slave face's centre, (0.8h, 0.8h): master face (1,1)
  const SurfaceContactSpec spec = test::surfaceSpec("cap", B, A, SlavePoints::kFaceGauss, 1, false);
  FaceToSegmentPass pass(mesh, surfaceSegments(mesh, B), surfaceSegments(mesh, A), spec);
  int active = 0;
  double depth = 0, elastic = 0;
  pass.apply(s, allLive(mesh), dt0, dt0, &active, &depth, &elastic);
  ASSERT_EQ(active, 1);
  const double k = 2 * elastic / (depth * depth);
  // μ_p: slave bottom nodes ρ_a = m_a/((h/2)²/4 + 2·(h/2)·h/4) each (one hex (h/2)×(h/2)×h), N_a = ¼;
  // master face [0, h]²'s nodes at the point (0.8h, 0.8h) → (ξ, η) = (0.6, 0.6): N = 0.64 at the
  // light node (1,1), 0.16, 0.16, 0.04; their ρ_b = m_b/A_b, A_b = their top + side face areas.
  const double w = (0.5 * h) * (0.5 * h);
  double inv = 0;
  for (int k2 = 0; k2 < 4; ++k2) inv += 0.25 / (mesh.mass[gs.at(k2 & 1, k2 >> 1, 0)] / (w / 4 + 0.5 * 0.5 * h * h));
  const auto rhoB = [&](int i, int j) {
    const double top = h * h * (i == 1 ? 1.0 : 0.5) * (j == 1 ? 1.0 : 0.5);
    const double side = (i == 1 ? 0 : 1) * h * h / 4 * (j == 1 ? 2 : 1) + (j == 1 ? 0 : 1) * h * h / 4 * (i == 1 ? 2 : 1);
    return mesh.mass[ga.at(i, j, 1)] / (top + side);
  };
  inv += 0.64 / rhoB(1, 1) + 0.16 / rhoB(1, 0) + 0.16 / rhoB(0, 1) + 0.04 / rhoB(0, 0);
  const double mu = w / inv;
  // Uncapped: k = SOFSCL·min(m_p, m̄_p)/dt₀², ρ_f = ρ_g = 1000·h/2 (both hexes h deep).
  const double uncapped = 0.1 * w * 1000 * 0.5 * h / mu;
  std::printf("light master node: (omega dt0)^2 = %.4f (uncapped it would be %.3g)\n", k / mu * dt0 * dt0, uncapped);
  EXPECT_GT(uncapped, 2.0);
  EXPECT_NEAR(depth, 5e-4, 1e-12);
  EXPECT_LE(k / mu * dt0 * dt0, 1.0 + 1e-9);
  EXPECT_GE(k / mu * dt0 * dt0, 1.0 - 1e-9);  // the cap binds here

  // (b) SOFSCL = 1: k_p = min(m_p, m̄_p)/dt₀² would exceed μ_p/dt₀² (μ_p ≈ half the lesser
  // share): the cap binds at every point and ω_p·dt₀ = 1. The drop stays finite and elastic.
  const Drop at_cap = runDrop(SlavePoints::kFaceGauss, false, 1.0, 1.0);
  std::printf("drop at the cap (SOFSCL 1): spring-energy error %.4f, rebound %.3f, peak depth %.3g m, finite %d\n",
              at_cap.spring_error, at_cap.rebound, at_cap.peak_depth, at_cap.finite);
  EXPECT_TRUE(at_cap.finite);
  EXPECT_TRUE(at_cap.touched);
  EXPECT_LT(at_cap.spring_error, 0.05);
  EXPECT_LT(at_cap.rebound, -0.5);
}

// A bad face_gauss_order is an InputError naming the contact.
TEST(SegmentContact, RejectsBadGaussOrder) {
  fe::MeshBuilder b;
  const int A = b.addPart(elasticPart(b, "A", 1000, 1e6, 0.3));
  const int B = b.addPart(elasticPart(b, "B", 1000, 1e6, 0.3));
  fe::addBoxMesh(b, A, fe::ElementType::kHex8OnePoint, {0, 0, 0}, {0.01, 0.01, 0.01}, 1, 1, 1);
  fe::addBoxMesh(b, B, fe::ElementType::kHex8OnePoint, {0, 0, 0.02}, {0.01, 0.01, 0.01}, 1, 1, 1);
  const fe::Mesh mesh = b.build();
  SurfaceContactSpec spec;
  spec.name = "bad";
  spec.slave_points = SlavePoints::kFaceGauss;
  spec.face_gauss_order = 5;
  try {
    FaceToSegmentPass(mesh, surfaceSegments(mesh, B), surfaceSegments(mesh, A), spec);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'bad'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace costa::couplings
