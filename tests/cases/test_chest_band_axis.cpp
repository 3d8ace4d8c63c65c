// The chest band's aim line is the impact axis only where that axis passes THROUGH the band
// (cases/harness/sensors.h): the axis must run through the band's strip (the t = 0 contour
// extruded ±h along the plane normal, h = half the ring's mean edge).
// Old behaviour (before 2026-12-13 evening): any aim point gave an aim line, the projection of the
// axis onto the band's plane — for the rib4 band of the pelvic pendulum (axis horizontal at the
// hip, 0.4 m below, parallel to the band's plane) a line near the ring's back edge, whose
// half width (115 mm there) became the compression base and whose crossing moved by 2–3× the
// extent's change as the torso turned: viano-pelvis 9.8 m/s read 224 mm, compression 1.95.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "cases/harness/sensors.h"

namespace costa::cases {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Ring of n points on the ellipse (a cos θ, b sin θ) at height z, turned by `yaw` about the
// vertical through its centre, starting at the posterior midline (θ = π).
std::vector<double> ring(int n, double a, double b, double z, double yaw = 0) {
  std::vector<double> X;
  for (int i = 0; i < n; ++i) {
    const double th = kPi + 2 * kPi * i / n;
    const double x = a * std::cos(th), y = b * std::sin(th);
    X.insert(X.end(), {x * std::cos(yaw) - y * std::sin(yaw), x * std::sin(yaw) + y * std::cos(yaw), z});
  }
  return X;
}

ChestBandSpec lateralSpec(int n, const SensorVec3& aim) {
  ChestBandSpec spec;
  spec.name = "rib4";
  for (int i = 0; i < n; ++i) spec.nodes.push_back(i);
  spec.direction_G = SensorVec3(0, -1, 0);  // struck from the left, travelling −y
  spec.lateral = true;
  spec.has_aim = true;
  spec.aim_point_G = aim;
  return spec;
}

constexpr int kN = 720;
constexpr double kA = 0.10, kB = 0.16, kZ = 0.40;  // half depth, half width, band height [m]

TEST(ChestBandAxis, AnAxisBelowTheBandGivesTheExtentNotItsProjection) {
  // Axis horizontal at z = 0 (0.4 m below the band's plane), 85 mm in front of the back: its
  // projection would cross the ring near its back edge (aim-line half width 84.3 mm).
  const std::vector<double> X = ring(kN, kA, kB, kZ);
  ChestBand band(lateralSpec(kN, SensorVec3(-0.085, 0.2, 0.0)), X);
  EXPECT_FALSE(band.usesAimLine());
  EXPECT_NEAR(band.compressionBase_m(), kB, 3e-6);  // the struck half-thorax, not the edge chord
  // The torso turns 10° about the vertical, rigidly: the extent changes by the ellipse's support
  // (16 mm), the old aim-line reading by 45 mm (C 0.53 on the 84 mm chord).
  band.update(0.01, ring(kN, kA, kB, kZ, 10 * kPi / 180));
  EXPECT_LT(std::fabs(band.reading().deflection_m), 0.02);
  EXPECT_LT(std::fabs(band.reading().compression), 0.12);
  const Json s = band.summary(testing::TempDir());
  EXPECT_NE(s.at("deflection_on").get<std::string>().find("does not pass through the band: it runs 400 mm"),
            std::string::npos)
      << s.at("deflection_on");
  EXPECT_NEAR(s.at("aim_axis_to_band_plane_m").get<double>(), kZ, 1e-12);
}

TEST(ChestBandAxis, AnAxisMeetingThePlaneOutsideTheRingGivesTheExtent) {
  // Axis tilted down 30° so it meets the band's plane 0.25 m to the side of the ring.
  const double t = 30 * kPi / 180;
  ChestBandSpec spec = lateralSpec(kN, SensorVec3(0.0, 0.41 + 0.4 / std::tan(t), 0.0));
  spec.direction_G = SensorVec3(0, -std::cos(t), std::sin(t));  // upward: meets z = 0.4 at y = 0.41
  ChestBand band(spec, ring(kN, kA, kB, kZ));
  EXPECT_FALSE(band.usesAimLine());
  EXPECT_NE(band.summary(testing::TempDir()).at("deflection_on").get<std::string>().find("does not pass through"),
            std::string::npos);
}

TEST(ChestBandAxis, AnAxisThroughTheBandKeepsTheAimLineAndFlagsPassingTheReference) {
  // Axis in the band's plane through the centre: aim-line half width = b.
  const std::vector<double> X = ring(kN, kA, kB, kZ);
  ChestBand band(lateralSpec(kN, SensorVec3(0.0, 0.2, kZ)), X);
  ASSERT_TRUE(band.usesAimLine());
  EXPECT_NEAR(band.compressionBase_m(), kB, 3e-6);
  EXPECT_TRUE(band.summary(testing::TempDir()).at("struck_surface_past_reference_time_s").is_null());
  // The struck half pushed past the spine reference's level on the axis (y' = −0.2 y for y > 0):
  // D = 1.2 b, C = 1.2 > 1, flagged at that time.
  std::vector<double> x = X;
  for (std::size_t i = 1; i < x.size(); i += 3)
    if (x[i] > 0 && std::fabs(x[i - 1]) < 0.5 * kA) x[i] *= -0.2;
  band.update(0.03, x);
  EXPECT_NEAR(band.reading().deflection_m, 1.2 * kB, 1e-3);
  EXPECT_GT(band.reading().compression, 1.0);
  EXPECT_DOUBLE_EQ(band.summary(testing::TempDir()).at("struck_surface_past_reference_time_s").get<double>(), 0.03);
}

}  // namespace
}  // namespace costa::cases
