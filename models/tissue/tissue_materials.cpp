// costa/models/tissue/tissue_materials.cpp — tissue cards and their curve files.
#include "models/tissue/tissue_materials.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "src/core/error.h"

namespace costa {
namespace models {
namespace {

/// Reads "rate,strain,value" rows (after '#' lines and one header) into one curve per rate,
/// value multiplied by `scale`. Rates must come in blocks, strains strictly increasing.
std::vector<std::pair<double, LoadCurve>> readRateTable(const std::string& path, double scale,
                                                        const std::string& header) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open the tissue curve file");
  std::string line;
  int lineNo = 0;
  bool haveHeader = false;
  std::vector<double> rates;
  std::map<double, std::pair<std::vector<double>, std::vector<double>>> rows;
  while (std::getline(in, line)) {
    ++lineNo;
    if (line.empty() || line[0] == '#') continue;
    if (!haveHeader) {
      if (line != header)
        throw InputError(path, lineNo, "expected the header '" + header + "', got '" + line + "'");
      haveHeader = true;
      continue;
    }
    std::stringstream ss(line);
    std::string a, b, c;
    if (!std::getline(ss, a, ',') || !std::getline(ss, b, ',') || !std::getline(ss, c, ','))
      throw InputError(path, lineNo, "expected three comma-separated numbers");
    double rate = 0, x = 0, y = 0;
    try {
      rate = std::stod(a);
      x = std::stod(b);
      y = std::stod(c);
    } catch (const std::exception&) {
      throw InputError(path, lineNo, "malformed number in '" + line + "'");
    }
    if (rows.find(rate) == rows.end()) {
      if (!rates.empty() && rate <= rates.back())
        throw InputError(path, lineNo, "strain rates must come in increasing blocks");
      rates.push_back(rate);
    }
    rows[rate].first.push_back(x);
    rows[rate].second.push_back(y * scale);
  }
  if (rates.empty()) throw InputError(path, lineNo, "no curve rows");
  std::vector<std::pair<double, LoadCurve>> out;
  for (double r : rates) {
    auto& xy = rows[r];
    out.emplace_back(r, LoadCurve(xy.first, xy.second, LoadCurve::Extrapolation::kLinear,
                                  path + " rate " + std::to_string(r) + " 1/s"));
  }
  return out;
}

}  // namespace

std::string tissueDataDir() {
  if (const char* env = std::getenv("COSTA_MODELS_DIR"); env && *env)
    return std::string(env) + "/tissue/data";
  return COSTA_TISSUE_SOURCE_DIR "/data";
}

std::vector<std::pair<double, LoadCurve>> muscleCurves(double stiffness_scale) {
  return readRateTable(tissueDataDir() + "/muscle_curves.csv", stiffness_scale,
                       "rate_per_s,engineering_strain,stress_Pa");
}

std::vector<std::pair<double, LoadCurve>> pelvisCurves(double mean_area_m2) {
  if (!(mean_area_m2 > 0)) throw InputError("pelvisCurves: mean area must be > 0 m^2");
  return readRateTable(tissueDataDir() + "/pelvis_force_compression.csv", 1.0 / mean_area_m2,
                       "rate_per_s,engineering_strain,force_N");
}

double pelvisMeanArea(double a_x, double a_y, double a_z, int axis) {
  const double a[3] = {a_x, a_y, a_z};
  if (axis < 0 || axis > 2) throw InputError("pelvisMeanArea: axis must be 0, 1 or 2");
  return 2.0 / 3.0 * M_PI * a[(axis + 1) % 3] * a[(axis + 2) % 3];
}

fe::MaterialCard rubberCard(double density, double bulk_Pa,
                            std::vector<std::pair<double, LoadCurve>> table,
                            const std::string& source, int tension) {
  // Table 3.1: MU 0.1, G = SIGF = 0, SGL = SW = ST = 1 (curves are engineering stress-strain),
  // TENSION 0 (unless `tension` says otherwise), RTYPE 1, AVGOPT 1.
  const std::map<std::string, double> v = {
      {"RO", density}, {"K", bulk_Pa}, {"MU", 0.1},      {"G", 0.0},       {"SIGF", 0.0},  {"SGL", 1.0},
      {"SW", 1.0},     {"ST", 1.0},    {"TENSION", static_cast<double>(tension)}, {"RTYPE", 1.0},   {"AVGOPT", 1.0}};
  fe::MaterialCurves curves;
  curves.tables["TBID"] = std::move(table);
  return fe::makeMaterial("simplified_rubber", v, source, curves);
}

fe::MaterialCard muscleCard(double density, int tension) {
  return rubberCard(density, kMuscleBulkModulus_Pa, muscleCurves(),
                    tension == 0 ? "muscle (thesis Table 3.1)" : "muscle (thesis Table 3.1 curves, TENSION " +
                                                                     std::to_string(tension) + ")",
                    tension);
}
fe::MaterialCard thoracicTissueCard() {
  return rubberCard(kThoracicTissueDensity, kMuscleBulkModulus_Pa, muscleCurves(),
                    "thoracic tissue (thesis Table 3.2)");
}
fe::MaterialCard armTissueCard() {
  return rubberCard(kArmTissueDensity, kMuscleBulkModulus_Pa, muscleCurves(),
                    "arm tissue (thesis Table 3.2)");
}
fe::MaterialCard abdomenCard(double density) {
  return rubberCard(density, kAbdomenBulkModulus_Pa, muscleCurves(kAbdomenStiffnessScale),
                    "abdomen (thesis 3.7.4-3.7.5)");
}
fe::MaterialCard pelvisCard(double density, double a_x, double a_y, double a_z) {
  return rubberCard(density, kMuscleBulkModulus_Pa, pelvisCurves(pelvisMeanArea(a_x, a_y, a_z, 1)),
                    "pelvis (thesis 3.5.2)");
}

}  // namespace models
}  // namespace costa
