// costa/cases/sled/sled_case.h — the side-sled case (thesis 5.2): a seated body sliding on a
// low-friction bench at the sled's speed into a rigid load wall of plates.
//
// The case is data plus this factory: the wall (nhtsa_wall.csv: plates, seat, back support,
// each with its source) and the regional contact curves (contact_curves.csv). runSled() builds
// the GEBOD skeleton (models/gebod) in the seated posture, places it on the bench with its left
// side `gap` from the wall, gives every body the same velocity +speed·ŷ (y = the body's left =
// the impact direction), and steps skeleton + contact with a fixed dt, writing history.csv and
// summary.json into the output folder as it goes.
#pragma once

#include <set>
#include <string>

#include "cases/harness/body_keys.h"
#include "cases/harness/options.h"
#include "models/body/hybrid_body.h"
#include "src/core/json_file.h"

namespace costa::cases {

struct SledSpec : HybridBodyKeys {
  std::string wall = "nhtsa";          ///< nhtsa (wsu: not yet available)
  double speed_m_per_s = 6.67;         ///< body velocity at impact (Pintar 1997: 6.67, 8.89)
  double end_time_s = 0.150;
  std::string posture = "seated-arms-rest";
  std::string out_dir = "runs/sled";
  bool progress = true;
  /// Hybrid segments that run deformable (models/body names, from --deformable/--rigid); empty:
  /// the rigid GEBOD body (models/gebod). Non-empty: the hybrid body (runSledHybrid).
  std::set<std::string> deformable;
  std::string resolution = "standard";  ///< FE mesh density of the hybrid body: coarse | standard
  int threads = 1;                      ///< FE threads of the hybrid body
  // Settings (--set KEY=VALUE / --config), read by readSledSettings:
  double dt_s = 2e-5;                  ///< fixed step
  double output_interval_s = 1e-4;     ///< history.csv row spacing
  double vtk_interval_s = 0.005;       ///< animation frame spacing (0: no frames)
  double gap_m = 0.005;                ///< initial distance from the body's left side to the wall
  bool gravity = true;
  double seat_friction = 0.05;         ///< μ bench (Teflon-coated), ASSUMED
  double support_friction = 0.05;      ///< μ back/head support tubes, ASSUMED
  double wall_friction = 0.3;          ///< μ steel plates on clothed skin, ASSUMED
  double stiffness_scale = 1.0;        ///< multiplies every contact curve's force
  double damping_scale = 1.0;          ///< multiplies every region's damping
  std::string wall_file;               ///< default cases/sled/<wall>_wall.csv
  std::string curves_file;             ///< default cases/sled/contact_curves.csv
  std::string model_file;              ///< default models/gebod/gebod_m50.urdf
  std::string postures_file;           ///< default models/gebod/postures.xml
  // Hybrid body only (FE skin against the plates, seat and supports, couplings RigidContactSpec):
  double fe_contact_soft_scale = 0.1;     ///< SOFSCL [-] (LS-DYNA default)
  double fe_contact_damping_ratio = 0.1;  ///< ζ [-], ASSUMED (as the pendulum's impactor)
  // Hybrid body with a deformable thorax (keys as the pendulum's; defaults = models/body's, so a
  // default the body model changes reaches the sled):
  // organs, cavity, organ_wall_fit, organ_contact, shoulder_fe_bones, organ_heart_*, organ_glue_max_gap_m:
  // the HybridBodyKeys base (cases/harness/body_keys.h).
  double contour_interval_s = 0.01;    ///< chest band contours stored every this [s]
  /// part_energies.csv (hybrid body; cases/harness/hybrid_case.h PartEnergies): 0 = a row at
  /// every history row; > 0 = every this [s] from part_energies_from_s on (to locate a jump).
  double part_energies_interval_s = 0;
  double part_energies_from_s = 0;
  double fe_dt_safety = 0;  ///< > 0: the FE step safety factor (TSSFAC) instead of the body's 0.9 (diagnosis)
  std::string thesis_results_file;     ///< default cases/sled/thesis_results.csv (Tables 5.3-5.5, 5.7, 5.8)
};

/// Folder of the sled data files: $COSTA_CASES_DIR/sled if set, else the source tree's.
std::string sledDataDir();
/// Reads every sled key from `settings` into `spec` (unknown keys are left for rejectUnused).
void readSledSettings(Settings& settings, SledSpec& spec);
/// The thesis model's own results for `wall` at `speed` (thesis_results.csv rows of that wall whose
/// speed is within 0.05 m/s, and rows of speed 0 = every speed): summary.json "thesis_results".
Json sledThesisResults(const std::string& thesis_file, const std::string& wall, double speed_m_per_s);

struct SledResult {
  std::string status;  ///< "completed" or the reason it stopped
  Json summary;
};

/// Runs the case; throws InputError on bad data (exit 2); a run that fails (non-finite state)
/// returns status != "completed" with the summary written (exit 1).
SledResult runSled(const SledSpec& spec, const std::map<std::string, std::string>& settings_echo);

}  // namespace costa::cases
