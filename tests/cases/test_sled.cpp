// build/bin/sled end to end: exit statuses, outputs, the wall impulse vs the body's momentum
// change, the energy balance, and a regression of the peak plate forces.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include "src/analysis/criteria.h"
#include "src/analysis/signal.h"
#include "src/core/json_file.h"
#include "src/core/time_history.h"

namespace {

const std::string kSled = std::string(COSTA_BINARY_DIR) + "/bin/sled";

std::string tempDir(const std::string& name) {
  // One folder per process: ctest runs each test in its own process, possibly in parallel.
  const auto dir = std::filesystem::temp_directory_path() /
                   ("costa_test_cases_" + std::to_string(::getpid()) + "_" + name);
  std::filesystem::remove_all(dir);
  return dir.string();
}

// Runs the sled with `args`; returns the exit status; stderr goes to `err_file`.
int runSled(const std::string& args, const std::string& err_file) {
  const std::string cmd = kSled + " " + args + " > /dev/null 2> " + err_file;
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string readAll(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// One 150 ms run per speed, shared by the tests below.
const costa::Json& runAt(const std::string& speed) {
  static std::map<std::string, costa::Json> cache;
  auto it = cache.find(speed);
  if (it != cache.end()) return it->second;
  const std::string out = tempDir("sled_" + speed);
  const int rc = runSled("--wall nhtsa --rigid all --quiet --speed " + speed + " --out " + out,
                         out + ".err");
  EXPECT_EQ(rc, 0) << readAll(out + ".err");
  costa::Json s = costa::readJsonFile(out + "/summary.json");
  s["_out"] = out;
  return cache[speed] = s;
}

}  // namespace

TEST(SledCommandLine, HelpExitsZero) {
  const std::string err = tempDir("help") + ".err";
  EXPECT_EQ(runSled("--help", err), 0);
}

TEST(SledCommandLine, BadOptionsExitTwoWithAMessage) {
  struct Case {
    std::string args, expect;
  };
  const Case cases[] = {
      {"--no-such-option", "no-such-option"},
      {"--speed -3", "speed"},
      {"--speed fast", "speed"},
      {"--wall nowhere", "wall"},
      // The hybrid body (--deformable): segments without an FE model, both lists, rigid-only keys.
      {"--deformable elbow", "unknown segment"},
      {"--deformable pelvis --rigid pelvis", "both"},
      {"--deformable pelvis --set model_file=x.urdf", "model_file"},
      {"--deformable pelvis --posture seated+arms-up", "composite"},
      {"--rigid elbow", "unknown segment"},
      {"--set nonsense_key=1 --end-time 0.001", "nonsense_key"},
      {"--set dt_s=abc", "dt_s"},
      {"--set dt_s", "KEY=VALUE"},
      {"--posture no-such-posture --end-time 0.001", "no-such-posture"},
      {"--config /no/such/file.cfg", "file"},
  };
  for (const Case& c : cases) {
    const std::string out = tempDir("bad");
    const std::string err = out + ".err";
    EXPECT_EQ(runSled(c.args + " --quiet --out " + out, err), 2) << c.args;
    const std::string message = readAll(err);
    EXPECT_NE(message.find(c.expect), std::string::npos) << c.args << " -> " << message;
  }
}

TEST(SledCommandLine, WsuWallRunsWithItsFivePlates) {
  const std::string out = tempDir("wsu");
  ASSERT_EQ(runSled("--wall wsu --quiet --end-time 0.03 --speed 6.67 --out " + out, out + ".err"), 0)
      << readAll(out + ".err");
  const costa::Json s = costa::readJsonFile(out + "/summary.json");
  for (const char* plate : {"shoulder", "thorax", "abdomen", "pelvis", "knee"})
    EXPECT_TRUE(s["plates"].contains(plate)) << plate;
  EXPECT_GT(s["responses"]["plates_total_force_y"]["peak"].get<double>(), 1000.0);  // it hit
}

// The plate forces filtered CFC 180 (as the thesis filtered the PMHS plate forces): the peak of
// the filtered history.csv column, and, the filter being linear, the filtered total is at every
// instant the sum of the filtered plates, so its peak is at most the sum of their peaks.
TEST(Sled, PlateForcePeaksFilteredCfc180) {
  const costa::Json& s = runAt("8.89");
  const costa::CsvTable h = costa::readCsv(s["_out"].get<std::string>() + "/history.csv");
  double sum_of_plate_peaks = 0.0;
  for (const char* plate : {"thorax", "abdomen", "pelvis", "leg"}) {
    const std::string key = std::string("plate_") + plate + "_force_y_cfc180";
    ASSERT_TRUE(s["responses"].contains(key)) << key;
    sum_of_plate_peaks += s["responses"][key]["peak"].get<double>();
  }
  const costa::analysis::Series total{h.columns[0], h.columns[h.column("plates_total_force_y")], "total", "N"};
  const double expected = costa::analysis::peakMax(costa::analysis::cfcFilter(total, 180.0)).value;
  const double peak = s["responses"]["plates_total_force_y_cfc180"]["peak"].get<double>();
  EXPECT_NEAR(peak, expected, 1e-4 * expected);  // history.csv prints 6+ significant digits
  EXPECT_GT(peak, 1000.0);
  EXPECT_LE(peak, sum_of_plate_peaks * (1.0 + 1e-12));
}

TEST(SledCommandLine, ConfigFileErrorsNameFileAndLine) {
  const std::string dir = tempDir("config");
  std::filesystem::create_directories(dir);
  const std::string cfg = dir + "/bad.cfg";
  std::ofstream(cfg) << "# comment\ngap_m = 0.01\nthis line has no equals sign\n";
  const std::string err = dir + "/err";
  EXPECT_EQ(runSled("--config " + cfg + " --quiet --out " + dir + "/out", err), 2);
  EXPECT_NE(readAll(err).find("bad.cfg:3"), std::string::npos) << readAll(err);
}

TEST(Sled, WritesTheContractOutputs) {
  const costa::Json& s = runAt("8.89");
  for (const char* key : {"case", "settings", "mass_kg", "simulated_time_s", "steps",
                          "wall_time_s", "energy", "impulse_Ns", "momentum_change_Ns",
                          "responses", "status"})
    EXPECT_TRUE(s.contains(key)) << key;
  EXPECT_EQ(s["status"], "completed");
  EXPECT_NEAR(s["simulated_time_s"].get<double>(), 0.150, 1e-9);
  EXPECT_TRUE(s["energy"].contains("error_fraction"));
  const costa::CsvTable h = costa::readCsv(s["_out"].get<std::string>() + "/history.csv");
  EXPECT_EQ(h.header.front(), "time[s]");
  for (const char* col : {"plate_thorax_force_y", "plate_abdomen_force_y", "plate_pelvis_force_y",
                          "plate_leg_force_y", "plates_total_force_y", "upper_torso_y",
                          "upper_torso_vy"})
    EXPECT_NO_THROW(h.column(col)) << col;
  EXPECT_NEAR(h.columns[0].back(), 0.150, 1e-9);  // written to the end
  // Animation frames for ParaView every 5 ms: 31 frames of 15 ellipsoids × 9 × 16 points.
  const std::string pvd = readAll(s["_out"].get<std::string>() + "/animation.pvd");
  std::size_t frames = 0;
  for (std::size_t p = pvd.find("<DataSet"); p != std::string::npos; p = pvd.find("<DataSet", p + 1))
    ++frames;
  EXPECT_EQ(frames, 31u);
  const std::string frame = readAll(s["_out"].get<std::string>() + "/frames/frame_00030.vtp");
  EXPECT_NE(frame.find("NumberOfPoints=\"2160\""), std::string::npos);
  // The body starts at the sled speed along +y.
  EXPECT_NEAR(h.columns[h.column("upper_torso_vy")].front(), 8.89, 1e-9);
}

TEST(Sled, WallImpulseEqualsBodyMomentumChangeAt889) {
  // Along y (the impact direction) only the plates and, by friction, the bench and supports act
  // on the body (gravity is along −z). The requirement: wall impulse = momentum change within
  // 5 %. The exact balance including the bench friction must hold to round-off (bookkeeping).
  const costa::Json& s = runAt("8.89");
  const double impulse = s["impulse_Ns"], dp = s["momentum_change_Ns"];
  const double mass = s["mass_kg"];
  EXPECT_GT(dp, 0.9 * mass * 8.89);  // the body is stopped (and rebounds), not missed
  EXPECT_NEAR(impulse, dp, 0.05 * dp);
  const double support = s["impulse_balance"]["seat_and_support_impulse_y_Ns"];
  EXPECT_NEAR(impulse + support, dp, 1e-4 * dp);
}

TEST(Sled, EnergyBalanceCloses) {
  // error_fraction = (E0 − E1 − dissipated)/KE0 (README "Sled case"); the fixed-step symplectic
  // Euler with penalty contact is not energy-exact, so 2 % of the initial kinetic energy.
  for (const char* speed : {"8.89", "6.67"}) {
    const costa::Json& s = runAt(speed);
    EXPECT_LT(std::abs(s["energy"]["error_fraction"].get<double>()), 0.02) << speed;
    EXPECT_GT(s["energy"]["contact_damping_J"].get<double>(), 0.0);
  }
}

TEST(Sled, PeakPlateForcesRegression) {
  // REGRESSION, not validation: the peaks must match the stored output of this code
  // (tests/cases/reference/sled_nhtsa_<speed>.json, generated by build/bin/sled) within 2 %,
  // which allows for compiler/libm/platform differences of a chaotic multibody impact; on one
  // machine the run is deterministic. Regenerate the reference when the model changes on
  // purpose, and say so in the commit.
  for (const char* speed : {"8.89", "6.67"}) {
    const costa::Json& s = runAt(speed);
    const costa::Json ref = costa::readJsonFile(std::string(COSTA_SOURCE_DIR) +
                                                "/tests/cases/reference/sled_nhtsa_" + speed + ".json");
    for (const auto& [name, r] : ref["responses"].items()) {
      ASSERT_TRUE(s["responses"].contains(name)) << name;
      const double peak = s["responses"][name]["peak"], expected = r["peak"];
      EXPECT_NEAR(peak, expected, 0.02 * std::abs(expected)) << speed << " " << name;
    }
    EXPECT_NEAR(s["impulse_Ns"].get<double>(), ref["impulse_Ns"].get<double>(),
                0.02 * ref["impulse_Ns"].get<double>()) << speed;
  }
}

TEST(SledCommandLine, AnUnstableRunExitsOneAndSaysWhyInTheSummary) {
  // A contact 1e5 times too stiff for dt = 1e-4 s diverges within milliseconds.
  const std::string out = tempDir("unstable");
  EXPECT_EQ(runSled("--quiet --set dt_s=1e-4 --set contact_stiffness_scale=1e5 --out " + out,
                    out + ".err"),
            1);
  const costa::Json s = costa::readJsonFile(out + "/summary.json");
  EXPECT_EQ(s["status"].get<std::string>().rfind("failed", 0), 0u) << s["status"];
  EXPECT_LT(s["simulated_time_s"].get<double>(), 0.15);
  EXPECT_TRUE(std::filesystem::exists(out + "/history.csv"));  // what it produced is kept
  // The energy and impulse blocks of a completed run, at the last complete step (the values show
  // the divergence; each is finite: cases/harness/rigid_loop.h RigidStepBalance).
  ASSERT_TRUE(s.contains("energy")) << "a stopped run lost its energy block";
  for (const char* k : {"initial_kinetic_J", "final_kinetic_J", "contact_damping_J", "residual_J", "error_fraction"}) {
    ASSERT_TRUE(s["energy"][k].is_number()) << k << ": " << s["energy"].dump(1);
    EXPECT_TRUE(std::isfinite(s["energy"][k].get<double>())) << k;
  }
  EXPECT_EQ(s["energy"]["values_at"], "last complete step before the run stopped (status)");
  EXPECT_LE(s["energy"]["time_s"].get<double>(), s["simulated_time_s"].get<double>());
  EXPECT_TRUE(s["impulse_Ns"].is_number() && s["momentum_change_Ns"].is_number()) << s.dump(1);
}
