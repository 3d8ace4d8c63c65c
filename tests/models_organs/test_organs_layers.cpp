// The heart's wall layers (OrganOptions::heart_wall_layers) and its blood as a fluid cavity
// (OrganOptions::heart_blood = "fluid_cavity"), in the coarse thoracic wall (OrganOptions::wall)
// and in the landmark envelope: element counts per layer, positive well-shaped cells, the
// calibrated myocardium mass, the cavity's closed, outward-oriented surface and its volume
// against the solid blood core it replaces; InputError for bad values.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstdio>
#include <map>
#include <set>

#include "deformable/mesh.h"
#include "models/body/mesh_quality.h"
#include "models/organs/organs.h"
#include "models/skeleton/anatomy.h"
#include "models/thorax/thoracic_wall.h"
#include "src/core/error.h"

namespace costa::models {
namespace {

struct Built {
  fe::Mesh mesh;
  OrgansMesh organs;
};

Built build(const std::string& cavity, int layers, const std::string& blood, bool wall,
            const std::string& lung_mesh = "cgrid") {
  fe::MeshBuilder b;
  const Anatomy an = male50Anatomy();
  ThoraxMesh th;
  OrganOptions oo;
  oo.cavity = cavity;
  oo.resolution = "coarse";
  oo.heart_wall_layers = layers;
  oo.heart_blood = blood;
  oo.lung_mesh = lung_mesh;
  if (wall) {
    ThoraxOptions to;
    to.resolution = "coarse";
    to.cartilage = cavity == "thesis" ? "thesis" : "literature";
    th = buildThorax(b, an, to);
    oo.wall = &th;
  }
  Built out;
  out.organs = buildOrgans(b, an, oo);
  out.mesh = b.build();
  return out;
}

int elementsOf(const fe::Mesh& m, int part) {
  int n = 0;
  for (const auto& blk : m.blocks)
    if (blk.part == part) n += static_cast<int>(blk.conn.size() / 8);
  return n;
}

std::map<std::string, PartQuality> qualityOf(const Built& B) {
  std::map<std::string, PartQuality> q;
  for (const auto& pq : meshQuality(B.mesh))
    if (B.organs.part.count(pq.part)) q[pq.part] = pq;
  return q;
}

// Coarse O-grid: 6 faces × 4 × 4 cells per layer (Resolution::heart_n = 4).
constexpr int kCellsPerLayer = 6 * 4 * 4;

TEST(OrgansHeartLayers, ThreeMyocardiumLayersWellShapedAndCalibrated) {
  for (bool wall : {false, true}) {
    const Built one = build("thesis", 0, "solid", wall);
    const Built three = build("thesis", 3, "solid", wall);
    EXPECT_EQ(elementsOf(one.mesh, one.organs.part.at("heart")), kCellsPerLayer);
    EXPECT_EQ(elementsOf(three.mesh, three.organs.part.at("heart")), 3 * kCellsPerLayer);
    EXPECT_EQ(three.organs.heart_fibres.size(), static_cast<size_t>(3 * kCellsPerLayer));
    // the blood (core block + one shell layer) is the same mesh
    EXPECT_EQ(elementsOf(three.mesh, three.organs.part.at("heart_blood")),
              elementsOf(one.mesh, one.organs.part.at("heart_blood")));
    // the myocardium's volume is calibrated to 0.33 kg at 1050 kg/m³ (thesis density 1000)
    EXPECT_NEAR(three.organs.organ_mass.at("heart").model_kg, 0.33 / 1050.0 * 1000.0, 1e-3);
    const auto q = qualityOf(three);
    const auto q1 = qualityOf(one);
    std::printf("[heart layers %s] 1 layer: min SJ %.3f, aspect %.2f; 3 layers: min SJ %.3f, aspect %.2f\n",
                wall ? "wall" : "landmarks", q1.at("heart").min_scaled_jacobian, q1.at("heart").max_aspect_ratio,
                q.at("heart").min_scaled_jacobian, q.at("heart").max_aspect_ratio);
    EXPECT_GT(q.at("heart").min_scaled_jacobian, 0.5);
    EXPECT_LT(q.at("heart").max_aspect_ratio, 8.0);
    // measured: one layer 0.597 / aspect 7.68, three layers 0.597 / 3.94 (landmarks and wall)
  }
}

TEST(OrgansHeartLayers, BadValuesAreInputErrors) {
  EXPECT_THROW(build("thesis", 9, "solid", false), InputError);
  EXPECT_THROW(build("thesis", -1, "solid", false), InputError);
  EXPECT_THROW(build("thesis", 3, "liquid", false), InputError);
  EXPECT_THROW(build("thesis", 0, "solid", false, "ogrid"), InputError);
}

// OrganOptions::lung_mesh = "smooth" in the coarse wall: 2 cells across, every lung cell within
// aspect 8 and scaled Jacobian > 0.2 (the C-grid default: aspect up to 21 thesis / 64 filled,
// measured the same way). The lung masses are printed beside the default's (the tip limit and
// the lowered stub top cost volume; POOR in the thesis layout, models/organs/README.md).
TEST(OrgansLungSmooth, ThickerCellsWithinAspectEightInTheWall) {
  for (const char* cav : {"thesis", "filled"}) {
    const Built def = build(cav, 0, "solid", true, "cgrid");
    const Built sm = build(cav, 0, "solid", true, "smooth");
    const auto qd = qualityOf(def), qs = qualityOf(sm);
    for (const char* lung : {"left_lung", "right_lung"}) {
      const int ne = elementsOf(sm.mesh, sm.organs.part.at(lung));
      EXPECT_EQ(ne % (2 * 8), 0) << lung;  // 2 across × 8 along per layer
      std::printf("[lung mesh %s %s] cgrid: %d cells, min SJ %.3f, aspect %.1f, %.3f kg; smooth: %d cells, "
                  "min SJ %.3f, aspect %.1f, %.3f kg, top z %.3f m (cgrid %.3f m)\n",
                  cav, lung, elementsOf(def.mesh, def.organs.part.at(lung)), qd.at(lung).min_scaled_jacobian,
                  qd.at(lung).max_aspect_ratio, def.organs.part_mass_kg.at(lung), ne, qs.at(lung).min_scaled_jacobian,
                  qs.at(lung).max_aspect_ratio, sm.organs.part_mass_kg.at(lung),
                  sm.organs.geometry_m.at(std::string(lung) + "_top_z"), def.organs.geometry_m.at(std::string(lung) + "_top_z"));
      EXPECT_LE(qs.at(lung).max_aspect_ratio, 8.0) << cav << " " << lung;
      EXPECT_GT(qs.at(lung).min_scaled_jacobian, 0.2) << cav << " " << lung;
    }
  }
}


TEST(OrgansHeartFluidCavity, ClosedOutwardSurfaceEnclosingTheSolidCoresVolume) {
  for (const char* cav : {"thesis", "filled"})
    for (bool wall : {false, true}) {
      const Built solid = build(cav, 3, "solid", wall);
      const Built fluid = build(cav, 3, "fluid_cavity", wall);
      EXPECT_EQ(fluid.organs.part.count("heart_blood"), 0u);
      ASSERT_EQ(fluid.organs.fluid_cavities.size(), 1u);
      const OrganFluidCavity& c = fluid.organs.fluid_cavities[0];
      ASSERT_EQ(c.faces.size(), static_cast<size_t>(4 * kCellsPerLayer));
      // closed and consistently oriented: every directed edge once, its reverse once
      std::map<std::pair<int, int>, int> edges;
      for (size_t f = 0; f < c.faces.size(); f += 4)
        for (int k = 0; k < 4; ++k) ++edges[{c.faces[f + k], c.faces[f + (k + 1) % 4]}];
      for (const auto& [e, n] : edges) {
        EXPECT_EQ(n, 1);
        EXPECT_EQ(edges.count({e.second, e.first}), 1u) << e.first << "-" << e.second;
      }
      // every face node is a heart (myocardium) node, and its normal points away from the centre
      std::set<int> heart_nodes;
      for (const auto& blk : fluid.mesh.blocks)
        if (blk.part == fluid.organs.part.at("heart")) heart_nodes.insert(blk.conn.begin(), blk.conn.end());
      auto X = [&](int n) { return Eigen::Vector3d(fluid.mesh.X[3 * n], fluid.mesh.X[3 * n + 1], fluid.mesh.X[3 * n + 2]); };
      for (size_t f = 0; f < c.faces.size(); f += 4) {
        Eigen::Vector3d ctr = Eigen::Vector3d::Zero();
        for (int k = 0; k < 4; ++k) {
          EXPECT_TRUE(heart_nodes.count(c.faces[f + k]));
          ctr += 0.25 * X(c.faces[f + k]);
        }
        const Eigen::Vector3d nrm = (X(c.faces[f + 2]) - X(c.faces[f])).cross(X(c.faces[f + 3]) - X(c.faces[f + 1]));
        EXPECT_GT(nrm.dot(ctr - fluid.organs.heart_centre), 0.0);
      }
      // V0 = the solid core's volume (the same interface nodes), and the mass ρ V0 is kept
      const double v_solid = solid.organs.organ_mass.at("heart_blood").model_kg / c.density_kg_m3;
      EXPECT_NEAR(c.volume_m3, v_solid, 1e-9 * v_solid) << cav;
      EXPECT_NEAR(fluid.organs.organ_mass.at("heart_blood").model_kg, solid.organs.organ_mass.at("heart_blood").model_kg,
                  1e-9);
      EXPECT_NEAR(fluid.organs.organ_mass.at("heart").model_kg, solid.organs.organ_mass.at("heart").model_kg, 1e-12);
      std::printf("[heart fluid cavity %s %s] V0 %.1f mL, blood %.4f kg, %zu faces\n", cav, wall ? "wall" : "landmarks",
                  1e6 * c.volume_m3, fluid.organs.organ_mass.at("heart_blood").model_kg, c.faces.size() / 4);
      // the solver's cavity: the same V0, and the lumped mesh mass keeps the blood (ρ V0)
      ASSERT_EQ(fluid.mesh.fluidCavities.size(), 1u);
      EXPECT_NEAR(fluid.mesh.fluidCavities[0].refVolume_m3, c.volume_m3, 1e-12 * c.volume_m3);
      EXPECT_EQ(fluid.mesh.fluidCavities[0].part, fluid.organs.part.at("heart"));
      EXPECT_NEAR(fluid.mesh.totalMass(), solid.mesh.totalMass(), 1e-9 * solid.mesh.totalMass());
      EXPECT_EQ(solid.mesh.fluidCavities.size(), 0u);
      const auto q = qualityOf(fluid);
      EXPECT_GT(q.at("heart").min_scaled_jacobian, 0.3);
    }
}

}  // namespace
}  // namespace costa::models
