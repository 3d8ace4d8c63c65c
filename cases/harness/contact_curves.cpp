// costa/cases/harness/contact_curves.cpp — see contact_curves.h.
#include "cases/harness/contact_curves.h"

#include <vector>

#include "cases/harness/table.h"
#include "src/core/error.h"
#include "src/core/units.h"

namespace costa::cases {

std::map<std::string, RegionLaw> readContactCurves(const std::string& path, double k_scale, double c_scale) {
  const TextTable t = readCaseTable(path);
  std::map<std::string, std::vector<double>> xs, ys;
  std::map<std::string, RegionLaw> out;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const std::string& region = t.text(i, "region");
    xs[region].push_back(t.number(i, "penetration_mm") * units::kMillimetre);
    ys[region].push_back(t.number(i, "force_N") * k_scale);
    if (!out.count(region)) {
      out[region].damping_Ns_per_m = t.number(i, "damping_Ns_per_m") * c_scale;
      out[region].damping_ramp_m = t.number(i, "damping_ramp_mm") * units::kMillimetre;
    }
  }
  for (auto& [region, law] : out)
    law.curve = LoadCurve(xs[region], ys[region], LoadCurve::Extrapolation::kLinear, path + ": region " + region);
  for (const char* needed : {"thorax", "abdomen", "pelvis", "head", "arm", "leg"})
    if (!out.count(needed)) throw InputError(path, 0, std::string("missing region `") + needed + "`");
  return out;
}

std::string gebodContactRegion(const std::string& segment) {
  if (segment == "upper_torso") return "thorax";
  if (segment == "middle_torso") return "abdomen";
  if (segment == "lower_torso") return "pelvis";
  if (segment == "head" || segment == "neck") return "head";
  if (segment.find("arm") != std::string::npos) return "arm";
  return "leg";
}

std::string hybridContactRegion(const std::string& hybrid_segment) {
  if (hybrid_segment == "thorax" || hybrid_segment == "abdomen" || hybrid_segment == "pelvis") return hybrid_segment;
  return gebodContactRegion(hybrid_segment);
}

rigid::contact::ContactLaw regionContactLaw(const RegionLaw& r, double mu) {
  rigid::contact::ContactLaw law;
  law.force_N_vs_penetration_m = r.curve;
  law.damping_Ns_per_m = r.damping_Ns_per_m;
  law.damping_ramp_m = r.damping_ramp_m;
  law.mu_static = law.mu_dynamic = mu;
  law.stribeck_velocity_m_per_s = 0.1;
  law.regularisation_velocity_m_per_s = 0.01;
  return law;
}

}  // namespace costa::cases
