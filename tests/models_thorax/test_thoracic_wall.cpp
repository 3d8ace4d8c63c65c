// buildThorax: chest depth and width, positive hex Jacobians, node sets, a 2 ms run of the thorax
// alone with the rib heads fixed.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <variant>

#include "deformable/solver.h"
#include "models/thorax/hex_smooth.h"
#include "models/thorax/rib_geometry.h"
#include "models/thorax/thoracic_wall.h"
#include "src/core/error.h"

namespace costa::models {
namespace {

/// Smallest corner Jacobian determinant over every hex of the mesh (LS-DYNA node order:
/// corner c's three edges go to its neighbours along ξ, η, ζ) [m³].
double minCornerJacobian(const fe::Mesh& m, int* count) {
  static const int nb[8][3] = {{1, 3, 4}, {2, 0, 5}, {3, 1, 6}, {0, 2, 7},
                               {7, 5, 0}, {4, 6, 1}, {5, 7, 2}, {6, 4, 3}};
  double jmin = std::numeric_limits<double>::infinity();
  *count = 0;
  for (const auto& b : m.blocks) {
    if (b.type != fe::ElementType::kHex8OnePoint) continue;
    for (int e = 0; e < b.size(); ++e) {
      ++*count;
      const int* n = &b.conn[8 * e];
      for (int c = 0; c < 8; ++c) {
        Eigen::Matrix3d J;
        for (int a = 0; a < 3; ++a)
          for (int d = 0; d < 3; ++d) J(d, a) = m.X[3 * n[nb[c][a]] + d] - m.X[3 * n[c] + d];
        jmin = std::min(jmin, J.determinant());
      }
    }
  }
  return jmin;
}

struct Built {
  fe::Mesh mesh;
  ThoraxMesh thorax;
  Anatomy anatomy;
};
Built build(const std::string& resolution) {
  Built b;
  b.anatomy = male50Anatomy();
  fe::MeshBuilder mb;
  ThoraxOptions o;
  o.resolution = resolution;
  b.thorax = buildThorax(mb, b.anatomy, o);
  b.mesh = mb.build();
  return b;
}

class ThoraxResolution : public testing::TestWithParam<std::string> {};

TEST_P(ThoraxResolution, MeetsChestDepthAndWidthWithValidHexes) {
  const Built b = build(GetParam());
  const ThoraxMesh& t = b.thorax;
  // Depth at rib 6 and width within 3 % of the targets (thesis Tables 4.1–4.3), measured on the
  // built mesh's skin quads at the chest level.
  const auto e = sectionExtent(b.mesh.X, t.skinQuads, b.anatomy.chest_level_z_m);
  const double depth = e[1] - e[0], width = e[3] - e[2];
  EXPECT_NEAR(depth / b.anatomy.chest_depth_rib6_m, 1.0, 0.03) << depth;
  EXPECT_NEAR(width / b.anatomy.chest_width_m, 1.0, 0.03) << width;
  EXPECT_NEAR(depth, t.chestDepth, 1e-9);
  int hexes = 0;
  const double jmin = minCornerJacobian(b.mesh, &hexes);
  EXPECT_EQ(hexes, t.hexCount);
  EXPECT_GT(jmin, 0.0);
  // Node sets.
  std::set<int> heads;
  for (const auto& r : t.ribHeadNode)
    for (int n : r) heads.insert(n);
  EXPECT_EQ(heads.size(), 24u);
  for (int s = 0; s < 2; ++s) {
    EXPECT_NE(std::find(t.ribNodes[3][s].begin(), t.ribNodes[3][s].end(), t.accelerometerRib4[s]),
              t.ribNodes[3][s].end());
    EXPECT_NE(std::find(t.ribNodes[7][s].begin(), t.ribNodes[7][s].end(), t.accelerometerRib8[s]),
              t.ribNodes[7][s].end());
  }
  // Left accelerometers on the left (y > 0), right on the right.
  EXPECT_GT(b.mesh.X[3 * t.accelerometerRib4[0] + 1], 0.05);
  EXPECT_LT(b.mesh.X[3 * t.accelerometerRib8[1] + 1], -0.05);
  EXPECT_FALSE(t.chestBandRib4.empty());
  EXPECT_EQ(t.chestBandRib4.size(), t.chestBandRib10.size());
  EXPECT_GT(t.sternumNodes.size(), 8u);
  // Cartilage topology: every chain starts at its rib's distal end; 1–7 end on the sternum,
  // 8–10 on the chain of the rib above, 11–12 on no other structure.
  const std::set<int> sternum(t.sternumNodes.begin(), t.sternumNodes.end());
  for (int r = 0; r < 12; ++r)
    for (int s = 0; s < 2; ++s) {
      const auto& c = t.cartilageChains[r][s];
      ASSERT_GE(c.size(), 3u) << r;
      EXPECT_EQ(c.front(), t.ribNodes[r][s].back()) << r;
      if (r < 7) {
        EXPECT_EQ(sternum.count(c.back()), 1u) << r;
      }
      if (r >= 7 && r < 10) {
        const auto& above = t.cartilageChains[r - 1][s];
        EXPECT_NE(std::find(above.begin(), above.end(), c.back()), above.end()) << r;
      }
      if (r >= 10) {
        EXPECT_EQ(sternum.count(c.back()), 0u) << r;
      }
    }
  // The posterior bridge (tied to the spine by the body) holds no rib node, and sits behind
  // the vertebral bodies.
  std::set<int> ribSet;
  for (const auto& r : t.ribNodes)
    for (const auto& side : r) ribSet.insert(side.begin(), side.end());
  ASSERT_FALSE(t.posteriorNodes.empty());
  for (int n : t.posteriorNodes) {
    EXPECT_EQ(ribSet.count(n), 0u) << n;
    // at least 10 mm behind the body centre of the thoracic vertebra nearest in height
    double zbest = 1e9, xv = 0;
    for (std::size_t v = 0; v < b.anatomy.vertebra_names.size(); ++v) {
      if (b.anatomy.vertebra_names[v][0] != 'T') continue;
      const double dz = std::fabs(b.anatomy.vertebra_centre_G[v].z() - b.mesh.X[3 * n + 2]);
      if (dz < zbest) {
        zbest = dz;
        xv = b.anatomy.vertebra_centre_G[v].x();
      }
    }
    EXPECT_LT(b.mesh.X[3 * n], xv - 0.01) << n;
  }
  EXPECT_NO_THROW(t.part("rib6_left"));
  EXPECT_NO_THROW(t.part("thoracic_wall"));
  EXPECT_THROW(t.part("rib13_left"), InputError);
  // Skin quads point outward: at the anterior midline of the rib-4 ring the normal has +x.
  double beams = 0;
  for (const auto& blk : b.mesh.blocks)
    if (blk.type == fe::ElementType::kBeam2) beams += blk.size();
  EXPECT_EQ(static_cast<int>(beams), t.beamCount);
  RecordProperty("depth_mm", std::to_string(1e3 * depth));
  RecordProperty("width_mm", std::to_string(1e3 * width));
  std::printf("thorax %s: %d hexes, %d beams, %d nodes, mass %.2f kg (wall %.2f kg); depth %.1f mm, "
              "width %.1f mm; wall thickness front %.1f back %.1f side %.1f mm; min corner J %.3g\n",
              GetParam().c_str(), t.hexCount, t.beamCount, b.mesh.nodeCount(), b.mesh.totalMass(),
              t.tissueMass, 1e3 * depth, 1e3 * width, 1e3 * t.thicknessFront,
              1e3 * t.thicknessBack, 1e3 * t.thicknessSide, jmin);
  std::printf("thorax %s wall smoothing: least q %.3f -> %.3f, hexes with q < 1 %d -> %d, %d nodes moved, "
              "largest skin move %.1f mm\n",
              GetParam().c_str(), t.wallQualityBefore, t.wallQualityAfter, t.wallHexesBelowBefore,
              t.wallHexesBelowAfter, t.wallNodesMoved, 1e3 * t.wallSkinMaxMove_m);
}

INSTANTIATE_TEST_SUITE_P(Resolutions, ThoraxResolution, testing::Values("coarse", "standard"));

TEST(Thorax, TwoMillisecondRunWithRibHeadsFixedStaysFinite) {
  const Built b = build("coarse");
  fe::LoadCase lc;
  for (const auto& r : b.thorax.ribHeadNode)
    for (int n : r) {
      lc.fixed.push_back({n, -1});
      lc.fixedRotations.push_back({n, -1});
    }
  lc.gravity = {0, 0, -9.81};
  // A lateral push on the left chest (1 m/s on the left half of the skin) so the run is not
  // trivially at rest.
  for (int n : b.thorax.skinNodes)
    if (b.mesh.X[3 * n + 1] > 0.08) lc.initialVelocity.push_back({n, {0, -1.0, 0}});
  fe::SolverOptions so;
  so.threads = 1;
  fe::ExplicitSolver solver(b.mesh, lc, so);
  fe::State s = solver.initialState();
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_NO_THROW(solver.run(s, 2e-3));
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (double v : s.x) ASSERT_TRUE(std::isfinite(v));
  for (double v : s.v) ASSERT_TRUE(std::isfinite(v));
  EXPECT_LT(std::fabs(s.energy.errorFraction()), 0.05);
  const int cb = s.controlling.block;
  std::printf("thorax coarse 2 ms: %ld steps, dt %.3g s (part %s), energy error %.2e, %.2f s wall\n",
              s.steps, s.dt, cb >= 0 ? b.mesh.parts[b.mesh.blocks[cb].part].name.c_str() : "?",
              s.energy.errorFraction(), wall);
}

// The decomposition options (README "Why the frontal thorax is soft"): cartilageYoungs_Pa
// replaces the cartilage modulus of the `cartilage` choice (the joint keeps its 1 N·m/rad:
// I = k_θ l / E scales with it); ribFailureStress 0 makes the ribs plain elastic (no failure).
TEST(Thorax, CartilageModulusAndRibFailureOptionsReachTheMaterials) {
  const Anatomy a = male50Anatomy();
  auto built = [&](const ThoraxOptions& o, fe::Mesh& m) {
    fe::MeshBuilder mb;
    const ThoraxMesh t = buildThorax(mb, a, o);
    m = mb.build();
    return t;
  };
  auto youngs = [](const fe::Mesh& m, int part) {
    const auto* c = std::get_if<fe::MaterialCardOf<fe::LinearElastic>>(&m.materials[m.parts[part].material]);
    return c ? c->params.youngs : -1.0;
  };
  ThoraxOptions o;
  fe::Mesh m;
  ThoraxMesh t = built(o, m);
  EXPECT_DOUBLE_EQ(youngs(m, t.part("costal_cartilage")), 400e6);  // thesis 3.4
  const fe::SolidMaterial& bone = m.materials[m.parts[t.part("rib6_left")].material];
  ASSERT_NE(std::get_if<fe::MaterialCardOf<fe::ElasticFailure>>(&bone), nullptr);
  EXPECT_DOUBLE_EQ(std::get<fe::MaterialCardOf<fe::ElasticFailure>>(bone).params.failure_stress, 124.2e6);
  const double Ijoint400 = m.beamSections[m.parts[t.part("sternocostal_joint")].section].Iy;
  o.cartilageYoungs_Pa = 100e6;
  o.ribFailureStress = 0;
  t = built(o, m);
  EXPECT_DOUBLE_EQ(youngs(m, t.part("costal_cartilage")), 100e6);
  EXPECT_DOUBLE_EQ(youngs(m, t.part("sternocostal_joint")), 100e6);
  EXPECT_NEAR(m.beamSections[m.parts[t.part("sternocostal_joint")].section].Iy, 4 * Ijoint400, 1e-9 * Ijoint400);
  EXPECT_DOUBLE_EQ(youngs(m, t.part("rib6_left")), 26e9);  // plain elastic: no failure card
  o.cartilageYoungs_Pa = -1;
  fe::MeshBuilder mb;
  EXPECT_THROW(buildThorax(mb, a, o), InputError);
}

// ThoraxOptions::ribFracture (body key rib_fracture): "crack_closure" sets the bone card's
// ElasticFailure::Params::crack_closure for every rib and the sternum (one card, thorax_bone);
// the default "erode" leaves it off; another value, or "crack_closure" with the plasticity ribs,
// is an InputError.
TEST(Thorax, RibFractureOptionReachesTheRibAndSternumCard) {
  const Anatomy a = male50Anatomy();
  auto closure = [](const fe::Mesh& m, int part) {
    const auto* c = std::get_if<fe::MaterialCardOf<fe::ElasticFailure>>(&m.materials[m.parts[part].material]);
    return c ? (c->params.crack_closure ? 1 : 0) : -1;
  };
  for (const std::string law : {"erode", "crack_closure"}) {
    ThoraxOptions o;
    o.ribFracture = law;
    fe::MeshBuilder mb;
    const ThoraxMesh t = buildThorax(mb, a, o);
    const fe::Mesh m = mb.build();
    const int want = law == "crack_closure" ? 1 : 0;
    for (const char* part : {"rib1_left", "rib6_right", "rib10_left", "sternum_body", "manubrium"})
      EXPECT_EQ(closure(m, t.part(part)), want) << law << " " << part;
  }
  ThoraxOptions bad;
  bad.ribFracture = "closure";
  fe::MeshBuilder mb;
  EXPECT_THROW(buildThorax(mb, a, bad), InputError);
  bad.ribFracture = "crack_closure";
  bad.ribMaterial = "plasticity";
  fe::MeshBuilder mb2;
  EXPECT_THROW(buildThorax(mb2, a, bad), InputError);
}

// The rib model "plasticity_kindig_failure" (models/body): ribMaterial "plasticity" with
// ribPlasticFailureStrain = kKindigFailurePlasticStrain and ribErosionFraction =
// kErodeOnFirstFailedPoint reaches every rib part (FAIL, erosion at the first failed point) and
// NOT the sternum (Kemper's 1.81 %, all points); without them the ribs share the sternum's card.
TEST(Thorax, RibPlasticFailureStrainAndErosionReachTheRibsOnly) {
  const Anatomy a = male50Anatomy();
  auto fail = [](const fe::Mesh& m, int part) {
    const auto* c = std::get_if<fe::MaterialCardOf<fe::PiecewiseLinearPlasticity>>(&m.materials[m.parts[part].material]);
    return c ? c->params.fail_strain : -1.0;
  };
  const double kemper = 0.027 - 124.2e6 / 13.9e9;
  ThoraxOptions o;
  o.ribMaterial = "plasticity";
  {
    fe::MeshBuilder mb;
    const ThoraxMesh t = buildThorax(mb, a, o);
    const fe::Mesh m = mb.build();
    EXPECT_NEAR(fail(m, t.part("rib6_left")), kemper, 1e-15);
    EXPECT_EQ(m.parts[t.part("rib6_left")].material, m.parts[t.part("sternum_body")].material);
    EXPECT_EQ(m.parts[t.part("rib6_left")].erosionFraction, 1.0);
  }
  o.ribPlasticFailureStrain = kKindigFailurePlasticStrain;
  o.ribErosionFraction = kErodeOnFirstFailedPoint;
  fe::MeshBuilder mb;
  const ThoraxMesh t = buildThorax(mb, a, o);
  const fe::Mesh m = mb.build();
  for (int r = 1; r <= 12; ++r)
    for (const char* side : {"_left", "_right"}) {
      const int p = t.part("rib" + std::to_string(r) + side);
      EXPECT_DOUBLE_EQ(fail(m, p), kKindigFailurePlasticStrain) << r << side;
      EXPECT_EQ(m.parts[p].erosionFraction, kErodeOnFirstFailedPoint) << r << side;
    }
  for (const char* sternal : {"manubrium", "sternum_body", "xiphoid"}) {
    EXPECT_NEAR(fail(m, t.part(sternal)), kemper, 1e-15) << sternal;
    EXPECT_EQ(m.parts[t.part(sternal)].erosionFraction, 1.0) << sternal;
  }
  o.ribErosionFraction = 0.0;
  fe::MeshBuilder bad;
  EXPECT_THROW(buildThorax(bad, a, o), InputError);
}

// ThoraxOptions::wallElement "selective" (models/body thoracic_wall_element): the same mesh
// (nodes, connectivity, material) with the wall part's hexes selectively reduced; nothing else
// changes. An unknown value is an InputError naming the option.
TEST(Thorax, SelectiveWallElementChangesOnlyTheWallElementType) {
  const Anatomy a = male50Anatomy();
  ThoraxOptions o;
  fe::MeshBuilder mb1;
  const ThoraxMesh t1 = buildThorax(mb1, a, o);
  const fe::Mesh m1 = mb1.build();
  o.wallElement = "selective";
  fe::MeshBuilder mb2;
  const ThoraxMesh t2 = buildThorax(mb2, a, o);
  const fe::Mesh m2 = mb2.build();
  const int w = t1.part("thoracic_wall");
  EXPECT_EQ(m1.parts[w].type, fe::ElementType::kHex8OnePoint);
  EXPECT_EQ(m2.parts[t2.part("thoracic_wall")].type, fe::ElementType::kHex8Selective);
  EXPECT_EQ(m1.X, m2.X);
  ASSERT_EQ(m1.parts.size(), m2.parts.size());
  for (std::size_t p = 0; p < m1.parts.size(); ++p) {
    EXPECT_EQ(m1.parts[p].name, m2.parts[p].name);
    EXPECT_EQ(m1.parts[p].material, m2.parts[p].material);
    if (static_cast<int>(p) != w) {
      EXPECT_EQ(m1.parts[p].type, m2.parts[p].type) << m1.parts[p].name;
    }
  }
  ASSERT_EQ(m1.blocks.size(), m2.blocks.size());
  for (std::size_t b = 0; b < m1.blocks.size(); ++b) EXPECT_EQ(m1.blocks[b].conn, m2.blocks[b].conn);
  o.wallElement = "hex8_sri";
  fe::MeshBuilder bad;
  try {
    buildThorax(bad, a, o);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("wallElement"), std::string::npos) << e.what();
  }
}

TEST(Thorax, BadOptionsAreInputErrors) {
  const Anatomy a = male50Anatomy();
  fe::MeshBuilder mb;
  ThoraxOptions o;
  o.resolution = "fine";
  EXPECT_THROW(buildThorax(mb, a, o), InputError);
  o.resolution = "coarse";
  o.cartilage = "steel";
  EXPECT_THROW(buildThorax(mb, a, o), InputError);
  o.cartilage = "thesis";
  o.ribScale = 3.0;
  EXPECT_THROW(buildThorax(mb, a, o), InputError);
  o.ribScale = 1.0;
  o.ribMaterial = "wood";
  EXPECT_THROW(buildThorax(mb, a, o), InputError);
  o.ribMaterial = "plasticity";
  o.sternocostal = "glued";
  EXPECT_THROW(buildThorax(mb, a, o), InputError);
  o.sternocostal = "rigid";
  o.ribCortex_m = 0.01;  // thicker than the rib
  EXPECT_THROW(buildThorax(mb, a, o), InputError);
}

TEST(Thorax, RibElementArcLengthsRunHeadToEnd) {
  // Fracture location: every rib part's beams in order, with the arc length of their midpoints
  // from the head; the chain length against the Holcombe path length.
  const Built b = build("coarse");
  const ThoraxMesh& t = b.thorax;
  const auto ribs = readHolcombeRibs("M");
  for (int r = 0; r < 12; ++r)
    for (int s = 0; s < 2; ++s) {
      const auto& el = t.ribElements[r][s];
      const auto& arc = t.ribElementArcLength[r][s];
      const auto& frac = t.ribElementArcFraction[r][s];
      const std::string name = "rib" + std::to_string(r + 1) + (s == 0 ? "_left" : "_right");
      ASSERT_EQ(el.size() + 1, t.ribNodes[r][s].size()) << name;
      ASSERT_EQ(arc.size(), el.size());
      ASSERT_EQ(frac.size(), el.size());
      // The part's block holds exactly these elements in this order, element k joining rib
      // nodes k and k + 1.
      const int part = t.part(name);
      const fe::ElementBlock* blk = nullptr;
      for (const auto& bb : b.mesh.blocks)
        if (bb.part == part) blk = &bb;
      ASSERT_NE(blk, nullptr) << name;
      ASSERT_EQ(blk->elementIds, el) << name;
      double sum = 0;
      for (std::size_t k = 0; k < el.size(); ++k) {
        EXPECT_EQ(blk->conn[2 * k], t.ribNodes[r][s][k]);
        EXPECT_EQ(blk->conn[2 * k + 1], t.ribNodes[r][s][k + 1]);
        const int n0 = blk->conn[2 * k], n1 = blk->conn[2 * k + 1];
        double le = 0;
        for (int d = 0; d < 3; ++d) le += std::pow(b.mesh.X[3 * n1 + d] - b.mesh.X[3 * n0 + d], 2);
        le = std::sqrt(le);
        EXPECT_NEAR(arc[k], sum + 0.5 * le, 1e-12) << name << " element " << k;
        sum += le;
        EXPECT_NEAR(frac[k], arc[k] / t.ribLength[r][s], 1e-12);
        EXPECT_GT(frac[k], 0.0);
        EXPECT_LT(frac[k], 1.0);
        if (k > 0) {
          EXPECT_GT(arc[k], arc[k - 1]);
        }
      }
      EXPECT_NEAR(sum, t.ribLength[r][s], 1e-12);
      // The chord polyline of the Holcombe path: at most 3 % shorter than the path, never longer.
      const double Lp = ribPathLength(ribs[r]);
      EXPECT_LE(t.ribLength[r][s], Lp * (1 + 1e-9)) << name;
      EXPECT_GT(t.ribLength[r][s], 0.97 * Lp) << name;
      // Mirror image: the right side has the left side's arc lengths.
      if (s == 1) {
        for (std::size_t k = 0; k < el.size(); ++k) {
          EXPECT_NEAR(arc[k], t.ribElementArcLength[r][0][k], 1e-9);
        }
      }
    }
  std::printf("rib 6 left: L = %.1f mm, %zu elements, midpoints at s/L = %.3f .. %.3f\n",
              1e3 * t.ribLength[5][0], t.ribElements[5][0].size(), t.ribElementArcFraction[5][0].front(),
              t.ribElementArcFraction[5][0].back());
}

/// Largest over a 1.5 ms push of the sternum of the summed |moment| the cartilage puts on the
/// sternum-edge nodes of pairs 2–7 (both sides) [N·m], and how many joint elements were built.
struct JointLoad {
  double moment_Nm = 0;
  int jointElements = 0;
};
JointLoad sternalPush(const std::string& sternocostal) {
  Built b;
  b.anatomy = male50Anatomy();
  fe::MeshBuilder mb;
  ThoraxOptions o;
  o.sternocostal = sternocostal;
  b.thorax = buildThorax(mb, b.anatomy, o);
  b.mesh = mb.build();
  const ThoraxMesh& t = b.thorax;
  JointLoad out;
  for (const auto& pair : t.sternocostalJointElements)
    for (int e : pair) out.jointElements += e >= 0;
  // Rib heads fixed; the whole sternum translated posteriorly (−x) at 1 m/s (ramped over
  // 0.5 ms), its y, z and every rotation fixed: the sternum moves as a rigid body without
  // turning, so its own beams carry nothing and the moment at a sternum-edge node is the one
  // its cartilage (or joint) element transmits.
  fe::LoadCase lc;
  for (const auto& r : t.ribHeadNode)
    for (int n : r) {
      lc.fixed.push_back({n, -1});
      lc.fixedRotations.push_back({n, -1});
    }
  const std::set<int> sternum(t.sternumNodes.begin(), t.sternumNodes.end());
  for (int n : sternum) {
    lc.fixed.push_back({n, 1});
    lc.fixed.push_back({n, 2});
    lc.fixedRotations.push_back({n, -1});
    fe::PrescribedMotion pm;
    pm.node = n;
    pm.dof = 0;
    pm.curve = LoadCurve({0.0, 0.5e-3, 1.0}, {0.0, -1.0, -1.0});
    lc.prescribed.push_back(pm);
  }
  fe::SolverOptions so;
  so.threads = 1;
  fe::ExplicitSolver solver(b.mesh, lc, so);
  fe::State s = solver.initialState();
  while (s.time < 1.5e-3) {
    solver.step(s);
    double m = 0;
    for (int r = 1; r < 7; ++r)
      for (int side = 0; side < 2; ++side) {
        const int n = t.cartilageChains[r][side].back();
        m += std::sqrt(s.mInt[3 * n] * s.mInt[3 * n] + s.mInt[3 * n + 1] * s.mInt[3 * n + 1] +
                       s.mInt[3 * n + 2] * s.mInt[3 * n + 2]);
      }
    out.moment_Nm = std::max(out.moment_Nm, m);
  }
  for (double v : s.x) EXPECT_TRUE(std::isfinite(v));
  return out;
}

TEST(Thorax, CompliantSternocostalJointsCarryLessMoment) {
  const JointLoad rigid = sternalPush("rigid"), compliant = sternalPush("compliant");
  EXPECT_EQ(rigid.jointElements, 0);
  EXPECT_EQ(compliant.jointElements, 12);
  EXPECT_GT(rigid.moment_Nm, 0.05);  // the rigid connection does carry a moment
  // The near-pin's rotational stiffness (1 N·m/rad) is about 14× below the cartilage element it
  // replaces: the moment across the joints must drop by well over half.
  EXPECT_LT(compliant.moment_Nm, 0.3 * rigid.moment_Nm);
  RecordProperty("moment_rigid_Nm", std::to_string(rigid.moment_Nm));
  RecordProperty("moment_compliant_Nm", std::to_string(compliant.moment_Nm));
  std::printf("sternal push 1.5 ms: summed |moment| across the sternocostal joints 2-7: rigid %.3f "
              "N m, compliant %.3f N m\n", rigid.moment_Nm, compliant.moment_Nm);
}

TEST(Thorax, SternocostalJointElementsAreTheLastCartilageElements) {
  const Anatomy a = male50Anatomy();
  fe::MeshBuilder mb;
  ThoraxOptions o;
  o.sternocostal = "compliant";
  const ThoraxMesh t = buildThorax(mb, a, o);
  const fe::Mesh m = mb.build();
  const int part = t.part("sternocostal_joint");
  const fe::ElementBlock* blk = nullptr;
  for (const auto& bb : m.blocks)
    if (bb.part == part) blk = &bb;
  ASSERT_NE(blk, nullptr);
  ASSERT_EQ(blk->size(), 12);
  const std::set<int> sternum(t.sternumNodes.begin(), t.sternumNodes.end());
  for (int r = 1; r < 7; ++r)
    for (int s = 0; s < 2; ++s) {
      const int id = t.sternocostalJointElements[r - 1][s];
      const auto it = std::find(blk->elementIds.begin(), blk->elementIds.end(), id);
      ASSERT_NE(it, blk->elementIds.end()) << r;
      const std::size_t k = static_cast<std::size_t>(it - blk->elementIds.begin());
      const auto& c = t.cartilageChains[r][s];
      EXPECT_EQ(blk->conn[2 * k], c[c.size() - 2]);
      EXPECT_EQ(blk->conn[2 * k + 1], c.back());
      EXPECT_EQ(sternum.count(c.back()), 1u);
    }
  // Pair 1 stays rigid: its last cartilage element is an ordinary cartilage beam.
  for (int s = 0; s < 2; ++s) {
    const auto& c = t.cartilageChains[0][s];
    const int pc = t.part("costal_cartilage");
    bool found = false;
    for (const auto& bb : m.blocks)
      if (bb.part == pc)
        for (int k = 0; k < bb.size(); ++k)
          found = found || (bb.conn[2 * k] == c[c.size() - 2] && bb.conn[2 * k + 1] == c.back());
    EXPECT_TRUE(found) << "side " << s;
  }
  const auto& sec = m.beamSections[m.parts[part].section];
  const auto& cart = m.beamSections[m.parts[t.part("costal_cartilage")].section];
  EXPECT_NEAR(sec.area, cart.area, 1e-12);  // axial stiffness kept
  EXPECT_LT(sec.Iz, 0.2 * cart.Iz);          // bending stiffness cut
}

TEST(Thorax, WiderRibsThinTheLateralWall) {
  // The sensitivity option: 10 % larger ribs still mesh, still meet depth and width, and leave a
  // thinner lateral wall.
  const Anatomy a = male50Anatomy();
  fe::MeshBuilder m1, m2;
  ThoraxOptions o;
  const ThoraxMesh base = buildThorax(m1, a, o);
  o.ribScale = 1.1;
  const ThoraxMesh wide = buildThorax(m2, a, o);
  const fe::Mesh mesh = m2.build();
  int hexes = 0;
  EXPECT_GT(minCornerJacobian(mesh, &hexes), 0.0);
  EXPECT_LT(wide.thicknessSide, base.thicknessSide - 0.005);
  EXPECT_NEAR(wide.chestWidth / a.chest_width_m, 1.0, 0.03);
  EXPECT_NEAR(wide.chestDepth / a.chest_depth_rib6_m, 1.0, 0.03);
  std::printf("ribScale 1.1: wall thickness front %.1f back %.1f side %.1f mm, wall %.2f kg\n",
              1e3 * wide.thicknessFront, 1e3 * wide.thicknessBack, 1e3 * wide.thicknessSide,
              wide.tissueMass);
}


// ---- Scapular recess (ThoraxOptions::scapularRecess, models/shoulder's FE scapula) ----------

/// A stand-in for the blade models/shoulder passes (scapularRecess()): points 15 mm out from the
/// inner surface (toward the skin) over the back of the left cage, 70–100 mm from the midline
/// between the T3 and T7 levels (where the scapula lies), taken on the unrecessed thorax.
ThoraxOptions::ScapularRecess testRecess(const fe::Mesh& m0, const ThoraxMesh& t0, const Anatomy& a) {
  auto V = [&](const std::string& n) { return a.vertebra_centre_G[a.vertebraIndex(n)]; };
  auto X = [&](int n) { return Vec3(m0.X[3 * n], m0.X[3 * n + 1], m0.X[3 * n + 2]); };
  ThoraxOptions::ScapularRecess r;
  // (cell centres, so that each point lies inside one cell and the two sides match exactly)
  std::map<int, int> skinOf;
  for (std::size_t k = 0; k < t0.innerNodes.size(); ++k) skinOf[t0.innerNodes[k]] = t0.skinNodes[k];
  for (const auto& q4 : t0.innerQuads) {
    Vec3 p = Vec3::Zero(), d = Vec3::Zero();
    for (int n : q4) p += 0.25 * X(n), d += X(skinOf.at(n)) - X(n);
    if (p.y() < 0.07 || p.y() > 0.10 || p.z() > V("T3").z() || p.z() < V("T7").z() || d.x() > 0) continue;
    const Vec3 b = p + 0.015 * d.normalized();
    r.points_m.push_back({b.x(), b.y(), b.z()});
  }
  r.floorDepth_m = 0.009;
  return r;
}

TEST(ThoraxScapularRecess, FloorAtItsDepthDimensionsKeptHexesValid) {
  const Anatomy a = male50Anatomy();
  for (const std::string res : {"coarse", "standard"}) {
    fe::MeshBuilder mb0, mb1;
    ThoraxOptions o;
    o.resolution = res;
    // The recess rule on the straight offset (the wall's quality smoothing, which may turn the
    // floor nodes, is WallSmoothing below).
    o.smoothWall = false;
    const ThoraxMesh t0 = buildThorax(mb0, a, o);
    const fe::Mesh m0 = mb0.build();
    o.scapularRecess = testRecess(m0, t0, a);
    ASSERT_GT(o.scapularRecess->points_m.size(), 2u) << res;
    const ThoraxMesh t1 = buildThorax(mb1, a, o);
    const fe::Mesh m1 = mb1.build();
    // Same topology: only outer nodes move.
    ASSERT_EQ(m0.nodeCount(), m1.nodeCount());
    EXPECT_EQ(t0.hexCount, t1.hexCount);
    EXPECT_EQ(t0.recessCells[0], 0);
    EXPECT_GT(t1.recessCells[0], 3) << res;
    EXPECT_EQ(t1.recessCells[0], t1.recessCells[1]);
    ASSERT_EQ(t1.recessFloorNodes[0].size(), t1.recessFloorNodes[1].size());
    // Each floor node lies floorDepth_m along its ring's horizontal normal from its inner node:
    // the skin node k of skinNodes sits over innerNodes[k].
    std::map<int, int> innerOf;
    for (std::size_t k = 0; k < t1.skinNodes.size(); ++k) innerOf[t1.skinNodes[k]] = t1.innerNodes[k];
    int moved = 0;
    for (int side = 0; side < 2; ++side)
      for (int n : t1.recessFloorNodes[side]) {
        const Vec3 p(m1.X[3 * n], m1.X[3 * n + 1], m1.X[3 * n + 2]);
        const int in = innerOf.at(n);
        const Vec3 q(m1.X[3 * in], m1.X[3 * in + 1], m1.X[3 * in + 2]);
        EXPECT_NEAR((p - q).norm(), 0.009, 1e-9);
        EXPECT_NEAR(p.z(), q.z(), 1e-12);   // horizontal normal
        EXPECT_LT(p.x(), a.vertebra_centre_G[a.vertebraIndex("T6")].x() + 0.05);  // on the back
        EXPECT_GT(side == 0 ? p.y() : -p.y(), 0.0);
        ++moved;
      }
    // The other skin nodes and every inner (rib, cartilage, sternum) node did not move (the
    // standard mesh's mid-layer nodes follow the floor).
    std::set<int> floor(t1.recessFloorNodes[0].begin(), t1.recessFloorNodes[0].end());
    floor.insert(t1.recessFloorNodes[1].begin(), t1.recessFloorNodes[1].end());
    EXPECT_EQ(static_cast<int>(floor.size()), moved);
    std::vector<int> still(t1.innerNodes);
    for (int n : t1.skinNodes)
      if (!floor.count(n)) still.push_back(n);
    for (int n : still)
      for (int d = 0; d < 3; ++d) ASSERT_EQ(m0.X[3 * n + d], m1.X[3 * n + d]) << n;
    // Dimensions (the calibration targets): the recess is off the section's extremes.
    // Dimensions: the built skin section (the recess may notch it) still within 3 % of the
    // targets, as MeetsChestDepthAndWidthWithValidHexes, and the reported values are the built ones.
    const auto e = sectionExtent(m1.X, t1.skinQuads, a.chest_level_z_m);
    EXPECT_NEAR((e[1] - e[0]) / a.chest_depth_rib6_m, 1.0, 0.03) << res;
    EXPECT_NEAR((e[3] - e[2]) / a.chest_width_m, 1.0, 0.03) << res;
    EXPECT_NEAR(t1.chestDepth, e[1] - e[0], 1e-9);
    EXPECT_NEAR(t1.chestWidth, e[3] - e[2], 1e-9);
    std::printf("scapular recess (%s): chest depth %.1f -> %.1f mm, width %.1f -> %.1f mm\n", res.c_str(),
                1e3 * t0.chestDepth, 1e3 * t1.chestDepth, 1e3 * t0.chestWidth, 1e3 * t1.chestWidth);
    // Mass: the recess takes wall tissue out (the shoulder's layer on the blade puts most back).
    EXPECT_LT(t1.tissueMass, t0.tissueMass);
    int hexes = 0;
    EXPECT_GT(minCornerJacobian(m1, &hexes), 0.0) << res;
    std::printf("scapular recess (%s): %d cells per side, %zu floor nodes per side; wall %.3f -> %.3f kg\n",
                res.c_str(), t1.recessCells[0], t1.recessFloorNodes[0].size(), t0.tissueMass, t1.tissueMass);
  }
  fe::MeshBuilder mb0;
  const ThoraxMesh t0 = buildThorax(mb0, a, {});
  ThoraxOptions bad;
  bad.scapularRecess = testRecess(mb0.build(), t0, a);
  bad.scapularRecess->floorDepth_m = 0.2;  // thicker than the wall
  fe::MeshBuilder mb;
  EXPECT_THROW(buildThorax(mb, a, bad), InputError);
  bad.scapularRecess->floorDepth_m = 0.009;
  bad.scapularRecess->points_m.clear();
  EXPECT_THROW(buildThorax(mb, a, bad), InputError);
}

// The wall's quality smoothing (ThoraxOptions::smoothWall, thoracic_wall.cpp): against the
// straight offset (smoothWall = false) of the same options, with and without the scapular recess,
// at both resolutions: the straight offset has hexes outside the limits of
// models/body/mesh_quality.h (normalised quality q < 1, hex_smooth.h; the diagnosis of
// models/thorax/README.md "Wall mesh quality at the neck"), the smoothed wall none; every inner
// node (rib, cartilage, sternum, inner surface) is where it was; every recess floor node is
// still floorDepth_m from its inner node; the wall is mirror-symmetric; the chest section (the
// calibration target) moves < 1 mm.
TEST(ThoraxWallSmoothing, BringsEveryWallHexWithinTheLimitsKeepingTheCage) {
  const Anatomy a = male50Anatomy();
  for (const std::string res : {"coarse", "standard"})
    for (const bool recess : {false, true}) {
      SCOPED_TRACE(res + (recess ? " with recess" : ""));
      ThoraxOptions o;
      o.resolution = res;
      if (recess) {
        fe::MeshBuilder mbr;
        const ThoraxMesh tr = buildThorax(mbr, a, o);
        o.scapularRecess = testRecess(mbr.build(), tr, a);
      }
      fe::MeshBuilder mb0, mb1;
      o.smoothWall = false;
      const ThoraxMesh t0 = buildThorax(mb0, a, o);
      o.smoothWall = true;
      const ThoraxMesh t1 = buildThorax(mb1, a, o);
      const fe::Mesh m0 = mb0.build(), m1 = mb1.build();
      ASSERT_EQ(m0.nodeCount(), m1.nodeCount());
      auto wallQ = [](const fe::Mesh& m, const ThoraxMesh& t, int& below) {
        double qmin = 1e300;
        below = 0;
        for (const auto& b : m.blocks) {
          if (b.part != t.part("thoracic_wall")) continue;
          for (int e = 0; e < b.size(); ++e) {
            std::array<Eigen::Vector3d, 8> x;
            for (int i = 0; i < 8; ++i) x[i] = Eigen::Vector3d(&m.X[3 * b.conn[8 * e + i]]);
            const double q = hexQualityScore(x);
            qmin = std::min(qmin, q);
            below += q < 1 ? 1 : 0;
          }
        }
        return qmin;
      };
      int below0 = 0, below1 = 0;
      const double q0 = wallQ(m0, t0, below0), q1 = wallQ(m1, t1, below1);
      EXPECT_GT(below0, 0);  // the diagnosis: the straight offset is outside the limits somewhere
      EXPECT_LT(q0, 1.0);
      EXPECT_EQ(below1, 0);
      EXPECT_GE(q1, 1.0);
      EXPECT_EQ(t1.wallHexesBelowBefore, below0);
      EXPECT_EQ(t1.wallHexesBelowAfter, 0);
      EXPECT_NEAR(t1.wallQualityBefore, q0, 1e-12);
      // Inner nodes did not move (bitwise).
      for (int n : t1.innerNodes)
        for (int d = 0; d < 3; ++d) ASSERT_EQ(m0.X[3 * n + d], m1.X[3 * n + d]) << n;
      for (int n : t1.sternumNodes)
        for (int d = 0; d < 3; ++d) ASSERT_EQ(m0.X[3 * n + d], m1.X[3 * n + d]) << n;
      // Floor nodes at floorDepth_m from their inner node.
      std::map<int, int> innerOf;
      for (std::size_t k = 0; k < t1.skinNodes.size(); ++k) innerOf[t1.skinNodes[k]] = t1.innerNodes[k];
      for (int side = 0; side < 2; ++side)
        for (int n : t1.recessFloorNodes[side]) {
          const Eigen::Vector3d p(&m1.X[3 * n]), q(&m1.X[3 * innerOf.at(n)]);
          EXPECT_NEAR((p - q).norm(), o.scapularRecess->floorDepth_m, 1e-9);
        }
      // Mirror symmetry: skin ring r runs j = 0..N−1 from the posterior midline, node (r, j)
      // mirrors (r, N − j).
      const int N = static_cast<int>(t1.chestBandRib4.size());
      for (std::size_t k = 0; k < t1.skinNodes.size(); ++k) {
        const int r = static_cast<int>(k) / N, j = static_cast<int>(k) % N;
        const int n = t1.skinNodes[k], mirror = t1.skinNodes[static_cast<std::size_t>(r * N + (N - j) % N)];
        EXPECT_NEAR(m1.X[3 * n], m1.X[3 * mirror], 1e-12);
        EXPECT_NEAR(m1.X[3 * n + 1], -m1.X[3 * mirror + 1], 1e-12);
        EXPECT_NEAR(m1.X[3 * n + 2], m1.X[3 * mirror + 2], 1e-12);
      }
      EXPECT_NEAR(t1.chestDepth, t0.chestDepth, 1e-3);
      EXPECT_NEAR(t1.chestWidth, t0.chestWidth, 1e-3);
      std::printf("wall smoothing (%s%s): q %.3f -> %.3f, %d -> %d hexes below, %d nodes moved, largest skin "
                  "move %.1f mm, wall %.3f -> %.3f kg, chest depth %.1f -> %.1f mm, width %.1f -> %.1f mm\n",
                  res.c_str(), recess ? ", recess" : "", q0, q1, below0, below1, t1.wallNodesMoved,
                  1e3 * t1.wallSkinMaxMove_m, t0.tissueMass, t1.tissueMass, 1e3 * t0.chestDepth,
                  1e3 * t1.chestDepth, 1e3 * t0.chestWidth, 1e3 * t1.chestWidth);
    }
}

}  // namespace
}  // namespace costa::models
