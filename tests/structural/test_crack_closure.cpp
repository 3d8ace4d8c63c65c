// Crack closure of a fractured beam fibre (ElasticFailure::Params::crack_closure,
// deformable/materials/elastic_failure.h; body key rib_fracture=crack_closure): after failure
// σ_xx = E min(g, 0) with g the fibre strain from the stress-free reference, no shear, and the
// element does not erode. Closed forms: the point law and its potential W(g) = ½ E min(g, 0)²;
// the cracked section's resultants from its section points; a Newton's-cradle bar.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "deformable/elements/beam2_bs.h"
#include "deformable/materials/elastic_failure.h"
#include "tests/common/cantilever_rib.h"
#include "tests/structural/structural_util.h"

namespace costa::fe {
namespace {

/// The fracture tests' rib bone (E 26 GPa, ν 0.3, σ_f 100 MPa, rate independent) with crack closure.
ElasticFailure::Params crackingBone() {
  ElasticFailure::Params p = test_rib::ribBoneAt100MPa();
  p.crack_closure = true;
  return p;
}

// ---- one section point -----------------------------------------------------------------------

TEST(CrackClosure, FailedFibreCarriesCompressionOnlyAndCyclesDoNoWork) {
  // One beam section point (uniaxialPointUpdate, the beam's point update) pulled at a constant
  // rate until it fails (σ_f = 100 MPa, ε_f = σ_f/E = 3.85e-3), then cycled between −2e-3 and
  // +6e-3 with a torsional shear rate on top, ending at ε = −1e-3. Expected (the law derived in
  // elastic_failure.h): tension 0, compression σ_xx = E ε with ε = Σ ε̇ dt (the strain from the
  // stress-free reference, the crack closing at ε = 0), τ = 0 after failure; the work after
  // failure is W(ε_end) − W(ε_f) = ½ E ε_end² (hyperelastic: cycles do no net work); the work up
  // to failure, ½ E ε_f², is what the fracture dissipated.
  const ElasticFailure::Params p = crackingBone();
  const double E = p.youngs, de = 1e-6, dt = 1e-6;  // strain step, rate 1 /s
  ElasticFailure::History h;
  Voigt6 s{};
  double eps = 0, work = 0, workAtFailure = 0, epsFailure = 0;
  auto step = [&](double dEps, double shear) {
    work += uniaxialPointUpdate<ElasticFailure>(p, h, s, dEps / dt, shear / dt, 0.0, dt) * dt;
    eps += dEps;
  };
  while (!h.failed && eps < 0.01) step(de, 0.0);
  ASSERT_TRUE(h.failed) << "the point did not fail by 1 % strain";
  epsFailure = eps;
  workAtFailure = work;
  // Intact hypoelastic uniaxial fibre: σ = E ε until σ ≥ σ_f, so ε_f is within one step of σ_f/E.
  EXPECT_NEAR(epsFailure, p.failure_stress / E, 1.01 * de);
  // The crack opening at failure is the elastic strain there (the pieces spring back): g = ε_f.
  EXPECT_NEAR(h.crack_strain, epsFailure, 1e-9 * epsFailure);
  // Work to failure: trapezoid of σ = E ε up to the last intact step, then ½σ dε with σ → 0.
  EXPECT_NEAR(workAtFailure, 0.5 * E * epsFailure * epsFailure, E * epsFailure * de);

  // Cycles: down to −2e-3, up to +6e-3, down to −1e-3 (shear rate 1e-3 per strain step: torsion).
  const double targets[3] = {-2e-3, 6e-3, -1e-3};
  int crossings = 0;
  double maxErr = 0;
  for (double target : targets) {
    const double dir = target < eps ? -1.0 : 1.0;
    while (dir * (target - eps) > 0.5 * de) {
      const double before = eps;
      step(dir * de, 1e-3 * de);
      if ((before < 0) != (eps < 0)) ++crossings;
      const double expected = eps < 0 ? E * eps : 0.0;
      maxErr = std::max(maxErr, std::fabs(s[0] - expected));
      ASSERT_EQ(s[1], 0.0);
      ASSERT_EQ(s[2], 0.0);
      ASSERT_EQ(s[3], 0.0) << "a cracked fibre carries no shear (frictionless faces)";
      ASSERT_EQ(s[5], 0.0);
    }
  }
  EXPECT_EQ(crossings, 3);
  // g accumulates the same increments as eps (round-off only: 2e4 steps of 1e-6).
  EXPECT_LT(maxErr, 1e-9 * E * 6e-3);
  EXPECT_NEAR(s[0], -E * 1e-3, 1e-9 * E * 1e-3);
  // No net work beyond the fracture: W_after = ½ E ε_end². The trapezoid rule is exact on each
  // linear branch; a step across the kink at ε = 0 errs by at most ⅛ E dε² (3 crossings).
  const double expectedAfter = 0.5 * E * eps * eps;
  EXPECT_NEAR(work - workAtFailure, expectedAfter, 3 * 0.125 * E * de * de + 1e-9 * expectedAfter);
  RecordProperty("work_after_failure_J_per_m3", std::to_string(work - workAtFailure));
}

TEST(CrackClosure, WithoutTheFlagAFailedFibreCarriesNothing) {
  // The default (erode): the same failed point under compression gives σ = 0 (the element erodes).
  ElasticFailure::Params p = crackingBone();
  p.crack_closure = false;
  ElasticFailure::History h;
  h.failed = true;
  Voigt6 s{};
  for (int i = 0; i < 100; ++i) uniaxialPointUpdate<ElasticFailure>(p, h, s, -1.0, 0.0, 0.0, 1e-6);
  EXPECT_EQ(s[0], 0.0);
}

// ---- one beam element ------------------------------------------------------------------------

/// A hollow elliptic rib-like section: a = 7 mm, b = 3 mm, wall similar (a_i/a = b_i/b = 0.8),
/// 3 × 8 points (the rib sections' default layout, models/thorax ribSection).
BeamSection hollowEllipse() { return ellipticSection(0.007, 0.003, 0.0056, 0.0024, 3, 8, "hollow"); }

struct KernelStep {
  double f[6] = {}, m[6] = {};
  bool allFailed = false;
};

/// One step of one element (0,0,0)–(L,0,0), e₂ = y, from the straight state with the given
/// velocities v (6) and angular velocities w (6); every section point failed before the step
/// with crack strain g0 (`cracked`), or intact.
KernelStep kernelStep(const BeamSection& sec, double L, const double* v, const double* w, double dt,
                      bool cracked, double g0 = 0.0) {
  std::vector<ElasticFailure::History> h(2 * sec.size());
  for (auto& hh : h) {
    hh.failed = cracked;
    hh.crack_strain = g0;
  }
  KernelStep r;
  test::beamStepFromStraight<ElasticFailure>(crackingBone(), h, sec, L, v, w, dt, r.f, r.m, r.allFailed);
  return r;
}

TEST(CrackClosure, CrackedSectionInBendingCarriesTheCompressedHalfOnly) {
  // Pure bending rate θ̇_z1 = −ω, θ̇_z2 = +ω: κ_z = 2ω dt / L over the element (beam2_bs.h
  // κ̇_z(ξ) = [(6ξ − 4)θ̇_z1 + (6ξ − 2)θ̇_z2]/l), fibre strain ε = −y κ. Every point cracked at
  // g = 0 (a crack that closes in the reference state). Expected from the section points:
  //   M_z = Σ w y σ = −E κ Σ_{yκ>0} w y² = −E κ I_z / 2 (the points are symmetric in y, so each
  //   half holds I_z/2; I_z = π(a³b − a_i³b_i)/4, which the 3 × 8 rule integrates exactly,
  //   BeamSection.CircleAndTubeAndEllipseAreExact), against −E κ I_z intact;
  //   N = Σ w σ = −E κ S⁺, S⁺ = Σ_{y>0} w y (the compressed half's first moment: the neutral
  //   axis of a cracked section is not the centroid, so pure curvature also compresses it);
  // nodal loads (beam2_bs.h with M, N constant over both Gauss points): m₁ = M_z e₃,
  // m₂ = −M_z e₃, f₂ = N e₁ = −f₁.
  const BeamSection sec = hollowEllipse();
  const double E = crackingBone().youngs, L = 0.02, dt = 1e-7, omega = 0.5;
  const double Iz = M_PI * (std::pow(0.007, 3) * 0.003 - std::pow(0.0056, 3) * 0.0024) / 4;
  ASSERT_NEAR(sec.Iz, Iz, 1e-12 * Iz);
  double Splus = 0, IzPlus = 0;
  for (const SectionPoint& sp : sec.points)
    if (sp.y > 0) Splus += sp.w * sp.y, IzPlus += sp.w * sp.y * sp.y;
  ASSERT_NEAR(IzPlus, 0.5 * Iz, 1e-12 * Iz);
  for (double sign : {1.0, -1.0}) {  // bend both ways: the other half closes
    const double v[6] = {0, 0, 0, 0, 0, 0};
    const double w[6] = {0, 0, -sign * omega, 0, 0, sign * omega};
    const double kappa = 2 * sign * omega * dt / L;
    const KernelStep c = kernelStep(sec, L, v, w, dt, true);
    const KernelStep intact = kernelStep(sec, L, v, w, dt, false);
    const double Mz = -E * kappa * Iz / 2, N = -E * std::fabs(kappa) * Splus;
    EXPECT_NEAR(c.m[2], Mz, 1e-9 * std::fabs(Mz)) << "sign " << sign;
    EXPECT_NEAR(c.m[5], -Mz, 1e-9 * std::fabs(Mz));
    EXPECT_NEAR(c.f[3], N, 1e-9 * std::fabs(N));
    EXPECT_NEAR(c.f[0], -N, 1e-9 * std::fabs(N));
    EXPECT_NEAR(c.f[1], 0.0, 1e-9 * std::fabs(N));  // no shear force: M_z equal at both ends
    // Half the intact moment (intact: −E κ I_z, the lateral-constraint iteration to 1e-10).
    EXPECT_NEAR(c.m[2] / intact.m[2], 0.5, 1e-8);
    EXPECT_NEAR(intact.m[2], -E * kappa * Iz, 1e-8 * E * std::fabs(kappa) * Iz);
    EXPECT_TRUE(c.allFailed);
  }
  // The continuum half hollow ellipse has S⁺ = (2/3)(a²b − a_i²b_i); the 8-point angular rule
  // under-integrates |cos θ| (recorded, not asserted: the element uses its points).
  RecordProperty("S_plus_points_over_continuum",
                 std::to_string(Splus / (2.0 / 3.0 * (0.007 * 0.007 * 0.003 - 0.0056 * 0.0056 * 0.0024))));
}

TEST(CrackClosure, CrackedSectionCarriesFullEaInCompressionAndNothingInTension) {
  // Axial rate ±u/L on every cracked point (g = 0): compression N = −E A u dt / L (the closed
  // crack as stiff as the intact bar, A = π(ab − a_i b_i)), tension 0; twist carries no torque
  // (frictionless faces). A crack opened by g0 = 1e-3 stays open under a compression smaller
  // than g0 (N = 0).
  const BeamSection sec = hollowEllipse();
  const double E = crackingBone().youngs, L = 0.02, dt = 1e-7, u = 0.2;
  const double A = M_PI * (0.007 * 0.003 - 0.0056 * 0.0024);
  ASSERT_NEAR(sec.area, A, 1e-12 * A);
  const double w0[6] = {0, 0, 0, 0, 0, 0};
  const double vc[6] = {0, 0, 0, -u, 0, 0}, vt[6] = {0, 0, 0, u, 0, 0};
  const KernelStep comp = kernelStep(sec, L, vc, w0, dt, true);
  // Strain of the step: the rate over the mid-step length, e₁·Δv / l^{n−½} (beam2_bs.h).
  const double N = -E * A * u * dt / (L - 0.5 * u * dt);
  EXPECT_NEAR(comp.f[3], N, 1e-9 * std::fabs(N));
  EXPECT_NEAR(comp.f[0], -N, 1e-9 * std::fabs(N));
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(comp.m[i], 0.0, 1e-9 * std::fabs(N) * 0.007) << i;
  const KernelStep tens = kernelStep(sec, L, vt, w0, dt, true);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(tens.f[i], 0.0) << i;
    EXPECT_EQ(tens.m[i], 0.0) << i;
  }
  const double wt[6] = {0, 0, 0, 50.0, 0, 0};  // twist rate 50 rad/s of node 2 about e₁
  const KernelStep twist = kernelStep(sec, L, w0, wt, dt, true);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(twist.m[i], 0.0) << i;
  // Opened crack: the compression strain u dt / L = 1e-6 < g0 = 1e-3.
  const KernelStep open = kernelStep(sec, L, vc, w0, dt, true, 1e-3);
  EXPECT_EQ(open.f[3], 0.0);
}

/// Mesh builder with one beam part "bar" of `p` and section `sec`; returns the part index.
int addBonePart(MeshBuilder& mb, const ElasticFailure::Params& p, const BeamSection& sec) {
  Part part;
  part.name = "bar";
  part.material = mb.addMaterial("rib", MaterialCardOf<ElasticFailure>{p});
  part.type = ElementType::kBeam2;
  part.section = mb.addBeamSection(sec);
  return mb.addPart(part);
}

// ---- dynamics: a Newton's-cradle bar ---------------------------------------------------------

struct CradleOutcome {
  double pLeft = 0, pRight = 0, p0 = 0, mHalf = 0, balanceError = 0, ke0 = 0;
  int eroded = 0;
};

/// A free bar of 21 beams along x (0.21 m, the rib bone, circular r = 5 mm); element 10 (the
/// middle one) cracked through before the start (every point failed, g = 0). The left half
/// (nodes 0..10) moves at v0 = 1 m/s towards the right half at rest; run for `t_end` at
/// 0.1 × the stable step.
CradleOutcome cradle(bool crackClosure, double t_end) {
  ElasticFailure::Params p = crackingBone();
  p.crack_closure = crackClosure;
  MeshBuilder mb;
  const int pi = addBonePart(mb, p, circularSection(0.005, 3, 8));
  const int n = 21;
  const std::vector<int> nodes = test::addBeamLine(mb, pi, {0, 0, 0}, {0.21, 0, 0}, n);
  const Mesh mesh = mb.build();
  SolverOptions opt;
  opt.dtSafety = 0.1;  // the impact excites the highest mode: KE measure error O((ω dt)²)
  ExplicitSolver solver(mesh, LoadCase{}, opt);
  State s = solver.initialState();
  const int np = mesh.blocks[0].pointsPerElement;
  auto& h = std::get<std::vector<ElasticFailure::History>>(s.blocks[0].history);
  for (int k = 0; k < np; ++k) {
    h[static_cast<std::size_t>(10 * np + k)].failed = true;
    h[static_cast<std::size_t>(10 * np + k)].crack_strain = 0.0;
  }
  CradleOutcome o;
  for (int i = 0; i <= 10; ++i) {
    const int nd = nodes[static_cast<std::size_t>(i)];
    s.v[3 * static_cast<std::size_t>(nd)] = 1.0;
    const double ke = 0.5 * mesh.mass[static_cast<std::size_t>(nd)];
    s.energy.kinetic += ke;
    s.energy.initial += ke;
    o.p0 += mesh.mass[static_cast<std::size_t>(nd)];
  }
  o.ke0 = s.energy.kinetic;
  o.mHalf = o.p0;
  solver.run(s, t_end);
  for (int i = 0; i <= n; ++i) {
    const int nd = nodes[static_cast<std::size_t>(i)];
    (i <= 10 ? o.pLeft : o.pRight) += mesh.mass[static_cast<std::size_t>(nd)] * s.v[3 * static_cast<std::size_t>(nd)];
  }
  o.balanceError = s.energy.balanceError();
  o.eroded = static_cast<int>(s.erodedCount);
  return o;
}

TEST(CrackClosure, CrackedBarTransmitsTheImpactLikeNewtonsCradle) {
  // Two equal elastic bars meeting at a closed crack: a compression wave crosses the crack as
  // if the bar were whole, reflects at the far free end as tension, and when it returns the
  // crack opens (it cannot carry tension): the continuum closed form (equal impedance and
  // length, Goldsmith, "Impact", 1960, §3.3) leaves the left half at rest and the right half
  // moving at v0 after the contact time 2 L_half / c (L_half = 0.105 m, c = √(E/ρ) = 3606 m/s:
  // 58 µs). Run to 3 L_half / c (87 µs, after the separation). Expected: total momentum
  // conserved (no external load), the right half carrying it; the cracked fibres store energy
  // only while compressed and give it back (no new point fails: the wave stress
  // ρ c v0 / 2 = 3.6 MPa is far below σ_f), so KE + internal = KE0 (the balance error of the
  // central-difference scheme). With erosion instead the cracked element goes at the first
  // step and the halves never touch: the right half stays at rest.
  const double c = std::sqrt(26e9 / 2000.0), tEnd = 3 * 0.105 / c;
  const CradleOutcome k = cradle(true, tEnd);
  EXPECT_EQ(k.eroded, 0) << "a cracked element carrying compression must not erode";
  EXPECT_NEAR(k.pLeft + k.pRight, k.p0, 1e-9 * k.p0);
  // Discrete chain of 11 lumped masses per half: the dispersed wave leaves part of the momentum
  // behind; the continuum value is p_right = p0, p_left = 0 (measured 0.974 p0). Bound: at
  // least 90 % transferred (with erosion: 0).
  EXPECT_GT(k.pRight, 0.9 * k.p0) << "left " << k.pLeft << ", right " << k.pRight;
  // Step 0.1 × the stable step (cradle()): the impact is a velocity jump that excites the
  // highest mode, whose central-difference kinetic-energy measure errs by O((ω dt)²) (at the
  // default 0.9 it swung by up to 2 % of KE0 in this bar). Measured 6e-5 KE0.
  EXPECT_LT(std::fabs(k.balanceError), 1e-3 * k.ke0) << "energy balance error " << k.balanceError << " J";
  RecordProperty("momentum_transferred", std::to_string(k.pRight / k.p0));
  const CradleOutcome e = cradle(false, tEnd);
  EXPECT_EQ(e.eroded, 1);
  EXPECT_NEAR(e.pRight, 0.0, 1e-12 * e.p0) << "with erosion the halves must not interact";
}

TEST(CrackClosure, CantileverCracksThroughWithoutErodingAndEnergyBalances) {
  // The cantilever of Beam.SectionFracturesThroughErodesAndEnergyBalances (root clamped, tip
  // driven sideways at 2 m/s and pulled at 0.05 m/s, 30 ms) with crack closure: the root
  // section's points all fail (the pull puts the whole section in tension at the end), yet no
  // element erodes, nothing is booked as "eroded", and the balance closes with the fracture
  // energy kept in the internal energy (dissipated, like plastic work).
  const BeamSection sec = circularSection(0.005, 3, 8);
  MeshBuilder mb;
  const int pi = addBonePart(mb, crackingBone(), sec);
  const std::vector<int> nodes = test::addBeamLine(mb, pi, {0, 0, 0}, {0.2, 0, 0}, 10);
  const Mesh mesh = mb.build();
  ExplicitSolver solver(mesh, test_rib::clampedRootDrivenTip(nodes.front(), nodes.back()));
  State s = solver.initialState();
  solver.run(s, 0.03);
  const int np = sec.size();
  const auto& h = std::get<std::vector<ElasticFailure::History>>(s.blocks[0].history);
  int rootFailed = 0;
  for (int k = 0; k < np; ++k) rootFailed += h[static_cast<std::size_t>(k)].failed ? 1 : 0;
  EXPECT_EQ(rootFailed, np) << "the root Gauss section should be through-cracked by 30 ms";
  EXPECT_EQ(s.erodedCount, 0);
  EXPECT_EQ(s.energy.eroded, 0.0);
  const double err = std::fabs(s.energy.balanceError());
  EXPECT_LT(err, 0.02 * s.energy.externalWork) << "balance error " << err << " J of work "
                                               << s.energy.externalWork << " J";
}

}  // namespace
}  // namespace costa::fe
