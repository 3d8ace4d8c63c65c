// Session-6 organ options for the impacts (models/organs/README.md, "Impact options, session 6"):
// the myocardium as models/tissue's muscle card (OrganOptions::heart_myocardium = "muscle") and
// the aorta / SVC blood as capped fluid cavities (OrganOptions::vessel_blood = "fluid_cavity"),
// coarse, in the coarse thoracic wall: the parts and cards built, the cavities closed and
// outward-oriented with V0 close to the blood hexes' volume they replace, the masses kept;
// InputError for bad values.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cstdio>
#include <map>
#include <set>
#include <variant>

#include "deformable/mesh.h"
#include "deformable/solver.h"
#include "models/organs/organs.h"
#include "tests/models_organs/organ_shear_run.h"
#include "models/skeleton/anatomy.h"
#include "models/thorax/thoracic_wall.h"
#include "src/core/error.h"

namespace costa::models {
namespace {

struct Built {
  fe::Mesh mesh;
  OrgansMesh organs;
};

Built build(const std::string& cavity, const std::string& myocardium, const std::string& vessels,
            const std::string& heart_blood = "solid", bool wall = true, double damping = 0) {
  fe::MeshBuilder b;
  const Anatomy an = male50Anatomy();
  ThoraxMesh th;
  if (wall) {
    ThoraxOptions to;
    to.resolution = "coarse";
    to.cartilage = cavity == "thesis" ? "thesis" : "literature";
    th = buildThorax(b, an, to);
  }
  OrganOptions oo;
  oo.cavity = cavity;
  oo.resolution = "coarse";
  oo.heart_wall_layers = 3;
  oo.heart_myocardium = myocardium;
  oo.vessel_blood = vessels;
  oo.heart_blood = heart_blood;
  oo.cavity_damping_ratio = damping;
  if (wall) oo.wall = &th;
  Built out;
  out.organs = buildOrgans(b, an, oo);
  out.mesh = b.build();
  return out;
}

TEST(OrgansHeartMuscle, MuscleCardMyocardiumSameMeshAndMassNoFibres) {
  const Built g = build("thesis", "guccione", "solid");
  const Built m = build("thesis", "muscle", "solid");
  const int pg = g.organs.part.at("heart"), pm = m.organs.part.at("heart");
  const int mat_g = g.mesh.parts[pg].material, mat_m = m.mesh.parts[pm].material;
  // the Guccione card and the simplified rubber are different material types in the variant
  EXPECT_NE(g.mesh.materials[mat_g].index(), m.mesh.materials[mat_m].index());
  // the muscle myocardium is the muscle curves with TENSION −1 (heartMuscleCard: its rate term
  // only dissipates; tests/deformable/test_energy_positivity.cpp OrgansMuscleHeartCardDissipates)
  const auto* rubber = std::get_if<fe::MaterialCardOf<fe::SimplifiedRubber>>(&m.mesh.materials[mat_m]);
  ASSERT_NE(rubber, nullptr);
  EXPECT_EQ(rubber->params.tension, -1);
  EXPECT_FALSE(g.organs.heart_fibres.empty());
  EXPECT_TRUE(m.organs.heart_fibres.empty());
  EXPECT_EQ(g.mesh.nodeCount(), m.mesh.nodeCount());
  EXPECT_NEAR(m.organs.organ_mass.at("heart").model_kg, g.organs.organ_mass.at("heart").model_kg, 1e-12);
  EXPECT_NEAR(m.mesh.totalMass(), g.mesh.totalMass(), 1e-12 * g.mesh.totalMass());
  // applyHeartFibres is a no-op for the isotropic card (no throw on a non-Guccione block)
  fe::ExplicitSolver solver(m.mesh, fe::LoadCase{});
  fe::State s = solver.initialState();
  EXPECT_NO_THROW(applyHeartFibres(m.mesh, m.organs, s));
  EXPECT_THROW(build("thesis", "passive", "solid"), InputError);
}

// Closed (every directed edge once, its reverse once) and oriented away from the vessel axis.
void expectClosedOutward(const fe::Mesh& mesh, const OrganFluidCavity& c, const std::string& what) {
  std::map<std::pair<int, int>, int> edges;
  for (size_t f = 0; f < c.faces.size(); f += 4)
    for (int k = 0; k < 4; ++k) ++edges[{c.faces[f + k], c.faces[f + (k + 1) % 4]}];
  int bad = 0;
  for (const auto& [e, n] : edges)
    if (n != 1 || edges.count({e.second, e.first}) != 1) ++bad;
  EXPECT_EQ(bad, 0) << what;
  // the solver's own volume of these faces equals V0 > 0 (an inward face would lower it)
  EXPECT_NEAR(fe::cavity::volumeOfFaces(c.faces, mesh.X.data()), c.volume_m3, 1e-9 * c.volume_m3) << what;
  EXPECT_GT(c.volume_m3, 0) << what;
}

TEST(OrgansVesselFluidCavity, CappedClosedCavitiesReplaceTheBloodHexes) {
  for (const char* cav : {"thesis", "filled"}) {
    const Built solid = build(cav, "guccione", "solid");
    const Built fluid = build(cav, "guccione", "fluid_cavity");
    EXPECT_EQ(fluid.organs.part.count("aorta_blood"), 0u);
    EXPECT_EQ(fluid.organs.part.count("svc_blood"), 0u);
    ASSERT_EQ(fluid.organs.fluid_cavities.size(), 2u);
    ASSERT_EQ(fluid.mesh.fluidCavities.size(), 2u);
    for (const auto& c : fluid.mesh.fluidCavities) EXPECT_DOUBLE_EQ(c.dampingRatio, 0.0) << c.name;  // default
    for (int i = 0; i < 2; ++i) {
      const OrganFluidCavity& c = fluid.organs.fluid_cavities[i];
      const std::string vessel = c.name == "aorta_blood" ? "aorta" : "svc";
      expectClosedOutward(fluid.mesh, c, std::string(cav) + " " + c.name);
      EXPECT_EQ(fluid.mesh.fluidCavities[i].part, fluid.organs.part.at(vessel + "_wall"));
      EXPECT_NEAR(fluid.mesh.fluidCavities[i].refVolume_m3, c.volume_m3, 1e-9 * c.volume_m3);
      // V0 against the blood hexes' volume (bilinear faces vs the centroid-split triangles:
      // not identical, within 1 %)
      const double v_hex = solid.organs.part_mass_kg.at(c.name) / c.density_kg_m3;
      EXPECT_NEAR(c.volume_m3, v_hex, 0.01 * v_hex) << cav << " " << c.name;
      // organ mass = the solid version's + the two caps' shells (the blood's ρ V0 kept): the
      // caps weigh less than 2 ρ_wall t π r² (r the largest section radius, 10 % margin)
      const std::string wall = vessel + "_wall";
      const double ms = solid.organs.organ_mass.at(vessel).model_kg, mf = fluid.organs.organ_mass.at(vessel).model_kg;
      const double caps = fluid.organs.part_mass_kg.at(wall) - solid.organs.part_mass_kg.at(wall);
      EXPECT_NEAR(mf, ms + caps, 0.01 * ms) << cav << " " << vessel;
      const std::vector<double>& radii = vessel == "aorta" ? fluid.organs.aorta_radius : fluid.organs.svc_radius;
      const double r = *std::max_element(radii.begin(), radii.end());
      const double t = vessel == "aorta" ? 0.002 : 0.001;
      EXPECT_GT(caps, 0) << cav << " " << vessel;
      EXPECT_LT(caps, 1.1 * 2 * 1050.0 * t * 3.14159265 * r * r) << cav << " " << vessel;
      std::printf("[vessel fluid cavity %s %s] %zu faces, V0 %.2f mL (blood hexes %.2f mL), mass %.4f kg (solid %.4f, "
                  "caps %.4f)\n",
                  cav, c.name.c_str(), c.faces.size() / 4, 1e6 * c.volume_m3, 1e6 * v_hex, mf, ms, caps);
    }
    // the glues that ended on the blood end on the wall; no lung contact with a vessel
    for (const auto& g : fluid.organs.glues) {
      EXPECT_NE(g.master, "aorta_blood") << g.name;
      EXPECT_NE(g.master, "svc_blood") << g.name;
      EXPECT_GE(g.master_part, 0) << g.name;
    }
    for (const auto& c : fluid.organs.contacts) EXPECT_GE(c.other_part == -1 ? 0 : c.other_part, 0) << c.name;
    EXPECT_NEAR(fluid.mesh.totalMass(), solid.mesh.totalMass(), 0.01 * solid.mesh.totalMass()) << cav;
  }
  // with the heart's cavity too: three cavities, the heart's first; the damping ratio reaches
  // every cavity of the solver's mesh (default 0)
  const Built all = build("filled", "muscle", "fluid_cavity", "fluid_cavity", true, 0.2);
  ASSERT_EQ(all.organs.fluid_cavities.size(), 3u);
  EXPECT_EQ(all.organs.fluid_cavities[0].name, "heart_blood");
  for (const auto& c : all.mesh.fluidCavities) EXPECT_DOUBLE_EQ(c.dampingRatio, 0.2) << c.name;
  EXPECT_THROW(build("filled", "guccione", "fluid_cavity", "solid", true, -0.1), InputError);
  EXPECT_THROW(build("thesis", "guccione", "liquid"), InputError);
}

// The organs alone (landmark envelope, no wall) with every session-6 option (muscle myocardium,
// fluid heart and vessels): 1 ms of the shear run of test_organs.cpp (v_y = 20 s⁻¹ (x − x̄),
// spine-tied and diaphragm-rim nodes fixed): finite, the energy balance closed, and the stable
// step no longer set by the vessels' 5 mm blood cells (the default's ≈ 1.35 µs, svc_blood).
TEST(OrgansVesselFluidCavity, FreeShearRunWithEveryImpactCardOption) {
  const Built B = build("filled", "muscle", "fluid_cavity", "fluid_cavity", false);
  const test::OrganShearRun run = test::organShearRun(B.mesh, B.organs, 20.0);
  fe::ExplicitSolver solver(B.mesh, run.load);
  fe::State s = solver.initialState();
  applyHeartFibres(B.mesh, B.organs, s);
  solver.run(s, 1e-3);
  EXPECT_TRUE(test::allFinite(s.x));
  std::printf("[organs, all session-6 options] 1 ms: %ld steps, dt %.3g s (part %s), KE %.4f J, internal %.4f J, "
              "energy error %.2e\n",
              s.steps, s.dt, B.mesh.parts[B.mesh.blocks[s.controlling.block].part].name.c_str(), s.energy.kinetic,
              s.energy.internal, s.energy.errorFraction());
  const double dt0 = s.dt, err = s.energy.errorFraction();
  EXPECT_GT(dt0, 1.6e-6);
  EXPECT_LT(err, 1e-3);
}

}  // namespace
}  // namespace costa::models
