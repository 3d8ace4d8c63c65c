// kindig_rib — runs the Kindig 2009 isolated-rib bending test on one rib and writes the model
// and test curves (developer tool; the tests run the same function).
//   kindig_rib RIB [elements] [ramp_ms] [E_GPa] [solid 0|1] [out.csv] [failure_MPa] [material]
//              [section_scale] [fail_plastic_%]
//   kindig_rib table MATERIAL [failure_MPa] [E_GPa] [solid 0|1] [cortex_mm] [section_scale] [fail_plastic_%]
//                    [first]   (first: elements erode at their first failed section point)
//   kindig_rib table-failure           the body's rib model plasticity_kindig_failure
//   kindig_rib fit [E_GPa]              the section scale matching Kindig's initial stiffness
//   kindig_rib fit-failure [scale]      the plastic failure strain matching Kindig's failure displacement
//     ribs 2–10 as a markdown table (corridor score, ISO R, peak force, failure displacement,
//     initial stiffness; model / PMHS mean). cortex_mm > 0 replaces the cortical thickness of
//     every rib (a sensitivity run).
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "models/thorax/kindig_rib_test.h"
#include "models/thorax/rib_geometry.h"

namespace {

int table(int argc, char** argv) {
  costa::models::KindigOptions o;
  o.material = argc > 2 ? argv[2] : "elastic_rate_failure";
  if (argc > 3) o.failureStress = 1e6 * std::atof(argv[3]);
  if (argc > 4 && std::atof(argv[4]) > 0) o.youngs = 1e9 * std::atof(argv[4]);
  if (argc > 5) o.solidSection = std::atoi(argv[5]) != 0;
  if (argc > 6) o.cortex_m = 1e-3 * std::atof(argv[6]);
  if (argc > 7 && std::atof(argv[7]) > 0) o.sectionScale = std::atof(argv[7]);
  if (argc > 8) o.plasticFailureStrain = 1e-2 * std::atof(argv[8]);  // [%] → [-]; < 0: Kemper's
  // erosion: "first" = at the first failed section point (kErodeOnFirstFailedPoint), else all points
  if (argc > 9 && std::string(argv[9]) == "first") o.erosionFraction = costa::models::kErodeOnFirstFailedPoint;
  const bool kemper = o.material == "plasticity";
  std::printf("material %s, %s, %s section%s\n", o.material.c_str(),
              kemper ? (o.plasticFailureStrain >= 0 ? "Kemper 2005 (E 13.9 GPa, yield 93.9 MPa, ETAN 1.67 GPa; FAIL below)" : "Kemper 2005 (E 13.9 GPa, yield 93.9 MPa, ETAN 1.67 GPa, fail 1.81 % plastic)")
                     : ("E " + std::to_string(1e-9 * o.youngs) + " GPa, failure " +
                        std::to_string(1e-6 * o.failureStress) + " MPa").c_str(),
              o.solidSection ? "solid" : "cortical",
              o.cortex_m > 0 ? (", cortex " + std::to_string(1e3 * o.cortex_m) + " mm").c_str() : "");
  if (o.sectionScale != 1.0) std::printf("section scale %.3f (a, b, t)\n", o.sectionScale);
  if (o.erosionFraction < 1) std::printf("elements erode at their first failed section point\n");
  if (kemper && o.plasticFailureStrain >= 0)
    std::printf("plastic failure strain FAIL %.4f %% (uniaxial total strain at failure %.4f %%)\n",
                100 * o.plasticFailureStrain, 100 * costa::models::ribFailureTotalStrain(o.plasticFailureStrain));
  std::printf("| rib | corridor | ISO R | F at mean end model / PMHS (N) | peak F model / PMHS (N) | d at "
              "peak model (mm) | d failure model / PMHS (mm) | first erosion (mm) | k0 model / PMHS "
              "(N/mm) | onset s/L | wall (s) |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::string plastic;
  for (int rib = 2; rib <= 10; ++rib) {
    const auto r = costa::models::runKindigRibTest(rib, o);
    char fail[32];
    if (r.failureDisplacement_m > 0)
      std::snprintf(fail, sizeof fail, "%.1f", 1e3 * r.failureDisplacement_m);
    else
      std::snprintf(fail, sizeof fail, "> %.0f", 1e3 * r.model.t.back());
    char ero[32];
    if (r.erosionDisplacement_m > 0)
      std::snprintf(ero, sizeof ero, "%.1f", 1e3 * r.erosionDisplacement_m);
    else
      std::snprintf(ero, sizeof ero, "none");
    char where[32];
    if (r.failureArcFraction >= 0)
      std::snprintf(where, sizeof where, "%.3f", r.failureArcFraction);
    else
      std::snprintf(where, sizeof where, "-");
    std::printf("| %d | %d/%d | %.3f | %.0f / %.0f | %.0f / %.0f | %.1f | %s / %.1f | %s | %.1f / %.1f | %s | %.1f |\n",
                rib, r.corridorRating.score, r.corridorRating.max_score, r.iso.R, r.forceAtMeanEnd_N,
                r.mean.y.back(), r.peakForce_N,
                r.meanPeakForce_N, 1e3 * r.peakDisplacement_m, fail, 1e3 * r.meanFailureDisplacement_m, ero,
                1e-3 * r.initialStiffness_N_per_m, 1e-3 * r.meanInitialStiffness_N_per_m, where, r.wall_s);
    if (r.plasticStrainAtMeanFailure > 0) {
      char buf[48];
      std::snprintf(buf, sizeof buf, " %d: %.2f %% (s/L %.3f);", rib, 100 * r.plasticStrainAtMeanFailure,
                    r.plasticStrainAtMeanFailureArcFraction);
      plastic += buf;
    }
    std::fflush(stdout);
  }
  if (!plastic.empty())
    std::printf("largest plastic strain at the PMHS failure displacement, rib:%s\n", plastic.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const char* usage =
      "usage: kindig_rib RIB [elements] [ramp_ms] [E_GPa] [solid] [out.csv] "
      "[failure_MPa] [material] [section_scale] [fail_plastic_%]\n       kindig_rib table MATERIAL [failure_MPa] [E_GPa] "
      "[solid] [cortex_mm] [section_scale] [fail_plastic_%] [first]\n       kindig_rib table-failure\n"
      "       kindig_rib fit [E_GPa]\n"
      "       kindig_rib fit-failure [section_scale]\n";
  if (argc >= 2 && (std::string(argv[1]) == "-h" || std::string(argv[1]) == "--help")) {
    std::printf("%s", usage);
    return 0;
  }
  if (argc < 2 || argv[1][0] == '-') {
    if (argc >= 2) std::fprintf(stderr, "kindig_rib: unknown option `%s`\n", argv[1]);
    std::fprintf(stderr, "%s", usage);
    return 2;
  }
  try {
    if (std::string(argv[1]) == "table") return table(argc, argv);
    if (std::string(argv[1]) == "table-failure") {
      // The body's rib model "plasticity_kindig_failure": Kemper plasticity, sections ×
      // kKindigSectionScale, FAIL = kKindigFailurePlasticStrain (CALIBRATED TO KINDIG 2009 FAILURE
      // DISPLACEMENT), elements eroding at their first failed point.
      char scale[32], fail[32];
      std::snprintf(scale, sizeof scale, "%.6g", costa::models::kKindigSectionScale);
      std::snprintf(fail, sizeof fail, "%.6g", 100 * costa::models::kKindigFailurePlasticStrain);
      char erosion[] = "first";
      char* args[] = {argv[0], argv[1], const_cast<char*>("plasticity"), const_cast<char*>("0"),
                      const_cast<char*>("0"), const_cast<char*>("0"), const_cast<char*>("0"), scale, fail, erosion};
      return table(10, args);
    }
    if (std::string(argv[1]) == "fit-failure") {
      // kindig_rib fit-failure [section_scale]: the plastic failure strain FAIL of the "plasticity"
      // rib that breaks ribs 2–10 at the PMHS failure displacement together (geometric mean):
      // kKindigFailurePlasticStrain, CALIBRATED TO KINDIG 2009 FAILURE DISPLACEMENT.
      costa::models::KindigOptions o;
      o.sectionScale = argc > 2 && std::atof(argv[2]) > 0 ? std::atof(argv[2]) : costa::models::kKindigSectionScale;
      std::vector<double> q;
      const double f = costa::models::fitKindigFailurePlasticStrain(o, &q);
      std::printf("section scale %.3f: largest plastic strain at the PMHS failure displacement, rib 2..10 (%%):",
                  o.sectionScale);
      for (double v : q) std::printf(" %.4f", 100 * v);
      std::printf("\nFAIL = geometric mean = %.4f %% (uniaxial total strain at failure %.4f %%)\n", 100 * f,
                  100 * costa::models::ribFailureTotalStrain(f));
      return 0;
    }
    if (std::string(argv[1]) == "fit") {  // kindig_rib fit [E_GPa]: the k0-matching section scale
      const double E = argc > 2 ? 1e9 * std::atof(argv[2]) : 13.9e9;
      std::vector<double> q;
      const double s = costa::models::fitKindigSectionScale(E, {}, &q);
      std::printf("E %.2f GPa: k0 PMHS / model per rib 2..10:", 1e-9 * E);
      for (double v : q) std::printf(" %.3f", v);
      std::printf("\nsection scale s = %.4f (I x %.3f)\n", s, s * s * s * s);
      return 0;
    }
    costa::models::KindigOptions o;
    const int rib = std::atoi(argv[1]);
    if (argc > 2) o.elements = std::atoi(argv[2]);
    if (argc > 3) o.ramp_s = 1e-3 * std::atof(argv[3]);
    if (argc > 4) o.youngs = 1e9 * std::atof(argv[4]);
    if (argc > 5) o.solidSection = std::atoi(argv[5]) != 0;
    if (argc > 7) o.failureStress = 1e6 * std::atof(argv[7]);
    if (argc > 8) o.material = argv[8];
    if (argc > 9 && std::atof(argv[9]) > 0) o.sectionScale = std::atof(argv[9]);
    if (argc > 10) o.plasticFailureStrain = 1e-2 * std::atof(argv[10]);  // [%] → [-]
    const auto r = costa::models::runKindigRibTest(rib, o);
    std::printf("rib %d: corridor %d/%d, ISO R %.3f (Z %.2f EP %.2f EM %.2f ES %.2f) steps %ld "
                "wall %.2f s, F(end) %.1f N vs mean %.1f N, d(end) %.1f mm%s\n",
                rib, r.corridorRating.score, r.corridorRating.max_score, r.iso.R, r.iso.Z, r.iso.EP,
                r.iso.EM, r.iso.ES, r.steps, r.wall_s, r.model.y.back(), r.mean.y.back(),
                1e3 * r.model.t.back(), r.fractured ? ", fractured" : "");
    if (argc > 6) {
      FILE* f = std::fopen(argv[6], "w");
      if (!f) return 1;
      std::fprintf(f, "displacement[m],force[N]\n");
      for (std::size_t i = 0; i < r.model.size(); ++i)
        std::fprintf(f, "%.6g,%.6g\n", r.model.t[i], r.model.y[i]);
      std::fclose(f);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kindig_rib: %s\n", e.what());
    return 2;
  }
  return 0;
}
