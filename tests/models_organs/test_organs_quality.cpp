// Every organ part within the mesh-quality limits of issue #6 (models/body/mesh_quality.h:
// scaled Jacobian ≥ 0.3, aspect ratio ≤ 8, face angles 20–160°; QualityLimits' defaults), in
// both cavity layouts, both resolutions, in the landmark envelope and fitted in the thoracic
// wall (OrganOptions::wall), for both lung meshes and both vessel bloods. Each variant prints
// its per-part table (elements, min scaled Jacobian, max aspect, angle range, elements outside
// the limits) and its organ masses and volumes.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <string>

#include "deformable/mesh.h"
#include "models/body/mesh_quality.h"
#include "models/thorax/hex_smooth.h"
#include "models/organs/organs.h"
#include "models/skeleton/anatomy.h"
#include "models/thorax/thoracic_wall.h"

namespace costa::models {
namespace {

struct Variant {
  std::string cavity, resolution, lung_mesh, vessel_blood;
  bool wall = false;
  std::string label() const {
    return cavity + "/" + resolution + (wall ? "/wall" : "/landmarks") + "/lung=" + lung_mesh +
           "/vessels=" + vessel_blood;
  }
};

struct Result {
  std::map<std::string, PartQuality> quality;  ///< organ parts only
  std::map<std::string, double> part_mass_kg;
};

Result measure(const Variant& v) {
  fe::MeshBuilder b;
  const Anatomy an = male50Anatomy();
  ThoraxMesh th;
  OrganOptions oo;
  oo.cavity = v.cavity;
  oo.resolution = v.resolution;
  oo.lung_mesh = v.lung_mesh;
  oo.vessel_blood = v.vessel_blood;
  if (v.wall) {
    ThoraxOptions to;
    to.resolution = v.resolution;
    to.cartilage = v.cavity == "thesis" ? "thesis" : "literature";
    th = buildThorax(b, an, to);
    oo.wall = &th;
  }
  const OrgansMesh organs = buildOrgans(b, an, oo);
  const fe::Mesh mesh = b.build();
  Result r;
  r.part_mass_kg = organs.part_mass_kg;
  for (const auto& q : meshQuality(mesh)) {
    if (!organs.part.count(q.part)) continue;
    r.quality[q.part] = q;
    std::printf("[organ quality %s] %-12s %5d el  min J %.3f  max AR %5.2f  angles %5.1f..%5.1f deg  outside %d\n",
                v.label().c_str(), q.part.c_str(), q.elements, q.min_scaled_jacobian, q.max_aspect_ratio,
                q.min_angle_deg, q.max_angle_deg, q.outside_limits);
  }
  // Where the worst cells are (the centroid of every organ element outside the limits, the
  // first 3 per part): what to look at when a part fails.
  const QualityLimits lim;
  for (const auto& blk : mesh.blocks) {
    if (!organs.part.count(mesh.parts[blk.part].name)) continue;
    int shown = 0;
    for (int e = 0; e < blk.size() && shown < 3; ++e) {
      const ElementQuality q = elementQuality(blk, e, mesh.X);
      if (q.scaled_jacobian >= lim.min_scaled_jacobian && q.aspect_ratio <= lim.max_aspect_ratio &&
          q.min_angle_deg >= lim.min_angle_deg && q.max_angle_deg <= lim.max_angle_deg)
        continue;
      const int nn = blk.nodesPerElement;
      double c[3] = {0, 0, 0};
      for (int k = 0; k < nn; ++k)
        for (int d = 0; d < 3; ++d) c[d] += mesh.X[3 * blk.conn[e * nn + k] + d] / nn;
      std::printf("[organ quality %s]   %-12s element %d at (%.3f, %.3f, %.3f) m: J %.3f AR %.2f angles %.1f..%.1f\n",
                  v.label().c_str(), mesh.parts[blk.part].name.c_str(), e, c[0], c[1], c[2], q.scaled_jacobian,
                  q.aspect_ratio, q.min_angle_deg, q.max_angle_deg);
      ++shown;
    }
  }
  for (const auto& [name, m] : organs.organ_mass)
    std::printf("[organ mass %s] %-12s %.4f kg\n", v.label().c_str(), name.c_str(), m.model_kg);
  return r;
}

bool withinLimits(const PartQuality& q) {
  const QualityLimits lim;
  return q.non_positive_jacobian == 0 && q.outside_limits == 0 && q.min_scaled_jacobian >= lim.min_scaled_jacobian &&
         q.max_aspect_ratio <= lim.max_aspect_ratio && q.min_angle_deg >= lim.min_angle_deg &&
         q.max_angle_deg <= lim.max_angle_deg;
}

bool isLung(const std::string& part) { return part == "left_lung" || part == "right_lung"; }

// Every organ part but the lungs within the limits in all 32 layouts: the heart, its blood,
// the aorta and SVC (butterfly sections; solid blood and the fluid cavities' capped walls) and
// the diaphragm (butterfly disc). Before session 7 the vessels' square sections (162–169°
// corners), the diaphragm's square disc (172–175°, J 0.08–0.13) and the aorta's tilted distal
// section (J down to −0.25 with 16 mm stations) failed here.
//
// The lungs too, in all 32 layouts (session 9, models/organs/README.md "Mesh quality, session
// 9": the tip rounds widen a sliding tip). On 0fdf24e (session 8) the C-grid lungs at standard
// resolution in the landmark envelope kept 11 (thesis, left) and 13 + 8 (filled) anterior-tip
// cells outside (aspect to 14), so this fails there (28 of 32 layouts within); on 607fa2d the
// lungs were outside in 30 of 32.
TEST(OrgansQualityLimits, EveryOrganPartInEveryLayout) {
  int lung_variants_within = 0;
  for (const char* cav : {"thesis", "filled"})
    for (const char* res : {"coarse", "standard"})
      for (const bool wall : {false, true})
        for (const char* lung : {"cgrid", "smooth"})
          for (const char* vessels : {"solid", "fluid_cavity"}) {
            const Variant v{cav, res, lung, vessels, wall};
            const Result r = measure(v);
            EXPECT_FALSE(r.quality.empty()) << v.label();
            bool lungs_within = true;
            for (const auto& [part, q] : r.quality) {
              const std::string what = v.label() + " " + part + ": min J " + std::to_string(q.min_scaled_jacobian) +
                                       ", max AR " + std::to_string(q.max_aspect_ratio) + ", angles " +
                                       std::to_string(q.min_angle_deg) + ".." + std::to_string(q.max_angle_deg) + ", " +
                                       std::to_string(q.outside_limits) + " outside";
              if (!isLung(part)) {
                EXPECT_TRUE(withinLimits(q)) << what;
                continue;
              }
              EXPECT_EQ(q.non_positive_jacobian, 0) << what;
              EXPECT_TRUE(withinLimits(q)) << what;
              lungs_within = lungs_within && withinLimits(q);
            }
            if (lungs_within) ++lung_variants_within;
          }
  std::printf("[organ quality] lungs within the limits in %d of 32 layouts\n", lung_variants_within);
  EXPECT_EQ(lung_variants_within, 32);
}


// The smoother (models/thorax/hex_smooth.h) on a 2 × 2 × 1 block of 10 mm cubes whose middle
// column of nodes (x = y = 10 mm) is pushed 8 mm toward a corner: three of the four cells
// are then outside the limits (q < 1: sharp or flat corners, short edges). Free to move in its plane, the column
// goes back to where every cell is within the limits; with moves refused nothing moves; the
// worst quality never falls.
TEST(OrgansHexSmooth, RestoresASkewedBlockAndRespectsTheMovePredicate) {
  std::vector<Eigen::Vector3d> x;
  auto id = [](int i, int j, int k) { return (k * 3 + j) * 3 + i; };
  for (int k = 0; k <= 1; ++k)
    for (int j = 0; j <= 2; ++j)
      for (int i = 0; i <= 2; ++i) x.emplace_back(0.01 * i, 0.01 * j, 0.01 * k);
  for (int k = 0; k <= 1; ++k) x[id(1, 1, k)] += Eigen::Vector3d(0.008, 0.008, 0);
  std::vector<std::array<int, 8>> hexes;
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i)
      hexes.push_back({id(i, j, 0), id(i + 1, j, 0), id(i + 1, j + 1, 0), id(i, j + 1, 0), id(i, j, 1),
                       id(i + 1, j, 1), id(i + 1, j + 1, 1), id(i, j + 1, 1)});
  auto worst = [&](const std::vector<Eigen::Vector3d>& p) {
    double w = 1e300;
    for (const auto& h : hexes) {
      std::array<Eigen::Vector3d, 8> c;
      for (int q = 0; q < 8; ++q) c[q] = p[h[q]];
      w = std::min(w, hexQualityScore(c));
    }
    return w;
  };
  const double before = worst(x);
  ASSERT_LT(before, 1.0);
  const std::vector<Eigen::Vector3d> x0 = x;
  std::vector<Eigen::Vector3d> frozen = x;
  const HexSmoothReport none = smoothHexes(frozen, hexes, [](int, Eigen::Vector3d&, const std::vector<Eigen::Vector3d>&) { return false; });
  EXPECT_EQ(none.moves, 0);
  for (std::size_t n = 0; n < x.size(); ++n) EXPECT_EQ((frozen[n] - x0[n]).norm(), 0.0);
  // only the middle column may move (the block's outer nodes are its boundary)
  const HexSmoothReport rep = smoothHexes(x, hexes, [&](int n, Eigen::Vector3d&, const std::vector<Eigen::Vector3d>&) {
    return n == id(1, 1, 0) || n == id(1, 1, 1);
  });
  EXPECT_GT(rep.moves, 0);
  EXPECT_GE(rep.below_before, 3);
  EXPECT_EQ(rep.below_after, 0);
  EXPECT_GE(worst(x), 1.0);
  EXPECT_GE(rep.min_q_after, rep.min_q_before);
  for (std::size_t n = 0; n < x.size(); ++n) {
    EXPECT_NEAR(x[n].z(), x0[n].z(), 1e-15);  // keep_z
    if (static_cast<int>(n) != id(1, 1, 0) && static_cast<int>(n) != id(1, 1, 1)) {
      EXPECT_EQ((x[n] - x0[n]).norm(), 0.0);
    }
  }
}

}  // namespace
}  // namespace costa::models
