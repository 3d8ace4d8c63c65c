// costa/cases/harness/contact_curves.h — the regional rigid-contact laws of the cases
// (cases/sled/contact_curves.csv: region,penetration_mm,force_N,damping_Ns_per_m,damping_ramp_mm;
// sources and ASSUMPTIONS in that file's '#' lines and README "Sled case"), read once here for
// the sled, the pendulum and the ballistic case (their rigid GEBOD runs and the rigid links of
// their hybrid runs).
#pragma once

#include <map>
#include <string>

#include "rigid/contact/contact_model.h"
#include "src/core/load_curve.h"

namespace costa::cases {

/// One body region's law: force [N] vs penetration [m], dashpot [N s/m] ramped in over
/// damping_ramp_m [m].
struct RegionLaw {
  LoadCurve curve;
  double damping_Ns_per_m = 0, damping_ramp_m = 0;
};

/// Reads the file; forces scaled by k_scale, dampers by c_scale. Rows of one region consecutive,
/// penetration increasing; the damping is read from the region's first row. InputError naming the
/// file (and line) for a bad row or a missing region (thorax, abdomen, pelvis, head, arm, leg).
std::map<std::string, RegionLaw> readContactCurves(const std::string& path, double k_scale, double c_scale);

/// Contact-curve region of a GEBOD segment name: upper/middle/lower_torso → thorax/abdomen/
/// pelvis, head and neck → head, *arm* → arm, every other segment (legs, feet) → leg.
std::string gebodContactRegion(const std::string& segment);

/// Contact-curve region of a hybrid-body segment name (models/body: thorax, abdomen, pelvis map
/// to themselves; head, neck, arms and legs as gebodContactRegion).
std::string hybridContactRegion(const std::string& hybrid_segment);

/// The rigid/contact law of a region with Coulomb friction μ_s = μ_d = mu (Stribeck velocity
/// 0.1 m/s, regularisation 0.01 m/s, as every case uses).
rigid::contact::ContactLaw regionContactLaw(const RegionLaw& region, double mu);

}  // namespace costa::cases
