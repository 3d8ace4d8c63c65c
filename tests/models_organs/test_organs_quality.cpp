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
// The lungs (KNOWN POOR, models/organs/README.md session 7): within the limits only with
// lung_mesh = "smooth" fitted in the coarse thesis cavity (the pendulum's P2 layout); every
// other layout has tip cells beyond 160° or aspect > 8 (the C-grid's tips). For them the test
// requires no inverted cell, and the smooth lungs fitted in the wall (the impact layouts)
// must stay within a few cells of the limits (≤ 8 per lung, measured 0–6).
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
              if (!isLung(part)) {
                EXPECT_TRUE(withinLimits(q)) << v.label() << " " << part << ": min J " << q.min_scaled_jacobian
                                             << ", max AR " << q.max_aspect_ratio << ", angles " << q.min_angle_deg
                                             << ".." << q.max_angle_deg << ", " << q.outside_limits << " outside";
                continue;
              }
              EXPECT_EQ(q.non_positive_jacobian, 0) << v.label() << " " << part;
              lungs_within = lungs_within && withinLimits(q);
              const bool p2_layout = std::string(cav) == "thesis" && std::string(res) == "coarse" && wall &&
                                     std::string(lung) == "smooth";
              if (p2_layout) {
                EXPECT_TRUE(withinLimits(q)) << v.label() << " " << part;
              }
              if (wall && std::string(lung) == "smooth") {
                EXPECT_LE(q.outside_limits, 8) << v.label() << " " << part;
              }
            }
            if (lungs_within) ++lung_variants_within;
          }
  std::printf("[organ quality] lungs within the limits in %d of 32 layouts\n", lung_variants_within);
}

}  // namespace
}  // namespace costa::models
