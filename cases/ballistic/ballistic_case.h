// costa/cases/ballistic/ballistic_case.h — the blunt ballistic impacts of thesis appendix B
// (rigid PVC projectiles on the sternum, Bir et al. 2004 conditions: 140 g at 20 and 40 m/s,
// 40 g at 60 m/s) on the rigid GEBOD body (README "Ballistic case").
//
// The conditions are data (cases/ballistic/conditions.csv, with sources and assumptions); so are
// the thesis's own (qualitative) results listed beside (thesis_results.csv). No public numeric
// corridor exists for Bir 2004 (shared/reference/README.md): the responses are reported, never
// rated. runBallistic() builds the GEBOD skeleton with the projectile as an extra free body
// (rigid::FreeBodySpec), its contact solid a rigid/contact cylinder (the projectile's diameter)
// that follows the free body every step, aimed frontally at the sternum; the projectile flies
// free (gravity on, no support for the body: the event is over in ~1 ms). Writes history.csv,
// summary.json (DESIGN.md contract, impulse_Ns / momentum_change_Ns of the projectile) and,
// unless turned off, report.md via src/analysis.
//
// The hybrid body: BallisticSpec::deformable carries the segments that run deformable
// (`--deformable thorax`, hybrid segment names of models/body); runBallistic() then runs the
// case on the hybrid body (ballistic_hybrid.cpp, through cases/harness/hybrid_case.h): the
// projectile is a free obstacle of the HybridCase (FE contact on the skin of the deformable
// segments, rigid contact on the rigid links), aimed at the mid-sternum node, with the sternum
// deflection against the thoracic spine, the rib-4 chest band and rib fractures
// (cases/harness/sensors.h). The thorax runs today only without its organs (`--set organs=false`).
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

/// One row of conditions.csv (SI inside).
struct BallisticCondition {
  std::string name;
  double mass_kg = 0;
  double diameter_m = 0;
  double length_m = 0;            ///< projectile length (inertia only)
  double speed_m_per_s = 0;
  std::string target_segment;     ///< GEBOD link whose ellipsoid centre is the aim point
  double target_dz_m = 0;         ///< aim height offset from that centre
  std::string posture;            ///< postures.xml name
  std::string region;             ///< contact-curve region of the struck torso
};

/// Reads every row of a conditions file; throws InputError naming file, condition and column.
std::vector<BallisticCondition> readBallisticConditions(const std::string& path);
/// The names, in file order (for --condition and costa validate).
std::vector<std::string> ballisticConditionNames(const std::string& path = "");

struct BallisticSpec : HybridBodyKeys {
  std::string condition = "bir140-20";
  double speed_m_per_s = 0;            ///< 0: the condition's speed
  double end_time_s = 0.01;
  std::string posture;                 ///< empty: the condition's
  std::string out_dir = "runs/ballistic";
  bool progress = true;
  std::string resolution = "standard"; ///< coarse: dt_s 2e-6 unless set
  std::set<std::string> deformable;    ///< hybrid segments to run deformable (empty: the rigid GEBOD body)
  int threads = 1;                     ///< hybrid body: FE threads (models/body BodyOptions::threads)
  // Settings (--set KEY=VALUE / --config), read by readBallisticSettings:
  double dt_s = 1e-6;
  double output_interval_s = 1e-5;
  double vtk_interval_s = 0.0005;      ///< 0: no frames
  double gap_m = 0.001;                ///< projectile face to the first body point at t = 0
  bool gravity = true;
  double projectile_friction = 0.3;    ///< μ PVC on skin, ASSUMED (as the pendulum's impactors)
  double stiffness_scale = 1.0;
  double damping_scale = 1.0;
  bool report = true;
  bool report_plots = true;
  std::string conditions_file, thesis_results_file;  ///< default cases/ballistic/*.csv
  std::string contact_curves_file;     ///< default cases/sled/contact_curves.csv
  std::string model_file, postures_file;
  // Hybrid body only (same key names as the pendulum's hybrid run):
  // Hybrid body with a deformable thorax (keys as the pendulum's and the sled's; defaults =
  // models/body's BodyOptions, so a default the body model changes reaches the case):
  // organs, cavity, organ_wall_fit, organ_contact, shoulder_fe_bones, organ_heart_*, organ_glue_max_gap_m:
  // the HybridBodyKeys base (cases/harness/body_keys.h).
  /// Projectile vs FE skin: SOFSCL. 0.025, not the LS-DYNA default 0.1 the pendulum uses: the
  /// soft penalty's node hit lasts ~π/√SOFSCL steps (couplings/coupled_simulation.h), and at 0.1
  /// the 40 g / 60 m/s projectile's first hit on the coarse skin took 8 steps; at 0.025 it takes
  /// 27 (140 g: 445 and 41), penetration 0.19–0.44 mm against a 16.6 mm skin node spacing
  /// (README "Ballistic case", measured). A numerical choice, not a tissue property.
  double fe_contact_soft_scale = 0.025;
  double fe_contact_damping_ratio = 0.1;  ///< projectile vs FE skin: ζ, ASSUMED (as the pendulum)
  double contour_interval_s = 0.001;   ///< chest band contours stored every this [s]
};

/// Folder of the ballistic data files: $COSTA_CASES_DIR/ballistic if set, else the source tree's.
std::string ballisticDataDir();
/// Reads every ballistic key from `settings` into `spec` (unknown keys are left for rejectUnused).
void readBallisticSettings(Settings& settings, BallisticSpec& spec);

struct BallisticResult {
  std::string status;  ///< "completed" or the reason it stopped
  Json summary;
};

/// Runs the case; throws InputError on bad data (exit 2); a run that fails (non-finite state)
/// returns status != "completed" with the summary written (exit 1).
BallisticResult runBallistic(const BallisticSpec& spec, const std::map<std::string, std::string>& settings_echo);

}  // namespace costa::cases
