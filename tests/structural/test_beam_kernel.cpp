// Kernel-level tests of the 2-node co-rotational beam (deformable/elements/beam2_bs.h):
// linear stiffness against the closed-form Euler–Bernoulli element, rigid motion, the stable
// step against the element's own eigenvalues, and the sections' integrated properties.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <vector>

#include "deformable/elements/beam2_bs.h"
#include "deformable/materials/linear_elastic.h"
#include "tests/structural/structural_util.h"

namespace costa::fe {
namespace {

constexpr double kRho = 7850, kE = 210e9, kNu = 0.3;
const LinearElastic::Params kSteel{kRho, kE, kNu};

/// One element from (0,0,0) to (L,0,0), section y axis = global y, driven by one step of
/// duration dt with velocities v (6) and angular velocities w (6) from the straight, stress-free
/// state: returns f (6) and m (6) after the step.
struct OneStep {
  std::vector<double> f = std::vector<double>(6, 0.0), m = std::vector<double>(6, 0.0);
  double dtStable = 0, work = 0;
  bool failed = false;
};

OneStep stepOnce(const BeamSection& sec, double L, const double* v, const double* w, double dt) {
  std::vector<LinearElastic::History> h(2 * sec.size());
  OneStep r;
  bool allFailed = false;
  const ElementResult er = test::beamStepFromStraight<LinearElastic>(kSteel, h, sec, L, v, w, dt, r.f.data(),
                                                                     r.m.data(), allFailed);
  r.dtStable = er.stableDt;
  r.work = er.internalWork;
  r.failed = er.failed;
  return r;
}

/// Tangent stiffness (12×12: u1, u2 then θ1, θ2) by one tiny step per dof.
Eigen::MatrixXd tangent(const BeamSection& sec, double L) {
  Eigen::MatrixXd K(12, 12);
  const double dt = 1e-6, speed = 1e-3;  // displacement 1e-9 m, rotation 1e-9 rad
  for (int j = 0; j < 12; ++j) {
    double v[6] = {0, 0, 0, 0, 0, 0}, w[6] = {0, 0, 0, 0, 0, 0};
    (j < 6 ? v[j] : w[j - 6]) = speed;
    const OneStep r = stepOnce(sec, L, v, w, dt);
    for (int i = 0; i < 6; ++i) {
      K(i, j) = r.f[i] / (speed * dt);
      K(6 + i, j) = r.m[i] / (speed * dt);
    }
  }
  return K;
}

TEST(BeamSection, CircleAndTubeAndEllipseAreExact) {
  const double r = 0.01;
  const BeamSection c = circularSection(r);
  EXPECT_NEAR(c.area, M_PI * r * r, 1e-12 * c.area);
  EXPECT_NEAR(c.Iz, M_PI * std::pow(r, 4) / 4, 1e-12 * c.Iz);
  EXPECT_NEAR(c.Iy, M_PI * std::pow(r, 4) / 4, 1e-12 * c.Iy);
  EXPECT_NEAR(c.torsion, M_PI * std::pow(r, 4) / 2, 1e-12 * c.torsion);
  const BeamSection t = tubeSection(0.02, 0.015);
  EXPECT_NEAR(t.area, M_PI * (0.0004 - 0.000225), 1e-12);
  EXPECT_NEAR(t.Iz, M_PI * (std::pow(0.02, 4) - std::pow(0.015, 4)) / 4, 1e-12 * t.Iz);
  // Ellipse a = 8 mm (y), b = 4 mm (z): I_z = π a³ b/4, I_y = π a b³/4.
  const BeamSection e = ellipticSection(0.008, 0.004);
  EXPECT_NEAR(e.Iz, M_PI * std::pow(0.008, 3) * 0.004 / 4, 1e-12 * e.Iz);
  EXPECT_NEAR(e.Iy, M_PI * 0.008 * std::pow(0.004, 3) / 4, 1e-12 * e.Iy);
  // Hollow ellipse with a similar inner ellipse: differences of the solid values.
  const BeamSection he = ellipticSection(0.008, 0.004, 0.006, 0.003);
  EXPECT_NEAR(he.Iz, M_PI / 4 * (std::pow(0.008, 3) * 0.004 - std::pow(0.006, 3) * 0.003),
              1e-12 * he.Iz);
  EXPECT_THROW(ellipticSection(0.01, 0.01, 0.02, 0.0), InputError);
  EXPECT_THROW(genericSection({{0, 0, 1e-6}}, 1e-12), InputError);
}

TEST(BeamKernel, LinearStiffnessIsEulerBernoulli) {
  const double L = 0.1;
  const BeamSection sec = ellipticSection(0.006, 0.004, 0, 0, 3, 8);
  const Eigen::MatrixXd K = tangent(sec, L);
  const double EA = kE * sec.area, EIz = kE * sec.Iz, EIy = kE * sec.Iy;
  const double GJ = kE / (2 * (1 + kNu)) * sec.torsion;
  const double tol = 1e-4;
  // Axial: f_x2 = EA/L u_x2.
  EXPECT_NEAR(K(3, 3), EA / L, tol * EA / L);
  EXPECT_NEAR(K(0, 3), -EA / L, tol * EA / L);
  // Bending in x–y (about z): u_y2 → f_y2 = 12 EI_z/L³, m_z1 = m_z2 = −6 EI_z/L² ... (sign of
  // the standard element matrix, rotation positive about +z).
  EXPECT_NEAR(K(4, 4), 12 * EIz / std::pow(L, 3), tol * 12 * EIz / std::pow(L, 3));
  EXPECT_NEAR(K(6 + 2, 4), -6 * EIz / (L * L), tol * 6 * EIz / (L * L));
  EXPECT_NEAR(K(6 + 2, 6 + 2), 4 * EIz / L, tol * 4 * EIz / L);   // θz1 → m_z1
  EXPECT_NEAR(K(6 + 5, 6 + 2), 2 * EIz / L, tol * 2 * EIz / L);   // θz1 → m_z2
  // Bending in x–z (about y): u_z2 → f_z2 = 12 EI_y/L³; θy1 → m_y1 = 4 EI_y/L.
  EXPECT_NEAR(K(5, 5), 12 * EIy / std::pow(L, 3), tol * 12 * EIy / std::pow(L, 3));
  EXPECT_NEAR(K(6 + 1, 6 + 1), 4 * EIy / L, tol * 4 * EIy / L);
  EXPECT_NEAR(K(6 + 1, 5), 6 * EIy / (L * L), tol * 6 * EIy / (L * L));
  // Torsion: θx2 → m_x2 = GJ/L.
  EXPECT_NEAR(K(6 + 3, 6 + 3), GJ / L, tol * GJ / L);
  // Symmetric, and every row balances (Σ forces = 0).
  const double scale = K.cwiseAbs().maxCoeff();
  EXPECT_LT((K - K.transpose()).cwiseAbs().maxCoeff(), 1e-4 * scale);
  for (int j = 0; j < 12; ++j)
    for (int d = 0; d < 3; ++d) EXPECT_NEAR(K(d, j) + K(3 + d, j), 0.0, 1e-9 * scale);
}

TEST(BeamKernel, RigidMotionGivesNoForce) {
  // Rigid rotation about z at 50 rad/s plus a translation, one step of 1e-5 s from straight:
  // v = ω × x with the mid-step chord, ω at both nodes.
  const BeamSection sec = circularSection(0.005);
  const double L = 0.2, W = 50, dt = 1e-5;
  // x_{n} = R(ω dt) X + dt u, v = (x_n − X)/dt, so the chord keeps its length exactly.
  const double c = std::cos(W * dt), s = std::sin(W * dt);
  const double v[6] = {3, -2, 1, (c * L - L) / dt + 3, s * L / dt - 2, 1};
  // The nodal spin consistent with the step's rotation W dt (central difference: the Cayley
  // rate 2 tan(W dt/2)/dt).
  const double Wc = 2 * std::tan(0.5 * W * dt) / dt;
  const double w[6] = {0, 0, Wc, 0, 0, Wc};
  const OneStep r = stepOnce(sec, L, v, w, dt);
  // An elastic step of 1e-5 s against this motion's deformation would give forces of order
  // EA·(W dt) ≈ 1.6e5 N; require round-off.
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(r.f[i], 0.0, 1e-6) << i;
    EXPECT_NEAR(r.m[i], 0.0, 1e-9) << i;
  }
}

TEST(BeamKernel, StableStepMatchesElementEigenvalue) {
  for (const BeamSection& sec : {circularSection(0.01), ellipticSection(0.01, 0.004),
                                 tubeSection(0.02, 0.017)}) {
    for (double L : {0.01, 0.05, 0.5}) {
      const Eigen::MatrixXd K = tangent(sec, L);
      double m, J;
      beam2::lumpedMass(sec, kRho, L, m, J);
      Eigen::VectorXd invSqrtM(12);
      for (int i = 0; i < 12; ++i) invSqrtM(i) = 1.0 / std::sqrt(i < 6 ? m : J);
      const Eigen::MatrixXd Ks = 0.5 * (K + K.transpose());
      const Eigen::MatrixXd A = invSqrtM.asDiagonal() * Ks * invSqrtM.asDiagonal();
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(A);
      const double dtEigen = 2.0 / std::sqrt(eig.eigenvalues().maxCoeff());
      const double v[6] = {0, 0, 0, 0, 0, 0}, w[6] = {0, 0, 0, 0, 0, 0};
      const double dtKernel = stepOnce(sec, L, v, w, 0.0).dtStable;
      EXPECT_NEAR(dtKernel / dtEigen, 1.0, 0.01) << sec.name << " L=" << L;
      // Slender elements: the axial limit L/c, c = √(E/ρ), governs (LS-DYNA's beam formula).
      if (L / std::sqrt(sec.area) > 5) {
        EXPECT_NEAR(dtKernel, L / std::sqrt(kE / kRho), 1e-9 * dtKernel) << sec.name;
      }
    }
  }
}

}  // namespace
}  // namespace costa::fe
