// Dynamic verification: bar wave speed, cantilever bending frequency, energy conservation,
// hourglass share in bending, failure diagnosis and erosion, 1 vs 2 thread determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "fe_test_util.h"
#include "src/core/error.h"
#include "src/core/units.h"

namespace costa::fe {
namespace {

using test::makeBox;

// A bar along x with ν = 0 (no lateral coupling, so the dilatational and the bar speed are the
// same c = √(E/ρ)), struck at x = 0 by a step velocity v₀. The front (where the velocity
// reaches v₀/2) must pass x = L/2 at t = L/(2c) within 2 %, and the stress behind it must be
// σ = −ρ c v₀ (impedance) within 2 %. The energy balance (work of the driven face) holds.
TEST(BarWave, FrontArrivesAtBarSpeed) {
  const double L = 1.0, a = 0.01, rho = 7850, E = 210e9;
  const int nx = 200;
  test::Box box = makeBox(ElementType::kHex8OnePoint, {L, a, a}, nx, 1, 1, rho, E, 0.0);
  const double c = std::sqrt(E / rho), v0 = 1.0;
  LoadCase lc;
  const LoadCurve constant({0.0, 1.0}, {1.0, 1.0}, LoadCurve::Extrapolation::kConstant);
  for (int k = 0; k <= 1; ++k)
    for (int j = 0; j <= 1; ++j)
      lc.prescribed.push_back({box.grid.at(0, j, k), 0, PrescribedMotion::Kind::kVelocity,
                               constant, v0});
  ExplicitSolver solver(box.mesh, lc);
  State s = solver.initialState();
  const int probe = box.grid.at(nx / 2, 0, 0);
  double tPrev = 0, vPrev = 0, tArrive = -1;
  while (s.time < 0.8 * L / c) {
    solver.step(s);
    const double vNow = s.v[3 * probe];
    // v^{n+½} belongs to t^{n+½}; interpolate the crossing of v₀/2.
    const double tNow = s.time - 0.5 * s.dt;
    if (tArrive < 0 && vNow >= 0.5 * v0) tArrive = tPrev + (0.5 * v0 - vPrev) / (vNow - vPrev) * (tNow - tPrev);
    tPrev = tNow;
    vPrev = vNow;
  }
  const double expect = 0.5 * L / c;
  ASSERT_GT(tArrive, 0);
  std::printf("bar wave: front at L/2 after %.6g s, c-based %.6g s (%.3f %%)\n", tArrive, expect,
              100 * (tArrive - expect) / expect);
  EXPECT_NEAR(tArrive, expect, 0.02 * expect);
  // Stress behind the front (element at L/4): σxx = −ρ c v₀.
  const double sxx = s.blocks[0].stress[nx / 4][0];
  EXPECT_NEAR(sxx, -rho * c * v0, 0.02 * rho * c * v0);
  EXPECT_LT(s.energy.errorFraction(), 0.01) << "balance error " << s.energy.balanceError();
}

struct Cantilever {
  double L = 0.5, h = 0.025, b = 0.025, rho = 7850, E = 210e9;
  int nx = 60, ny = 1, nz = 6;  // 6 elements through the depth, aspect 2 along the beam
  /// Euler–Bernoulli first frequency f₁ = (β₁L)²/(2π L²) √(EI/(ρA)), β₁L = 1.8751 [Hz].
  double eulerBernoulli() const {
    const double I = b * h * h * h / 12, A = b * h;
    return 1.87510407 * 1.87510407 / (2 * units::kPi * L * L) * std::sqrt(E * I / (rho * A));
  }
};

struct VibrationResult {
  double frequency = 0;       // [Hz]
  double hourglassShare = 0;  // hourglass energy / peak internal energy
};

/// Clamped at x = 0, started with the Euler–Bernoulli first mode as velocity
///   v_z = v₀ φ(x),  φ = cosh βx − cos βx − σ (sinh βx − sin βx),  βL = 1.8751, σ = 0.734096,
/// free
/// vibration; the frequency from the zero crossings of the tip's u_z over one period. ν = 0,
/// for which LS-DYNA's length V/A_max is provably stable (hex8_geometry.h), to save steps.
VibrationResult vibrateCantilever(const Cantilever& cb, ElementType type, HourglassForm hg,
                                  double qhg) {
  test::Box box = makeBox(type, {cb.L, cb.b, cb.h}, cb.nx, cb.ny, cb.nz, cb.rho, cb.E, 0.0, hg, qhg);
  LoadCase lc;
  for (int k = 0; k <= cb.nz; ++k)
    for (int j = 0; j <= cb.ny; ++j) lc.fixed.push_back({box.grid.at(0, j, k), -1});
  const double v0 = 0.1;
  for (int i = 0; i < box.mesh.nodeCount(); ++i) {
    const double bx = 1.87510407 * box.mesh.X[3 * i] / cb.L, sigma = 0.7340955;
    const double phi = std::cosh(bx) - std::cos(bx) - sigma * (std::sinh(bx) - std::sin(bx));
    lc.initialVelocity.push_back({i, {0, 0, 0.5 * v0 * phi}});
  }
  SolverOptions opt;
  opt.hexFaceAreaLength = true;
  ExplicitSolver solver(box.mesh, lc, opt);
  State s = solver.initialState();
  const int tip = box.grid.at(cb.nx, 0, cb.nz);
  const double period = 1.0 / cb.eulerBernoulli();
  std::vector<double> crossings;
  // Tip displacement u_z (smoother than the velocity, which carries the higher modes).
  const double z0 = box.mesh.X[3 * tip + 2];
  double prev = 1e-30, tPrev = 0, ieMax = 0;
  while (s.time < 2 * period && crossings.size() < 3) {
    solver.step(s);
    const double now = s.x[3 * tip + 2] - z0, tNow = s.time;
    if ((prev < 0) != (now < 0)) crossings.push_back(tPrev + (0 - prev) / (now - prev) * (tNow - tPrev));
    prev = now;
    tPrev = tNow;
    ieMax = std::max(ieMax, s.energy.internal);
  }
  VibrationResult r;
  if (crossings.size() == 3) r.frequency = 1.0 / (crossings[2] - crossings[0]);
  r.hourglassShare = s.energy.hourglass / ieMax;
  return r;
}

// Euler–Bernoulli within 3 % with the one-point hex at the default hourglass setting (viscous,
// 0.1), 6 elements through the depth (piecewise-constant stress through the depth: EI × (1 −
// 1/n²), about −1.4 % in frequency); its hourglass energy stays under 5 % of the internal
// energy in this bending vibration.
TEST(Cantilever, FirstBendingFrequencyMatchesEulerBernoulli) {
  const Cantilever cb;
  const double fEB = cb.eulerBernoulli();
  const VibrationResult one = vibrateCantilever(cb, ElementType::kHex8OnePoint,
                                                HourglassForm::kViscous, Part{}.hourglassCoefficient);
  std::printf("cantilever %dx%dx%d: Euler-Bernoulli %.3f Hz; hex8_1pt viscous 0.1 %.3f Hz "
              "(%+.2f %%), hourglass energy %.2f %% of peak internal\n",
              cb.nx, cb.ny, cb.nz, fEB, one.frequency, 100 * (one.frequency / fEB - 1),
              100 * one.hourglassShare);
  EXPECT_NEAR(one.frequency, fEB, 0.03 * fEB);
  EXPECT_LT(one.hourglassShare, 0.05);
}

// (label long) The other solid formulations on the same cantilever, for the record: the
// selectively reduced hex shear-locks in bending (stiffer than the uniform-strain hex), and the
// stiffness hourglass form adds bending stiffness.
TEST(CantileverLong, ElementComparison) {
  const Cantilever cb;
  const double fEB = cb.eulerBernoulli();
  const VibrationResult one =
      vibrateCantilever(cb, ElementType::kHex8OnePoint, HourglassForm::kViscous, 0.1);
  const VibrationResult sri =
      vibrateCantilever(cb, ElementType::kHex8Selective, HourglassForm::kViscous, 0.0);
  const VibrationResult stiff =
      vibrateCantilever(cb, ElementType::kHex8OnePoint, HourglassForm::kStiffness, 0.1);
  std::printf("cantilever %dx%dx%d: Euler-Bernoulli %.3f Hz; hex8_1pt viscous 0.1 %+.2f %%; "
              "hex8_sri %+.2f %%; hex8_1pt stiffness 0.1 %+.2f %%\n",
              cb.nx, cb.ny, cb.nz, fEB, 100 * (one.frequency / fEB - 1),
              100 * (sri.frequency / fEB - 1), 100 * (stiff.frequency / fEB - 1));
  EXPECT_GT(sri.frequency, one.frequency);
  EXPECT_GT(stiff.frequency, one.frequency);
}

// An undamped block (no bulk viscosity, no hourglass modes), clamped at its base and started
// with a shear velocity profile: kinetic + internal energy stays within 0.5 % of the initial
// energy over 10 periods of its fundamental.
TEST(EnergyConservation, UndampedVibratingBlockDriftsLessThanHalfPercent) {
  const double H = 0.1, rho = 1000, E = 1e7, nu = 0.3;
  test::Box box = makeBox(ElementType::kHex8Selective, {0.05, 0.05, H}, 3, 3, 6, rho, E, nu,
                          HourglassForm::kViscous, 0.0, 0.0, 0.0);
  LoadCase lc;
  for (int j = 0; j <= 3; ++j)
    for (int i = 0; i <= 3; ++i) lc.fixed.push_back({box.grid.at(i, j, 0), -1});
  for (int n = 0; n < box.mesh.nodeCount(); ++n) {
    const double z = box.mesh.X[3 * n + 2] / H;
    lc.initialVelocity.push_back({n, {0.05 * std::sin(0.5 * units::kPi * z), 0, 0}});
  }
  ExplicitSolver solver(box.mesh, lc);
  State s = solver.initialState();
  const double E0 = s.energy.initial;
  // Fundamental of the clamped block (bending-shear); estimate the period from the tip velocity.
  const int tip = box.grid.at(3, 3, 6);
  std::vector<double> crossings;
  double prev = s.v[3 * tip], worst = 0;
  while (crossings.size() < 11 && s.steps < 400000) {
    solver.step(s);
    const double now = s.v[3 * tip];
    if (prev < 0 && now >= 0) crossings.push_back(s.time);
    prev = now;
    const double total = s.energy.kinetic + s.energy.internal + s.energy.hourglass + s.energy.damping;
    if (s.steps > 2) worst = std::max(worst, std::fabs(total - E0) / E0);
  }
  ASSERT_EQ(crossings.size(), 11u) << "block did not vibrate";
  std::printf("vibrating block: %ld steps over 10 periods, max |E - E0|/E0 = %.3g %%\n", s.steps,
              100 * worst);
  EXPECT_LT(worst, 0.005);
  EXPECT_LT(s.energy.errorFraction(), 0.005);
}

// An element crushed at 2000 m/s inverts: the run stops with a diagnosis naming time, part and
// element; with erosion on, the element is eroded, counted, and its energy moves to "eroded".
TEST(Failure, InvertedElementStopsOrErodes) {
  test::Box box = makeBox(ElementType::kHex8OnePoint, {0.01, 0.01, 0.01}, 1, 1, 1, 1000, 1e6, 0.3,
                              HourglassForm::kViscous, 0.1, 0.0, 0.0);
  LoadCase lc;
  for (int j = 0; j <= 1; ++j)
    for (int i = 0; i <= 1; ++i) {
      lc.fixed.push_back({box.grid.at(i, j, 0), -1});
      lc.initialVelocity.push_back({box.grid.at(i, j, 1), {0, 0, -2000.0}});
    }
  {
    ExplicitSolver solver(box.mesh, lc);
    State s = solver.initialState();
    try {
      for (int n = 0; n < 100; ++n) solver.step(s);
      FAIL() << "no failure detected";
    } catch (const SimulationError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("t = "), std::string::npos) << what;
      EXPECT_NE(what.find("part 'box' element 1"), std::string::npos) << what;
      EXPECT_NE(what.find("volume non-positive"), std::string::npos) << what;
    }
  }
  {
    SolverOptions opt;
    opt.erodeFailedElements = true;
    opt.dtMax = 1e-7;  // nothing left to set the step once the element is gone
    ExplicitSolver solver(box.mesh, lc, opt);
    State s = solver.initialState();
    for (int n = 0; n < 20000 && s.erodedCount == 0; ++n) solver.step(s);
    EXPECT_EQ(s.erodedCount, 1);
    EXPECT_EQ(s.blocks[0].status[0], 1);
    EXPECT_GT(s.energy.eroded, 0.0);
    EXPECT_EQ(s.energy.internal, 0.0);
    for (int n = 0; n < 10; ++n) solver.step(s);  // nodes fly on freely
  }
}

// Part-restricted erosion (SolverOptions::erodeInvertedParts; LS-DYNA *CONTROL_TIMESTEP ERODE
// limited to parts): two separate one-hex parts A and B, A crushed at 2000 m/s until it inverts.
// With A listed its element erodes (counted for A in State::erodedInvertedPerPart, energy to
// "eroded") and the run goes on; with only B listed the inversion of A's element stops the run
// with the SimulationError naming time, part and element; a part index out of range is an
// InputError.
TEST(Failure, PartRestrictedErosionOfInvertedElements) {
  // As the one-part test above (ρ 1000 kg/m³, E 1 MPa, no bulk viscosity), two parts.
  struct {
    Mesh mesh;
    int A = 0, B = 1;
    StructuredBlock ga;
  } tb;
  {
    MeshBuilder b;
    const int mat = b.addMaterial("soft", test::elastic(1000, 1e6, 0.3));
    for (const char* name : {"A", "B"}) {
      Part p = test_mesh::part(name, mat, ElementType::kHex8OnePoint);
      p.bulkViscosityLinear = p.bulkViscosityQuadratic = 0.0;
      (std::string(name) == "A" ? tb.A : tb.B) = b.addPart(p);
    }
    tb.ga = addBoxMesh(b, tb.A, ElementType::kHex8OnePoint, {0, 0, 0}, {0.01, 0.01, 0.01}, 1, 1, 1);
    addBoxMesh(b, tb.B, ElementType::kHex8OnePoint, {0.05, 0, 0}, {0.01, 0.01, 0.01}, 1, 1, 1);
    tb.mesh = b.build();
  }
  LoadCase lc;
  for (int j = 0; j <= 1; ++j)
    for (int i = 0; i <= 1; ++i) {
      lc.fixed.push_back({tb.ga.at(i, j, 0), -1});
      lc.initialVelocity.push_back({tb.ga.at(i, j, 1), {0, 0, -2000.0}});
    }
  {
    SolverOptions opt;
    opt.erodeInvertedParts = {tb.A};
    opt.dtMax = 1e-7;
    ExplicitSolver solver(tb.mesh, lc, opt);
    State s = solver.initialState();
    for (int n = 0; n < 20000 && s.erodedCount == 0; ++n) solver.step(s);
    ASSERT_EQ(s.erodedCount, 1);
    EXPECT_EQ(s.erodedInvertedPerPart[tb.A], 1);
    EXPECT_EQ(s.erodedInvertedPerPart[tb.B], 0);
    EXPECT_EQ(s.blocks[0].status[0], 1);
    EXPECT_EQ(s.blocks[1].status[0], 0);
    EXPECT_GT(s.energy.eroded, 0.0);
    const double t_eroded = s.time;
    for (int n = 0; n < 50; ++n) solver.step(s);  // the run goes on
    EXPECT_GT(s.time, t_eroded);
  }
  {
    SolverOptions opt;
    opt.erodeInvertedParts = {tb.B};  // the other part: A's inversion still stops the run
    ExplicitSolver solver(tb.mesh, lc, opt);
    State s = solver.initialState();
    try {
      for (int n = 0; n < 20000; ++n) solver.step(s);
      FAIL() << "no failure detected";
    } catch (const SimulationError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("t = "), std::string::npos) << what;
      EXPECT_NE(what.find("part 'A' element 1"), std::string::npos) << what;
      EXPECT_NE(what.find("volume non-positive"), std::string::npos) << what;
      EXPECT_NE(what.find("erodeInvertedParts"), std::string::npos) << what;
    }
    EXPECT_EQ(s.erodedCount, 0);
  }
  {
    SolverOptions opt;
    opt.erodeInvertedParts = {2};
    EXPECT_THROW(ExplicitSolver(tb.mesh, lc, opt), InputError);
  }
}

// A bar of the rib material (elastic, failure at σ₁ ≥ SIGF) pulled at one end: once the stress
// reaches SIGF the element erodes (counted), its strain energy moves to "eroded", and the
// energy balance still closes.
TEST(Failure, MaterialFailureErodesAndKeepsTheBalance) {
  MeshBuilder b;
  const int mat = b.addMaterial(
      "rib", solidMaterial(makeMaterial("elastic_rate_failure",
                                        {{"RO", 2000}, {"E", 26e9}, {"PR", 0.0}, {"SIGF", 100e6},
                                         {"C", 0.0}, {"P", 1.0}},
                                        "test")));
  const int part = b.addPart(test_mesh::part("rib", mat));
  const StructuredBlock g = addBoxMesh(b, part, ElementType::kHex8OnePoint, {0, 0, 0},
                                       {0.04, 0.01, 0.01}, 4, 1, 1);
  const Mesh mesh = b.build();
  LoadCase lc;
  const LoadCurve ramp({0.0, 1e-4, 1.0}, {0.0, 1.0, 1.0}, LoadCurve::Extrapolation::kConstant);
  for (int k = 0; k <= 1; ++k)
    for (int j = 0; j <= 1; ++j) {
      lc.fixed.push_back({g.at(0, j, k), -1});
      lc.prescribed.push_back({g.at(4, j, k), 0, PrescribedMotion::Kind::kVelocity, ramp, 2.0});
    }
  ExplicitSolver solver(mesh, lc);
  State s = solver.initialState();
  double peak = 0;
  while (s.erodedCount == 0 && s.time < 2e-3) {
    solver.step(s);
    for (const Voigt6& sp : s.blocks[0].stress) peak = std::max(peak, sp[0]);
  }
  ASSERT_GE(s.erodedCount, 1);
  EXPECT_GT(peak, 95e6);
  EXPECT_LT(peak, 115e6);
  EXPECT_GT(s.energy.eroded, 0.0);
  for (int n = 0; n < 200; ++n) solver.step(s);
  EXPECT_LT(s.energy.errorFraction(), 0.02) << "balance error " << s.energy.balanceError()
                                            << " J, eroded " << s.energy.eroded << " J";
}

// A NaN in the loads stops the run naming a node.
TEST(Failure, NaNStopsTheRun) {
  test::Box box = makeBox(ElementType::kHex8OnePoint, {0.01, 0.01, 0.01}, 1, 1, 1);
  LoadCase lc;
  lc.gravity = {0, 0, std::nan("")};
  ExplicitSolver solver(box.mesh, lc);
  State s = solver.initialState();
  EXPECT_THROW(solver.step(s), SimulationError);
}

// The same impact with 1 and 2 threads gives bitwise identical positions, velocities, stresses
// and energies (coloured assembly, fixed-chunk reductions).
TEST(Determinism, OneAndTwoThreadsBitwiseIdentical) {
  for (HourglassForm hg : {HourglassForm::kStiffness, HourglassForm::kViscous}) {
  SCOPED_TRACE(hg == HourglassForm::kViscous ? "viscous" : "stiffness");
  auto run = [hg](int threads) {
    test::Box box = makeBox(ElementType::kHex8OnePoint, {0.2, 0.1, 0.1}, 24, 12, 12, 1000, 1e7,
                            0.45, hg, 0.1);
    LoadCase lc;
    for (int k = 0; k <= 12; ++k)
      for (int j = 0; j <= 12; ++j) lc.fixed.push_back({box.grid.at(0, j, k), -1});
    for (int k = 0; k <= 12; ++k)
      for (int j = 0; j <= 12; ++j)
        lc.initialVelocity.push_back({box.grid.at(24, j, k), {-5.0, 1.0 * j, 0.5 * k}});
    SolverOptions opt;
    opt.threads = threads;
    ExplicitSolver solver(box.mesh, lc, opt);
    State s = solver.initialState();
    for (int n = 0; n < 150; ++n) solver.step(s);
    return s;
  };
  const State a = run(1), b = run(2);
  ASSERT_EQ(a.x.size(), b.x.size());
  EXPECT_EQ(0, std::memcmp(a.x.data(), b.x.data(), a.x.size() * sizeof(double)));
  EXPECT_EQ(0, std::memcmp(a.v.data(), b.v.data(), a.v.size() * sizeof(double)));
  EXPECT_EQ(0, std::memcmp(a.blocks[0].stress.data(), b.blocks[0].stress.data(),
                           a.blocks[0].stress.size() * sizeof(Voigt6)));
  EXPECT_EQ(a.energy.internal, b.energy.internal);
  EXPECT_EQ(a.energy.kinetic, b.energy.kinetic);
  EXPECT_EQ(a.energy.hourglass, b.energy.hourglass);
  EXPECT_EQ(a.dt, b.dt);
  EXPECT_GT(a.energy.internal, 0.0);
  }
}

}  // namespace
}  // namespace costa::fe
