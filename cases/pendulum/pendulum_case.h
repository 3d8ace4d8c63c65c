// costa/cases/pendulum/pendulum_case.h — the PMHS pendulum impacts of thesis chapters 3–4
// (frontal Kroell, side thoracic Chung velocity pulse, Viano 1989 thorax/abdomen/pelvis,
// Compigne 2004 shoulder) on the rigid GEBOD body (README "Pendulum case").
//
// The set-ups are data (cases/pendulum/setups.csv, one row each, with sources); so are the
// reference data that rate them (corridors.csv → src/analysis/data) and the thesis model's own
// results listed beside (thesis_results.csv). runPendulum() builds the GEBOD skeleton in the
// set-up's posture with the impactor as an extra free body (rigid::FreeBodySpec), its face a
// cylinder or box obstacle of rigid/contact that follows the free body every step; the body is
// suspended and released (gravity, no support) or seated on a table, as the set-up says. The
// impactor flies free at --speed (or follows the Chung velocity pulse), and the run writes
// history.csv, summary.json (DESIGN.md contract) and, unless turned off, report.md via
// src/analysis.
#pragma once

#include <map>
#include <set>
#include <string>
#include <vector>

#include "cases/harness/body_keys.h"
#include "cases/harness/options.h"
#include "models/body/hybrid_body.h"
#include "src/core/json_file.h"

namespace costa::cases {

/// One row of setups.csv (SI inside).
struct PendulumSetup {
  std::string name;
  double mass_kg = 0;                 ///< total impactor mass
  std::string shape;                  ///< cylinder | box
  double diameter_m = 0;              ///< cylinder face
  double plate_width_m = 0, plate_height_m = 0;  ///< box face (width horizontal)
  double thickness_m = 0;             ///< along the travel direction
  std::string edge_note;
  std::vector<double> speeds_m_per_s; ///< first = default
  std::string side;                   ///< front | left | right (side of the body struck)
  double oblique_rad = 0;             ///< anterior-oblique angle from pure lateral
  std::string target_segment;         ///< GEBOD link the aim line passes through
  std::string target_ref;             ///< ellipsoid (its centre) | origin (its joint centre)
  double target_dz_m = 0;             ///< aim height offset from that point
  std::string posture;                ///< postures.xml name, or A+B
  std::string support;                ///< none | seat
  double pulse_stroke_m = 0;          ///< > 0: velocity pulse limited to this stroke past contact
  double pulse_brake_m = 0;           ///< braking distance at the end of the pulse
  std::string region;
  std::string chest_band;             ///< chest band of the deformable thorax for the responses
};

/// Reads every row of a setups file; throws InputError naming file, set-up and column.
std::vector<PendulumSetup> readPendulumSetups(const std::string& path);
/// The names, in file order (for --setup).
std::vector<std::string> pendulumSetupNames(const std::string& path);

struct PendulumSpec : HybridBodyKeys {
  std::string setup = "viano-thorax";
  double speed_m_per_s = 0;            ///< 0: the set-up's first speed
  double end_time_s = 0.08;
  std::string posture;                 ///< empty: the set-up's
  std::string out_dir = "runs/pendulum";
  bool progress = true;
  std::string resolution = "standard"; ///< coarse: dt_s 4e-5 unless set (and the FE mesh density)
  /// Hybrid segments that run deformable (models/body); empty: the rigid GEBOD body.
  std::set<std::string> deformable;
  int threads = 1;
  double fe_contact_soft_scale = 0.1;      ///< impactor vs FE skin: SOFSCL (LS-DYNA default)
  double fe_contact_damping_ratio = 0.1;   ///< impactor vs FE skin: ζ, ASSUMED
  // Hybrid-body sensors (cases/harness/sensors.h), used when the thorax is deformable:
  // Defaults = models/body's BodyOptions (so a default the body model changes reaches the case):
  // organs, cavity, organ_wall_fit, organ_contact, shoulder_fe_bones, organ_heart_*, organ_glue_max_gap_m:
  // the HybridBodyKeys base (cases/harness/body_keys.h).
  double tti_age_years = 0;                ///< TTI AGE; 0 with 75 kg = the dummy form TTI(d), ASSUMED
  double tti_mass_kg = 75;                 ///< TTI MASS (M_std = 75 kg), ASSUMED
  double accelerometer_radius_m = 0.015;   ///< rib mount: rib nodes within this of the landmark, ASSUMED
  double contour_interval_s = 0.01;        ///< chest band contours stored every this [s]
  /// Hybrid body: first_touch.csv every FE step up to this time, and summary.json "first_touch"
  /// (the spike when the impactor meets the skin) [s]; 0: off.
  double first_touch_trace_s = 0.002;
  // The diagnostic node trace (trace_parts, ...): HybridBodyKeys::node_trace (cases/harness/node_trace.h).
  // rib_profile_times_s: a HybridBodyKeys key (cases/harness/body_keys.h), written by HybridCase.
  // Settings (--set KEY=VALUE / --config), read by readPendulumSettings:
  double dt_s = 2e-5;
  double output_interval_s = 1e-4;
  double vtk_interval_s = 0.005;       ///< 0: no frames
  double gap_m = 0.001;                ///< impactor face to the first body point at t = 0
  bool gravity = true;
  double impactor_friction = 0.3;      ///< μ impactor face on skin, ASSUMED (as the sled's plates)
  double seat_friction = 0.3;          ///< μ table under the buttocks (Kroell), ASSUMED
  double stiffness_scale = 1.0;
  double damping_scale = 1.0;
  bool report = true;                  ///< write report.md via src/analysis
  bool report_plots = true;
  std::string setups_file, corridors_file, thesis_results_file;  ///< default cases/pendulum/*.csv
  std::string contact_curves_file;     ///< default cases/sled/contact_curves.csv
  std::string model_file, postures_file;
};

/// The deformable segments `costa validate --deformable LIST` runs set-up `setup` with (the
/// matrix's per-set-up rule; the pendulum executable itself runs exactly its --deformable):
/// LIST, plus the struck-side thigh `<side>_upper_leg` for a lateral set-up on the pelvis
/// (region `pelvis`, side left/right: viano-pelvis) when LIST has the pelvis. Why: with the thigh
/// rigid, its GEBOD ellipsoid (lateral extent 152 mm, within the 152.4 mm face aimed at the hip
/// centre) is struck after ≈ 24 mm of pelvic compression and adds +2.3 kN (5.2 m/s, 11 ms) /
/// +4.8 kN (9.8 m/s, 5 ms) through the rigid contact law; deformable, the thigh's tissue over its
/// core takes it (thesis 3.6.2: the legs have tissue over a bone core) — measured, coarse, 12 ms:
/// 6.92 → 5.68 kN and 14.5 → 11.4 kN CFC 180 with thorax, abdomen, pelvis deformable (PMHS
/// 6.26 ± 1.34 / 11.65 ± 1.55 kN; models/tissue/README.md "Pelvis in viano-pelvis"). Empty LIST
/// stays empty (the rigid matrix). The added segments are the returned set minus LIST.
std::set<std::string> validationDeformable(const PendulumSetup& setup, const std::set<std::string>& deformable);

/// Folder of the pendulum data files: $COSTA_CASES_DIR/pendulum if set, else the source tree's.
std::string pendulumDataDir();
/// Reads every pendulum key from `settings` into `spec` (unknown keys are left for rejectUnused).
void readPendulumSettings(Settings& settings, PendulumSpec& spec);

struct PendulumResult {
  std::string status;  ///< "completed" or the reason it stopped
  Json summary;
};

/// Runs the case; throws InputError on bad data (exit 2); a run that fails (non-finite state)
/// returns status != "completed" with the summary written (exit 1).
PendulumResult runPendulum(const PendulumSpec& spec, const std::map<std::string, std::string>& settings_echo);

}  // namespace costa::cases
