// costa/cases/ballistic/ballistic_detail.h — internals shared by the rigid run
// (ballistic_case.cpp) and the hybrid-body run (ballistic_hybrid.cpp) of the ballistic case.
// Not an API: cases/ballistic only.
#pragma once

#include <chrono>
#include <map>
#include <string>

#include "cases/ballistic/ballistic_case.h"
#include "cases/harness/contact_curves.h"
#include "rigid/contact/contact_model.h"
#include "rigid/skeleton.h"
#include "src/core/json_file.h"
#include "src/core/load_curve.h"

namespace costa::cases::ballistic_detail {

/// cases/sled/contact_curves.csv of the source tree.
std::string sledCurvesPath();
/// x with `digits` decimals.
std::string fixed(double x, int digits);
// RegionLaw, readContactCurves, regionContactLaw, gebodContactRegion: cases/harness/contact_curves.h;
// extentAlong, shapeOverlap, firstTouchAlongAim: cases/harness/rigid_loop.h.
/// The thesis results rows of `condition` (and of `all`) of thesis_results.csv, for summary.json.
Json thesisResultsJson(const std::string& thesis_file, const std::string& condition);

/// The data files a run reads (resolved defaults).
struct BallisticFiles {
  std::string conditions, thesis_results, contact_curves, postures, model;
};

/// The run on the hybrid body (models/body) through cases/harness/hybrid_case.h; the segments of
/// spec.deformable run deformable. README "Ballistic case" → "On the hybrid body".
BallisticResult runBallisticHybrid(const BallisticSpec& spec, const BallisticCondition& cond, double speed_m_per_s,
                                   const std::string& posture, const BallisticFiles& files,
                                   const std::map<std::string, std::string>& settings_echo,
                                   std::chrono::steady_clock::time_point wall_clock_start);

}  // namespace costa::cases::ballistic_detail
