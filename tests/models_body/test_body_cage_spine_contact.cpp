// The cage–spine contact of the hybrid body (BodyOptions::cage_spine_contact, models/body
// cage_spine_contact.h): the deformable cage's inner surface against one rigid rounded cylinder
// per thoracic vertebra, fixed in the vertebra's link.
//   * wiring: only with the option; one contact per T1..T12 on its own link, the primitive of
//     the anatomy (radius = half body depth + half sternum thickness, disc centre to disc
//     centre), no slave tied or starting inside, the sternum among the slaves;
//   * closed form: a node pressed δ into a vertebra primitive gets F = k δ n, k = SOFSCL m/dt₀²,
//     along the outward normal, and the vertebra's body the opposite impulse;
//   * bounce: an elastic block thrown at a vertebra primitive on a free body rebounds without
//     energy created (ζ = 0: conserved; the body's ζ: only dissipated);
//   * quiet: the body with the contact on, 2 ms under gravity, stays quiet and nothing touches.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <set>
#include <string>

#include "body_test_util.h"
#include "models/body/cage_spine_contact.h"
#include "models/body/hybrid_body.h"
#include "models/skeleton/anatomy.h"
#include "tests/couplings/coupling_test_util.h"

using namespace costa;
using namespace costa::models;

namespace {

HybridBody thoraxBody(bool cage, const std::string& dir) {
  BodyOptions o;
  o.deformable = {"thorax"};
  o.cage_spine_contact = cage;
  return buildHybridBody(o, body_test::tempDir(dir));
}

Vec3 at(const std::vector<double>& x, int n) { return Vec3(x[3 * n], x[3 * n + 1], x[3 * n + 2]); }

const VertebralBodyPrimitive& t7Primitive() {
  static const std::vector<VertebralBodyPrimitive> kP =
      thoracicVertebralBodyPrimitives(male50Anatomy(), 0.5 * male50Anatomy().sternum_thickness_m);
  return kP[6];
}

}  // namespace

TEST(CageSpineContact, PrimitivesFollowTheAnatomy) {
  const Anatomy a = male50Anatomy();
  const auto p = thoracicVertebralBodyPrimitives(a, 0.0055);
  ASSERT_EQ(p.size(), 12u);
  for (int t = 1; t <= 12; ++t) {
    const auto& q = p[static_cast<std::size_t>(t - 1)];
    const int i = a.vertebraIndex("T" + std::to_string(t));
    EXPECT_EQ(q.vertebra, "T" + std::to_string(t));
    EXPECT_EQ(q.shape.type, couplings::PrimitiveType::kCylinder);
    EXPECT_NEAR(q.shape.radius_m, 0.5 * a.vertebra_depth_m[i] + 0.0055, 1e-15);
    // Disc centre to disc centre: the cylinders abut (T1 from C7/T1, T12 to T12/L1).
    const Vec3 z = q.X_GO.R_GB.col(2);
    EXPECT_LT((q.X_GO.p_GB + q.shape.half_length_m * z - a.disc_centre_G[i - 1]).norm(), 1e-12);
    EXPECT_LT((q.X_GO.p_GB - q.shape.half_length_m * z - a.disc_centre_G[i]).norm(), 1e-12);
    // x_O anterior, orthonormal frame.
    EXPECT_GT(q.X_GO.R_GB.col(0).x(), 0.9);
    EXPECT_LT((q.X_GO.R_GB.transpose() * q.X_GO.R_GB - rigid::Mat33::Identity()).norm(), 1e-12);
    // The vertebral body's centre lies on the primitive's axis (within 1 mm: the kyphotic arc
    // between the disc centres), so the anterior surface is half the body depth in front of it.
    const Vec3 y = q.X_GO.R_GB.transpose() * (a.vertebra_centre_G[i] - q.X_GO.p_GB);
    EXPECT_LT(std::hypot(y.x(), y.y()), 1e-3) << q.vertebra;
    EXPECT_LT(std::abs(y.z()), 0.5 * a.vertebra_height_m[i]) << q.vertebra;
  }
}

TEST(CageSpineContact, WiredOnlyWithTheOptionOnEachThoracicVertebraNoSlaveTiedOrInside) {
  if (!defaultSegmentBuilders().count("thorax")) GTEST_SKIP() << "no deformable thorax";
  {
    const HybridBody off = thoraxBody(false, "cage_off");
    for (const auto& c : off.rigid_contacts) EXPECT_EQ(c.name.find("cage_spine"), std::string::npos) << c.name;
  }
  const HybridBody b = thoraxBody(true, "cage_on");
  const auto prims = thoracicVertebralBodyPrimitives(male50Anatomy(), 0.5 * male50Anatomy().sternum_thickness_m);
  std::set<int> tied;
  for (const auto& t : b.tied) tied.insert(t.nodes.begin(), t.nodes.end());
  const std::vector<int>& sternum = b.node_sets.at("sternum");
  int found = 0;
  for (const auto& q : prims) {
    const couplings::RigidContactSpec* c = nullptr;
    for (const auto& rc : b.rigid_contacts)
      if (rc.name == "cage_spine_" + q.vertebra) c = &rc;
    ASSERT_NE(c, nullptr) << q.vertebra;
    ++found;
    EXPECT_EQ(c->segment, b.linkIndex(q.vertebra));
    EXPECT_EQ(c->soft_scale, kCageSpineSoftScale);
    EXPECT_EQ(c->damping_ratio, kCageSpineDampingRatio);
    EXPECT_EQ(c->mu_static, 0.0);
    EXPECT_GT(c->nodes.size(), 100u);
    // The primitive at the posed skeleton: every slave outside, none tied.
    const rigid::Pose X = b.skeleton->pose(c->segment);
    const rigid::Mat33 R_GO = X.R_GB * c->X_BO.R_GB;
    const Vec3 p_GO = X.p_GB + X.R_GB * c->X_BO.p_GB;
    for (int n : c->nodes) {
      EXPECT_FALSE(tied.count(n)) << c->name << " node " << n;
      EXPECT_EQ(couplings::penetration(c->primitive, R_GO.transpose() * (at(b.mesh.X, n) - p_GO)).depth_m, 0.0)
          << c->name << " node " << n;
    }
    // Every sternum node not tied is a slave.
    const std::set<int> slaves(c->nodes.begin(), c->nodes.end());
    for (int n : sternum)
      if (!tied.count(n)) {
        EXPECT_TRUE(slaves.count(n)) << c->name << " sternum node " << n;
      }
  }
  EXPECT_EQ(found, 12);
  // The sternum starts in front of the spine: per vertebra, the smallest radial gap of a sternum
  // node at its level (|z_O| ≤ H) to the inflated primitive, i.e. the sternum's posterior
  // surface to the vertebral body's anterior surface (printed for the README's measurement).
  double gap = 1e9;
  for (const auto& rc : b.rigid_contacts) {
    if (rc.name.find("cage_spine_") != 0) continue;
    const rigid::Pose X = b.skeleton->pose(rc.segment);
    const Vec3 p_GO = X.p_GB + X.R_GB * rc.X_BO.p_GB;
    const rigid::Mat33 R_GO = X.R_GB * rc.X_BO.R_GB;
    double g = 1e9;
    for (int n : sternum) {
      const Vec3 y = R_GO.transpose() * (at(b.mesh.X, n) - p_GO);
      if (std::abs(y.z()) <= rc.primitive.half_length_m) g = std::min(g, std::hypot(y.x(), y.y()) - rc.primitive.radius_m);
    }
    if (g < 1e9) std::printf("[cage spine] %s: sternum posterior surface to vertebral body %.1f mm\n", rc.name.c_str(), 1e3 * g);
    gap = std::min(gap, g);
  }
  EXPECT_GT(gap, 0.04);  // > 40 mm everywhere: the mediastinum lies between
  // The nearest slave of each primitive (any group): the costovertebral region lies close.
  for (const auto& rc : b.rigid_contacts) {
    if (rc.name.find("cage_spine_") != 0) continue;
    const rigid::Pose X = b.skeleton->pose(rc.segment);
    const Vec3 p_GO = X.p_GB + X.R_GB * rc.X_BO.p_GB;
    const rigid::Mat33 R_GO = X.R_GB * rc.X_BO.R_GB;
    double g = 1e9;
    int node = -1;
    for (int n : rc.nodes) {
      const Vec3 y = R_GO.transpose() * (at(b.mesh.X, n) - p_GO);
      const double dz = std::max(0.0, std::abs(y.z()) - rc.primitive.half_length_m);
      const double dr = std::max(0.0, std::hypot(y.x(), y.y()) - rc.primitive.radius_m);
      if (std::hypot(dz, dr) < g) {
        g = std::hypot(dz, dr);
        node = n;
      }
    }
    std::string parts;
    for (const auto& blk : b.mesh.blocks)
      for (int v : blk.conn)
        if (v == node) {
          if (parts.find(b.mesh.parts[blk.part].name) == std::string::npos) parts += b.mesh.parts[blk.part].name + " ";
          break;
        }
    const Vec3 y = R_GO.transpose() * (at(b.mesh.X, node) - p_GO);
    std::printf("[cage spine] %s: %zu slaves, nearest node %d (%s) %.1f mm away, at (%.0f, %.0f, %.0f) mm in O\n",
                rc.name.c_str(), rc.nodes.size(), node, parts.c_str(), 1e3 * g, 1e3 * y.x(), 1e3 * y.y(), 1e3 * y.z());
  }
}

namespace {

// The cage-spine contact of the body on the T7 primitive, on body 0 of a one-body skeleton, with
// every node of `mesh` a slave (models/body/cage_spine_contact.h's penalty and damping).
couplings::RigidContactSpec t7Contact(const fe::Mesh& mesh, double damping_ratio) {
  couplings::RigidContactSpec c;
  c.name = "cage_spine_T7";
  c.segment = 0;
  c.primitive = t7Primitive().shape;
  c.soft_scale = kCageSpineSoftScale;
  c.damping_ratio = damping_ratio;
  for (int i = 0; i < mesh.nodeCount(); ++i) c.nodes.push_back(i);
  return c;
}

}  // namespace

// One hex, at rest, its corner node pressed δ = 0.5 mm radially into the T7 primitive (axis along
// z here: the body's frame O is placed on the free body's origin, identity); only that node
// inside. After one step (no gravity, the hex undeformed: no internal force):
//   F = k δ n, k = SOFSCL·m/dt₀², n = +x (the outward radial normal at the node);
//   the node's momentum m v = F·dt_avg, the body's M v_B = −F·dt_avg (dt_avg = dt₀/2 on the
//   first step, couplings/coupled_simulation.h), the interface force (on the master) −F.
TEST(CageSpineContact, NodePressedIntoAVertebraGetsThePenaltyForceAndTheVertebraTheReaction) {
  const VertebralBodyPrimitive& q = t7Primitive();
  const double R = q.shape.radius_m, H = q.shape.half_length_m, delta = 0.5e-3, L = 0.010;
  ASSERT_GT(2 * L, H);  // the hex's top nodes lie above the cylinder
  const double M = 0.05;  // the free body [kg] (a mid-thoracic vertebra is ~ 40–60 g)
  rigid::Skeleton sk = couplings::test::oneBody("cage_t7", M, Vec3(1e-5, 1e-5, 1e-5), Vec3::Zero());
  fe::Mesh mesh = couplings::test::elasticBox({R - delta, 0.0, 0.0}, {L, L, 2 * L}, 1, 1, 1, 1000, 1e6, 0.3);
  const couplings::RigidContactSpec c = t7Contact(mesh, kCageSpineDampingRatio);
  int inside = -1, count = 0;
  for (int i = 0; i < mesh.nodeCount(); ++i)
    if (couplings::penetration(c.primitive, at(mesh.X, i)).depth_m > 0) {
      inside = i;
      ++count;
    }
  ASSERT_EQ(count, 1);
  EXPECT_NEAR(couplings::penetration(c.primitive, at(mesh.X, inside)).depth_m, delta, 1e-15);
  fe::LoadCase lc;
  fe::ExplicitSolver solver(mesh, lc);
  couplings::CoupledSimulation sim(solver, sk, solver.initialState(), {}, {c});
  sim.step();
  const double dt0 = sim.feState().dt;
  const double m = mesh.mass[inside];
  const double k = kCageSpineSoftScale * m / (dt0 * dt0);
  const Vec3 F = k * delta * Vec3::UnitX();
  const couplings::InterfaceResult& r = sim.interfaces()[0];
  EXPECT_EQ(r.active_nodes, 1);
  EXPECT_LT((r.force_N + F).norm(), 1e-9 * F.norm());
  const Vec3 pNode = m * at(sim.feState().v, inside);
  EXPECT_LT((pNode - 0.5 * dt0 * F).norm(), 1e-9 * F.norm() * dt0);
  const Vec3 pBody = sk.linearMomentum();
  EXPECT_LT((pBody + 0.5 * dt0 * F).norm(), 1e-9 * F.norm() * dt0);
  EXPECT_LT((pBody + pNode).norm(), 1e-9 * F.norm() * dt0);  // the pair exchanges momentum
  for (int i = 0; i < mesh.nodeCount(); ++i)
    if (i != inside) {
      EXPECT_EQ(at(sim.feState().v, i).norm(), 0.0) << i;
    }
}

namespace {

struct Bounce {
  double ke0 = 0, keEnd = 0, energyErrorMax = 0, energyErrorEnd = 0, contactWork = 0, dissipated = 0, elasticEnd = 0;
  double vBefore = 0, vAfter = 0;  ///< block centre velocity along x_O
  bool touched = false, separated = false;
};

// A 20 mm elastic cube (ρ 1000, E 5 MPa, 2×2×2 hexes) thrown at 2 m/s along −x onto the T7
// primitive on a free 0.05 kg body, no gravity, 4 ms.
Bounce bounce(double zeta) {
  const VertebralBodyPrimitive& q = t7Primitive();
  const double R = q.shape.radius_m, L = 0.020, gap = 0.5e-3, v0 = 2.0;
  rigid::Skeleton sk = couplings::test::oneBody("cage_bounce", 0.05, Vec3(1e-5, 1e-5, 1e-5), Vec3::Zero());
  fe::Mesh mesh = couplings::test::elasticBox({R + gap, -L / 2, -L / 2}, {L, L, L}, 2, 2, 2, 1000, 5e6, 0.3);
  fe::LoadCase lc;
  lc.initialVelocityAll = {-v0, 0, 0};
  fe::ExplicitSolver solver(mesh, lc);
  const couplings::RigidContactSpec c = t7Contact(mesh, zeta);
  couplings::CoupledSimulation sim(solver, sk, solver.initialState(), {}, {c});
  auto vx = [&]() {
    double p = 0, mm = 0;
    for (int i = 0; i < mesh.nodeCount(); ++i) {
      p += mesh.mass[i] * sim.feState().v[3 * i];
      mm += mesh.mass[i];
    }
    return p / mm;
  };
  Bounce b;
  b.vBefore = vx();
  b.ke0 = sim.energy().initial;
  while (sim.time() < 0.004) {
    sim.step();
    // During contact the work-based balance carries the O(ω dt) phase term of the penalty
    // spring and the spring-counted one an O((ω dt)²) kinetic over-count (couplings
    // CoupledEnergy::springBalanceError: ±3.1 % for the head-on blocks there, whatever dt):
    // recorded, bounded as in tests/couplings/test_contact.cpp; the sharp checks are after
    // separation (contact work back to ~0, the balance closed).
    b.energyErrorMax = std::max(b.energyErrorMax, std::abs(sim.energy().springErrorFraction()));
    if (sim.interfaces()[0].active_nodes > 0) b.touched = true;
    if (b.touched && sim.interfaces()[0].active_nodes == 0) b.separated = true;
  }
  const auto& r = sim.interfaces()[0];
  b.contactWork = r.work_J;
  b.dissipated = r.dissipated_J;
  b.elasticEnd = r.elastic_J;
  const auto e = sim.energy();
  b.keEnd = e.fe_kinetic + e.rigid_kinetic;
  b.vAfter = vx();
  b.energyErrorEnd = std::abs(e.errorFraction());
  std::printf("[cage spine] bounce zeta %.2f: block v %.3f -> %.3f m/s, KE %.5g -> %.5g J (+ FE internal %.3g J), "
              "contact work %.3g J (dissipated %.3g J), max |spring-counted energy error| %.3g, "
              "|energy error| at the end %.3g\n",
              zeta, b.vBefore, b.vAfter, b.ke0, b.keEnd, e.fe_internal, b.contactWork, b.dissipated, b.energyErrorMax,
              b.energyErrorEnd);
  return b;
}

}  // namespace

// No energy created by the contact: undamped, it gives back what it took (contact work after
// separation ≈ 0 and the one balance closes); with the body's ζ it only dissipates.
TEST(CageSpineContact, BounceCreatesNoEnergy) {
  const Bounce b0 = bounce(0.0);
  ASSERT_TRUE(b0.touched);
  ASSERT_TRUE(b0.separated);
  EXPECT_GT(b0.vAfter, 0.5);  // it rebounded
  EXPECT_LT(std::abs(b0.contactWork), 0.01 * b0.ke0);
  EXPECT_LT(b0.energyErrorMax, 0.05);
  EXPECT_LT(b0.energyErrorEnd, 0.01);
  EXPECT_LE(b0.keEnd, b0.ke0 * (1 + 1e-3));
  const Bounce b1 = bounce(kCageSpineDampingRatio);
  ASSERT_TRUE(b1.separated);
  EXPECT_GE(b1.contactWork, 0.0);  // the contact took energy, never gave it
  EXPECT_GT(b1.dissipated, 0.0);
  EXPECT_NEAR(b1.contactWork, b1.dissipated, 0.01 * b1.ke0);  // taken = dissipated (no spring left)
  EXPECT_LT(b1.energyErrorMax, 0.05);
  EXPECT_LT(b1.energyErrorEnd, 0.01);
  EXPECT_LT(b1.keEnd, b0.keEnd);
}

// The body with the contact on, 2 ms free fall under gravity (the quiet test of
// test_body_assembly.cpp): every FE node within 0.05 m/s of g·t, energy error < 2 %, and no
// cage node touches a vertebra.
TEST(CageSpineContact, QuietGravityRun2msWithTheContactOn) {
  if (!defaultSegmentBuilders().count("thorax")) GTEST_SKIP() << "no deformable thorax";
  BodyOptions o;
  o.deformable = {"thorax"};
  o.cage_spine_contact = true;
  auto body = makeBodySimulation(buildHybridBody(o, body_test::tempDir("cage_quiet")));
  auto& sim = body->sim();
  while (sim.time() < 0.002) sim.step();
  const auto& s = sim.feState();
  double worst = 0;
  for (int k = 0; k < body->body().mesh.nodeCount(); ++k)
    worst = std::max(worst, (at(s.v, k) - sim.time() * o.gravity_G).norm());
  int cage = 0;
  double peak = 0;
  for (const auto& i : sim.interfaces())
    if (i.name.find("cage_spine_") == 0) {
      ++cage;
      peak = std::max(peak, i.peak_depth_m);
    }
  std::printf("[cage spine] quiet 2 ms: max |v - g t| %.3g m/s, energy error %.3g, cage-spine peak depth %.3g mm\n",
              worst, sim.energy().errorFraction(), 1e3 * peak);
  EXPECT_EQ(cage, 12);
  EXPECT_LT(worst, 0.05);
  EXPECT_LT(std::abs(sim.energy().errorFraction()), 0.02);
  EXPECT_EQ(peak, 0.0);
}
