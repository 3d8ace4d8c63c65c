// Organ contacts in the hybrid body (BodyOptions::organ_contact): quiet runs with the organ
// surfaces in node-to-surface contact with the thoracic wall and each other.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <set>
#include <string>

#include "body_test_util.h"
#include "cases/harness/hybrid_case.h"
#include "models/body/hybrid_body.h"

using namespace costa;
using namespace costa::models;

namespace {

struct QuietResult {
  double t = 0;
  long steps = 0;
  double worst = 0;  ///< max over FE nodes of |v − g t| at the end [m/s]
  double energy_error = 0;
  bool finite = true;
  std::string stopped;
};

/// The deformable thorax with its organs fitted in the wall (organ_wall_fit) and their contacts
/// on, falling freely under gravity for `end_s`. Prints each organ contact interface at the end
/// (and every step with COSTA_TEST_VERBOSE).
QuietResult quietOrganContactRun(const std::string& cavity, double end_s,
                                 const std::function<void(BodyOptions&)>& tweak = {}) {
  BodyOptions o;
  o.deformable = {"thorax"};
  o.cavity = cavity;
  o.organ_wall_fit = true;
  o.organ_contact = true;
  if (tweak) tweak(o);
  auto body = makeBodySimulation(buildHybridBody(o, body_test::tempDir("organ_contact")));
  auto& sim = body->sim();
  const bool verbose = std::getenv("COSTA_TEST_VERBOSE") != nullptr;
  QuietResult r;
  try {
    while (sim.time() < end_s) {
      sim.step();
      const auto& v = sim.feState().v;
      for (double x : v)
        if (!std::isfinite(x)) r.finite = false;
      if (verbose || !r.finite)
        for (const auto& i : sim.interfaces())
          if (i.active_nodes > 0)
            std::printf("[organ contact] step %ld t %.4g ms %s: active %d depth %.3g mm |F| %.3g N\n",
                        sim.feState().steps, 1e3 * sim.time(), i.name.c_str(), i.active_nodes, 1e3 * i.max_depth_m,
                        i.force_N.norm());
      if (!r.finite) break;
    }
  } catch (const std::exception& e) {
    r.stopped = e.what();
    std::printf("[organ contact] %s: run stopped: %s\n", cavity.c_str(), e.what());
  }
  const auto& s = sim.feState();
  r.t = sim.time();
  r.steps = s.steps;
  const int n = body->body().mesh.nodeCount();
  int worstNode = -1;
  for (int k = 0; k < n; ++k) {
    const Vec3 v(s.v[3 * k], s.v[3 * k + 1], s.v[3 * k + 2]);
    if (!((v - r.t * o.gravity_G).norm() <= r.worst)) {
      r.worst = (v - r.t * o.gravity_G).norm();
      worstNode = k;
    }
  }
  if (worstNode >= 0) {
    // The part(s) of the fastest node, for the diagnosis.
    const auto& mesh = body->body().mesh;
    std::string parts;
    for (const auto& blk : mesh.blocks)
      for (int node : blk.conn)
        if (node == worstNode) {
          if (parts.find(mesh.parts[blk.part].name) == std::string::npos) parts += mesh.parts[blk.part].name + " ";
          break;
        }
    std::printf("[organ contact] %s: fastest FE node %d (%s) |v - g t| %.3g m/s\n", cavity.c_str(),
                mesh.nodeIds[worstNode], parts.c_str(), r.worst);
  }
  r.energy_error = sim.energy().errorFraction();
  for (const auto& i : sim.interfaces())
    std::printf("[organ contact] %s %s: active %d, peak depth %.3g mm, impulse %.3g N s\n", cavity.c_str(),
                i.name.c_str(), i.active_nodes, 1e3 * i.peak_depth_m, i.impulse_Ns.norm());
  std::printf("[organ contact] %s cavity: %.3f ms in %ld steps, max |v - g t| %.3g m/s, energy error %.3g\n",
              cavity.c_str(), 1e3 * r.t, r.steps, r.worst, r.energy_error);
  return r;
}

}  // namespace

// The 2 ms quiet run of the existing quiet tests (test_body_assembly.cpp) with the organ
// contacts on: every FE node within 0.05 m/s of g·t, energy error < 2 %.
TEST(HybridBodyOrganContact, QuietGravityRun2msFilledCavity) {
  const QuietResult r = quietOrganContactRun("filled", 0.002);
  EXPECT_TRUE(r.finite);
  EXPECT_TRUE(r.stopped.empty()) << r.stopped;
  EXPECT_GE(r.t, 0.002);
  EXPECT_LT(r.worst, 0.05);
  EXPECT_LT(std::abs(r.energy_error), 0.02);
}

TEST(HybridBodyOrganContact, QuietGravityRun2msThesisCavity) {
  const QuietResult r = quietOrganContactRun("thesis", 0.002);
  EXPECT_TRUE(r.finite);
  EXPECT_TRUE(r.stopped.empty()) << r.stopped;
  EXPECT_GE(r.t, 0.002);
  EXPECT_LT(r.worst, 0.05);
  EXPECT_LT(std::abs(r.energy_error), 0.02);
}

// The organ options of the impact study (models/organs/README.md, "Impacts with the organ
// contacts"): 3 myocardium layers, the heart's blood as a fluid cavity (no heart_blood hexes),
// the smooth lung mesh and segment-based (2×2 Gauss point) organ contacts — the same 2 ms quiet
// run and limits. Also: the body's mass is unchanged by the fluid cavity (ρ V0 lumped on the
// myocardium's inner nodes instead of blood hexes), both cavities.
// Measured (coarse, loaded 2-core machine): thesis 2022 steps, max |v − g t| 6.3e-6 m/s, energy
// error 3e-9; filled 1514 steps, 8.6e-6 m/s, 2e-9; 123 s for both, so CI runs the filled cavity
// only and the pair is the `long` test below.
static void impactStudyOptionsQuietRun(const std::string& cavity) {
  {
    const QuietResult r = quietOrganContactRun(cavity, 0.002, [](BodyOptions& o) {
      o.organ_heart_wall_layers = 3;
      o.organ_heart_blood = "fluid_cavity";
      o.organ_lung_mesh = "smooth";
      o.organ_contact_face_gauss_order = 2;
    });
    EXPECT_TRUE(r.finite) << cavity;
    EXPECT_TRUE(r.stopped.empty()) << cavity << ": " << r.stopped;
    EXPECT_GE(r.t, 0.002) << cavity;
    EXPECT_LT(r.worst, 0.05) << cavity;
    EXPECT_LT(std::abs(r.energy_error), 0.02) << cavity;
  }
}

TEST(HybridBodyOrganContact, QuietGravityRun2msImpactStudyOptionsFilled) { impactStudyOptionsQuietRun("filled"); }

TEST(HybridBodyOrganContactLong, QuietGravityRun2msImpactStudyOptionsBothCavities) {
  for (const std::string cavity : {"thesis", "filled"}) impactStudyOptionsQuietRun(cavity);
}

TEST(HybridBodyOrganContact, FluidCavityKeepsTheBodyMass) {
  for (const std::string cavity : {"thesis", "filled"}) {
    BodyOptions o;
    o.deformable = {"thorax"};
    o.cavity = cavity;
    o.organ_wall_fit = true;
    o.organ_heart_wall_layers = 3;
    const HybridBody solid = buildHybridBody(o, body_test::tempDir("cavity_mass_solid"));
    o.organ_heart_blood = "fluid_cavity";
    const HybridBody fluid = buildHybridBody(o, body_test::tempDir("cavity_mass_fluid"));
    ASSERT_EQ(fluid.mesh.fluidCavities.size(), 1u) << cavity;
    EXPECT_EQ(solid.mesh.fluidCavities.size(), 0u) << cavity;
    EXPECT_NEAR(fluid.total_mass_kg, solid.total_mass_kg, 1e-9 * solid.total_mass_kg) << cavity;
    EXPECT_NEAR(fluid.mesh.totalMass(), solid.mesh.totalMass(), 1e-6 * solid.mesh.totalMass()) << cavity;
    o.organ_contact_face_gauss_order = 5;
    o.organ_contact = true;
    EXPECT_THROW(buildHybridBody(o, body_test::tempDir("cavity_mass_bad")), InputError);
  }
}

// Session-6 organ options (models/organs/README.md, "Impact options, session 6"): the muscle-card
// myocardium, the heart's and the vessels' blood as fluid cavities (no blood hexes at all), 3
// myocardium layers and the 20 mm glue tolerance, in the thesis cavity (the body's default) with
// the organ contacts on: the same 2 ms quiet run and limits; the body mass is the solid-blood
// body's plus the vessels' end caps (shells), under 5 g. The stable step is no longer the
// vessels' blood cells' (default ≈ 1.4 µs, svc_blood): the run takes fewer steps (printed).
// 23 s on the quiet machine, 76 s at load 9 (three body builds + the run).
TEST(HybridBodyOrganContact, QuietGravityRun2msSession6OptionsThesis) {
  const auto tweak = [](BodyOptions& o) {
    o.organ_heart_wall_layers = 3;
    o.organ_heart_blood = "fluid_cavity";
    o.organ_heart_myocardium = "muscle";
    o.organ_vessel_blood = "fluid_cavity";
    o.organ_glue_max_gap_m = 0.02;
  };
  const QuietResult r = quietOrganContactRun("thesis", 0.002, tweak);
  EXPECT_TRUE(r.finite);
  EXPECT_TRUE(r.stopped.empty()) << r.stopped;
  EXPECT_GE(r.t, 0.002);
  EXPECT_LT(r.worst, 0.05);
  EXPECT_LT(std::abs(r.energy_error), 0.02);
  BodyOptions o;
  o.deformable = {"thorax"};
  o.organ_wall_fit = true;
  o.organ_heart_wall_layers = 3;
  const HybridBody solid = buildHybridBody(o, body_test::tempDir("session6_mass_solid"));
  tweak(o);
  const HybridBody fluid = buildHybridBody(o, body_test::tempDir("session6_mass_fluid"));
  EXPECT_EQ(fluid.mesh.fluidCavities.size(), 3u);
  EXPECT_GT(fluid.mesh.totalMass(), solid.mesh.totalMass());
  EXPECT_LT(fluid.mesh.totalMass(), solid.mesh.totalMass() + 5e-3);  // caps: aorta 2.6 g, SVC 0.6 g (organs test)
  std::printf("[session-6 options] FE mass %.4f kg (solid blood %.4f kg), body %.3f kg (%.3f kg)\n",
              fluid.mesh.totalMass(), solid.mesh.totalMass(), fluid.total_mass_kg, solid.total_mass_kg);
}

// STRETCH (not in CI; run with --gtest_also_run_disabled_tests, ~2 min wall per cavity on the
// loaded machine): a viano-thorax-like lateral impact on the deformable thorax with its organs
// fitted and in contact: 23.4 kg, 150 mm rigid cylinder (cases/pendulum/setups.csv
// viano-thorax) at 4.4 m/s along −y (pure lateral here, not the set-up's 30° oblique), aimed at
// the heart's centroid height and the thoracic wall's centroid in x (an approximation of the
// set-up's aim), posture arms-up (the arms clear of the impactor), 5 ms. Prints the impact force
// and every organ contact's impulse and peak depth: do the heart and lungs see force through
// the wall? Measured (coarse, at 99fce63): both cavities complete 5 ms. Filled: impactor impulse
// 4.38 N s (peak 21 kN, sampled every 0.1 ms), left lung vs wall 0.055 N s (peak 610 N), left
// lung vs diaphragm 0.0085 N s (92 N). Thesis (10 mm void): impactor 7.52 N s (peak 49 kN),
// left lung vs wall 0.0099 N s (92 N). The heart and the right lung see no contact in 5 ms.
namespace {
void lateralImpact(const std::string& cavity) {
  cases::HybridCaseOptions ho;
  ho.body.deformable = {"thorax"};
  ho.body.cavity = cavity;
  ho.body.organ_wall_fit = true;
  ho.body.organ_contact = true;
  ho.body.posture = "arms-up";
  ho.out_dir = body_test::tempDir("organ_impact");
  cases::HybridCase hc(ho);
  const models::HybridBody& b = hc.hybridBody();
  auto centroid = [&](const std::string& part) {
    Vec3 c = Vec3::Zero();
    int n = 0;
    std::set<int> nodes;
    for (const auto& blk : b.mesh.blocks)
      if (b.mesh.parts[blk.part].name == part) nodes.insert(blk.conn.begin(), blk.conn.end());
    for (int k : nodes) {
      c += Vec3(b.mesh.X[3 * k], b.mesh.X[3 * k + 1], b.mesh.X[3 * k + 2]);
      ++n;
    }
    return n > 0 ? Vec3(c / n) : c;
  };
  const Vec3 heart = centroid("heart"), wall = centroid("thoracic_wall");
  const Vec3 d(0, -1, 0);  // travel: from the body's left
  const double y_face = hc.extentAlong(-d, [](const std::string& s) { return s == "thorax"; });
  cases::HybridObstacle imp;
  imp.name = "impactor";
  imp.shape.kind = rigid::contact::ObstacleShape::Kind::kCylinder;
  imp.shape.radius_m = 0.075;
  imp.shape.half_length_m = 0.1;
  rigid::Mat33 R;
  R.col(2) = d;
  R.col(1) = Vec3::UnitZ();
  R.col(0) = R.col(1).cross(R.col(2));
  imp.R_GO = R;
  imp.p_GO = Vec3(wall.x(), y_face + 0.002 + imp.shape.half_length_m, heart.z());
  imp.free_mass_kg = 23.4;
  imp.inertia_com_B = rigid::Mat33::Identity() * 0.1;
  imp.free_velocity_G = 4.4 * d;
  hc.addObstacle(imp);
  hc.start([](const std::string&, int) {
    rigid::contact::ContactLaw law;
    law.force_N_vs_penetration_m = LoadCurve({0.0, 0.05}, {0.0, 5e3});  // rigid links: ASSUMED, not expected to touch
    return law;
  });
  std::map<std::string, double> peakForce;
  const std::string status = hc.run(0.005, 1e-4, [&](const cases::HybridCase& h, double) {
    for (const auto& i : h.sim().interfaces()) peakForce[i.name] = std::max(peakForce[i.name], i.force_N.norm());
  }, [](cases::HybridCase&) {}, {});
  std::printf("[organ impact] %s cavity: status %s at %.3f ms (%ld steps)\n", cavity.c_str(), status.c_str(), 1e3 * hc.time(), hc.steps());
  for (const auto& i : hc.sim().interfaces())
    std::printf("[organ impact] %-32s impulse %.4g N s, peak |F| %.4g N (sampled 0.1 ms), peak depth %.3g mm\n",
                i.name.c_str(), i.impulse_Ns.norm(), peakForce[i.name], 1e3 * i.peak_depth_m);
  EXPECT_EQ(status, "completed") << cavity;
}
}  // namespace

TEST(HybridBodyOrganContactLong, LateralImpact5msOrgansSeeForce) {
  for (const std::string cavity : {"filled", "thesis"}) lateralImpact(cavity);
}

// The 20 ms quiet run of the thorax alone with the organ contacts on (ctest label `long`, not in
// CI: 8 min wall on the loaded 2-core machine for both). Measured
// (coarse, at a225de1 + this test): filled 15 134 steps, max |v − g t| 1.09e-5 m/s, energy error
// 1.9e-8; thesis 15 583 steps, 1.11e-5 m/s, 4.4e-8. No organ contact is active at any step in
// free fall (the organs start 2 mm / 10 mm clear and do not move relative to the wall): this
// shows the contacts add no spurious force; the impact above shows they act.
TEST(HybridBodyOrganContactLong, QuietGravityRun20msBothCavities) {
  for (const std::string cavity : {"filled", "thesis"}) {
    const QuietResult r = quietOrganContactRun(cavity, 0.020);
    EXPECT_TRUE(r.finite) << cavity;
    EXPECT_TRUE(r.stopped.empty()) << cavity << ": " << r.stopped;
    EXPECT_LT(r.worst, 0.05) << cavity;
  }
}
