// Mesh quality measures on elements with known values; the thoracic wall within the limits.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "body_test_util.h"
#include "deformable/material_set.h"
#include "models/body/hybrid_body.h"
#include "models/body/mesh_quality.h"

using namespace costa;

namespace {
fe::Mesh oneHex(const std::vector<std::array<double, 3>>& p) {
  fe::MeshBuilder b;
  const int m = b.addMaterial("e", fe::MaterialCardOf<fe::LinearElastic>{fe::LinearElastic::Params{1000, 1e6, 0.3}});
  fe::Part part;
  part.name = "hex";
  part.material = m;
  const int pid = b.addPart(part);
  std::vector<int> n;
  for (const auto& x : p) n.push_back(b.addNode(x[0], x[1], x[2]));
  b.addElement(pid, n);
  return b.build();
}
}  // namespace

TEST(MeshQuality, CubeBoxAndShearedHex) {
  const auto cube = models::meshQuality(oneHex({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}}));
  ASSERT_EQ(cube.size(), 1u);
  EXPECT_NEAR(cube[0].min_scaled_jacobian, 1.0, 1e-12);
  EXPECT_NEAR(cube[0].max_aspect_ratio, 1.0, 1e-12);
  EXPECT_NEAR(cube[0].min_angle_deg, 90.0, 1e-9);
  EXPECT_EQ(cube[0].outside_limits, 0);
  // A 1 x 1 x 10 box: aspect 10 (over the limit 8), still a perfect Jacobian.
  const auto box = models::meshQuality(oneHex({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 10}, {1, 0, 10}, {1, 1, 10}, {0, 1, 10}}));
  EXPECT_NEAR(box[0].max_aspect_ratio, 10.0, 1e-12);
  EXPECT_EQ(box[0].outside_limits, 1);
  // Top face sheared by 1 along x: corner Jacobian = cos 45° = 0.7071, angles 45°/135°.
  const auto sh = models::meshQuality(oneHex({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {1, 0, 1}, {2, 0, 1}, {2, 1, 1}, {1, 1, 1}}));
  EXPECT_NEAR(sh[0].min_scaled_jacobian, std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(sh[0].min_angle_deg, 45.0, 1e-9);
  EXPECT_NEAR(sh[0].max_angle_deg, 135.0, 1e-9);
}

TEST(MeshQuality, FoldedCornerIsNonPositive) {
  // Node 6 pulled through the element past node 0's side: total volume still > 0 (the builder
  // accepts it) but corner 6 is inverted.
  const auto q = models::meshQuality(oneHex({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {0.2, 0.2, 0.2}, {0, 1, 1}}));
  EXPECT_LE(q[0].min_scaled_jacobian, 0.0);
  EXPECT_EQ(q[0].non_positive_jacobian, 1);
}

// ---------------------------------------------------------------------------------------------
// The thoracic wall of the hybrid body (models/thorax buildThorax, with the scapular recess the
// body's FE scapula gets) within the quality limits of mesh_quality.h, at coarse and standard.
// Before the neck fix (branch "neck", 2026-12-15) the coarse wall had 12 of 252 hexes outside
// (min scaled Jacobian 0.159) and the standard 86 of 1 872 (0.049, aspect 9.7, angles 10–166°);
// every bad hex is printed with its grid position (ring r, position j, layer k of
// thoracic_wall.cpp: element index ((r N) + j) L + k).
namespace {
void expectWallWithinLimits(const std::string& resolution) {
  models::BodyOptions o;
  o.deformable = {"thorax"};
  o.resolution = resolution;
  const models::HybridBody b = models::buildHybridBody(o, models::body_test::tempDir("wallq_" + resolution));
  // Grid of thoracic_wall.cpp (Res): N ring positions, L layers.
  const int N = resolution == "coarse" ? 28 : 52, L = resolution == "coarse" ? 1 : 2;
  const models::QualityLimits lim;
  int found = 0, bad = 0;
  double jmin = 1;
  for (const auto& blk : b.mesh.blocks) {
    if (b.mesh.parts[static_cast<std::size_t>(blk.part)].name != "thoracic_wall") continue;
    ++found;
    for (int e = 0; e < blk.size(); ++e) {
      const models::ElementQuality q = models::elementQuality(blk, e, b.mesh.X);
      jmin = std::min(jmin, q.scaled_jacobian);
      const bool out = !(q.scaled_jacobian >= lim.min_scaled_jacobian) || !(q.aspect_ratio <= lim.max_aspect_ratio) ||
                       !(q.min_angle_deg >= lim.min_angle_deg) || !(q.max_angle_deg <= lim.max_angle_deg);
      if (!out) continue;
      ++bad;
      double c[3] = {0, 0, 0};
      for (int i = 0; i < 8; ++i)
        for (int d = 0; d < 3; ++d) c[d] += b.mesh.X[3 * blk.conn[8 * e + i] + d] / 8;
      std::printf("[wall %s] element %4d (r %2d j %2d k %d) at (%6.1f %6.1f %6.1f) mm: J %.3f AR %.2f angles %.1f..%.1f\n",
                  resolution.c_str(), e, e / L / N, (e / L) % N, e % L, 1e3 * c[0], 1e3 * c[1], 1e3 * c[2],
                  q.scaled_jacobian, q.aspect_ratio, q.min_angle_deg, q.max_angle_deg);
    }
  }
  ASSERT_EQ(found, 1) << "no thoracic_wall block";
  EXPECT_EQ(bad, 0) << resolution << ": wall hexes outside the quality limits (min scaled Jacobian " << jmin << ")";
}
}  // namespace

TEST(ThoracicWallQuality, CoarseWithinLimits) { expectWallWithinLimits("coarse"); }
TEST(ThoracicWallQuality, StandardWithinLimits) { expectWallWithinLimits("standard"); }
