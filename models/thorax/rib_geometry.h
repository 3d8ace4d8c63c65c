// costa/models/thorax/rib_geometry.h — rib centroidal paths (Holcombe 2016 log-spiral model)
// and rib cross-sections.
//
// In-plane shape (Holcombe, Wang & Grotberg, "The effect of age and demographics on rib shape",
// J Anat 2016; algorithm of RibModeler.m in github.com/svenholcombe/rib-fitter, re-derived and
// implemented here from its description). The rib lies in its own plane with local axes
// (X, Y): the costovertebral (rib-head) centre at (0, 0), the distal (costochondral) end at
// (S_x, 0), the rib peak (the point of largest Y, where the path is parallel to X) at
// (PkX·S_x, PkY·S_x). In coordinates normalised by S_x the path has three pieces:
//  1. a straight segment from the origin leaving at the proximal inner angle φ_pia (degrees from
//     +X; > 90° means it starts backwards, as the rib neck runs posterolaterally),
//  2. a proximal log spiral r = e^{B_p θ}, tangent to segment 1 and reaching the peak with zero
//     slope,
//  3. a distal log spiral (mirrored, x = −e^{B_d θ} cos θ, y = e^{B_d θ} sin θ) from its maximum
//     (the peak) to the distal end (1, 0).
// Proximal spiral (p(θ) = e^{Bθ}(cos θ, sin θ), tangent direction angle θ + atan2(1, B)):
//   α = atan2(PkY, PkX) (the direction origin → peak);
//   θ_pk: the reversed tangent −p'(θ) points at angle −α (closed form
//         θ = −α − atan2(1,B) − π + 2πk, the k nearest π/2);
//   θ_max = 2 atan(√(B²+1) + B) (largest y of the spiral), θ_min = θ_max + π;
//   θ_o ∈ [θ_max, θ_min]: y(θ_o) = y(θ_pk) (the chord at the peak's height cuts the spiral again);
//   θ_ch ∈ [θ_max, θ_o]: the reversed tangent points at angle φ_pia − α (where segment 1 leaves);
//   the segment from p(θ_ch) along that direction meets the line y = y(θ_pk) at
//   x_e = x(θ_ch) − (y(θ_ch) − y(θ_pk)) / tan(φ_pia − α);
//   then X = R(α) · s · (p − (x_e, y(θ_pk))), s = |Pk| / (x(θ_pk) − x_e): the cut point goes to
//   the peak, (x_e, y_pk) to the origin.
// Distal spiral (q(θ) = e^{B_d θ}(−cos θ, sin θ)): maximum at θ_m = 2 atan(√(B_d²+1) + B_d);
//   θ_e > θ_m where the chord from q(θ_m) to q(θ_e) has the slope −PkY/(1 − PkX) of the line
//   peak → (1, 0); X = (q − q(θ_m)) · s_d + Pk with s_d = |(1,0) − Pk| / |q(θ_e) − q(θ_m)|.
//
// Cross-sections: hollow ellipses (cortical shell), see ribSection().
#pragma once

#include <array>
#include <string>
#include <vector>

#include "deformable/material_set.h"
#include "deformable/sections.h"

namespace costa::models {

/// One rib's Holcombe 2016 in-plane shape parameters.
struct RibShapeParams {
  int rib = 0;              ///< 1..12
  double Sx = 0;            ///< S_x: span head → distal end [m]
  double PkX = 0, PkY = 0;  ///< peak location / S_x [-]
  double proxInnerAngleDeg = 0;  ///< φ_pia [deg]
  double Bp = 0, Bd = 0;    ///< proximal / distal log-spiral growth [-]
};

/// Directory of the thorax data files (models/thorax/data; COSTA_MODELS_DIR/thorax/data when
/// that environment variable is set).
std::string thoraxDataDir();

/// The 12 ribs of sex "M" or "F" from the Holcombe 2016 table (default: the copy in
/// thoraxDataDir()). Throws InputError naming the file, line and column on a bad or missing row.
std::array<RibShapeParams, 12> readHolcombeRibs(const std::string& sex = "M",
                                                const std::string& path = "");

/// The centroidal path in the rib plane [m], (X, Y) as described above, resampled to `points`
/// points equally spaced in arc length, from the head (0, 0) to the distal end (S_x, 0).
/// Throws InputError if the parameters give no valid spiral (e.g. the tangent point lies past
/// the cut).
std::vector<std::array<double, 2>> ribCentroidalPath(const RibShapeParams& p, int points);

/// Arc length of the centroidal path [m] (dense polyline).
double ribPathLength(const RibShapeParams& p);

/// A rib's cross-section: a hollow ellipse, semi-axes a (in the rib plane, across the rib, i.e.
/// the pleural–cutaneous thickness) and b (normal to the rib plane: the superior–inferior
/// height), uniform cortical thickness t. ASSUMED typical adult-male mid-shaft values chosen
/// inside the population ranges of Holcombe et al. 2019 (J Anat 235:883, 6th rib: cortical
/// thickness about 0.7–1.4 mm, pleural mid-rib maxima ~1.4 mm) and Holcombe & Huang 2023
/// (Front Bioeng Biotechnol 11:1158242, total areas ~50–90 mm² for ribs 2–11); not measured per
/// rib, constant along each rib.
struct RibSectionDims {
  double a = 0, b = 0, t = 0;  ///< [m]
};

/// Section scale of the rib model "plasticity_kindig_section" (ThoraxOptions::ribSectionScale,
/// ribSection's `scale`), CALIBRATED TO KINDIG 2009 INITIAL STIFFNESS: the one factor on a, b
/// and t of every rib that makes the Kemper 2005 modulus (E = 13.9 GPa) rib match the Kindig
/// mean initial AP stiffness k0 of ribs 2–10 together (geometric mean of the nine k0 ratios;
/// k0 ∝ E·I ∝ s⁴): fitKindigSectionScale(13.9e9) (kindig_rib_test.h; `kindig_rib fit`) gave
/// 1.1510, per-rib k0 PMHS / model at s = 1: 1.36 1.30 1.92 1.81 2.27 2.46 1.96 1.58 1.50.
/// One number, not per rib. The scaled ribs 3–9 are 7.6 × 13.8 mm (a 1.04 mm cortex), total
/// area 82 mm² for rib 6, inside the 50–90 mm² range of Holcombe & Huang 2023 quoted above.
/// Because it is fitted to Kindig's initial slope, the Kindig rating of this section is not
/// an independent validation of its stiffness (its plastic plateau and fracture are: the scale
/// was not fitted to them). tests/models_thorax checks the fit still gives this value.
inline constexpr double kKindigSectionScale = 1.151;
RibSectionDims ribSectionDims(int rib);
/// The beam section of a rib: ellipticSection(a, b, a − t, b − t), section y axis in the rib
/// plane (normal to the path), z normal to the plane. `solid` = true fills it (no endosteal
/// void; the thesis's uniform-material ribs). `cortex_m` > 0 replaces the table's cortical
/// thickness t [m] (a sensitivity option, e.g. 1.4 mm: Holcombe et al. 2019's average mid-rib
/// pleural maximum — an upper value for a uniform cortex); it must be below min(a, b).
/// `scale` > 0 multiplies a, b and t (after `cortex_m`) by the same factor [-]: the section
/// grows geometrically similar, so A ∝ scale², I ∝ scale⁴ (see kKindigSectionScale).
fe::BeamSection ribSection(int rib, bool solid = false, int nr = 2, int ntheta = 8,
                           double cortex_m = 0.0, double scale = 1.0);

/// Rib (and sternum) bone material by name:
///  * "elastic_rate_failure" (thesis 2.3.1): linear elastic E (26 GPa in the thesis), ν 0.3,
///    brittle at the tensile principal stress `failureStress` (0 = never; the default 124.2 MPa
///    of callers is the ultimate stress of Kemper et al. 2005, Stapp 49:199, rib cortical
///    coupons at 0.5 /s), rate-independent (the thesis gives no rate law);
///  * "elastic": the same without failure;
///  * "plasticity" (the option): J2 bilinear, Kemper et al. 2005 means — E 13.9 GPa,
///    yield 93.9 MPa at 0.883 % strain, ultimate 124.2 MPa at 2.7 % strain, so the tangent
///    modulus ETAN = (124.2 − 93.9) MPa / (2.7 − 0.883) % = 1.67 GPa and failure at the plastic
///    strain 2.7 % − 124.2 MPa / 13.9 GPa = 1.81 %; `youngs` and `failureStress` are ignored.
///    `plasticFailureStrain` ≥ 0 replaces the 1.81 % (FAIL, effective plastic strain [-]; 0 = no
///    failure), e.g. kKindigFailurePlasticStrain; < 0 (default): Kemper's 1.81 %.
/// `fracture` (ThoraxOptions::ribFracture): "erode" (default) | "crack_closure" (the
/// elastic_rate_failure card's ElasticFailure::Params::crack_closure: a fractured beam fibre
/// carries compression across its closed crack, elastic_failure.h); "crack_closure" with
/// "plasticity" is an InputError (not implemented), with "elastic" (no failure) it has no effect.
/// Throws InputError for another name.
fe::SolidMaterial ribBoneMaterial(const std::string& kind, double density, double youngs,
                                  double failureStress, double plasticFailureStrain = -1.0,
                                  const std::string& fracture = "erode");

/// Effective plastic strain at failure [-] of the rib model "plasticity_kindig_failure" (the
/// "plasticity_kindig_section" rib, kKindigSectionScale, with FAIL replaced):
/// CALIBRATED TO KINDIG 2009 FAILURE DISPLACEMENT. It is the geometric mean over ribs 2–10 of
/// the largest effective plastic strain of any section point of the kKindigSectionScale
/// Kemper rib (failure off) when the end displacement reaches the PMHS failure displacement
/// (the Kindig mean curve's end): fitKindigFailurePlasticStrain (kindig_rib_test.h;
/// `kindig_rib fit-failure` reproduces it). One number for all ribs, from the Kindig component
/// data only (the body pendulums are the independent check). In uniaxial tension it fails at
/// the total strain ε_f = FAIL + σ_y(FAIL)/E = FAIL + (93.9 MPa + E_p FAIL)/13.9 GPa,
/// E_p = E·ETAN/(E − ETAN) (ribFailureTotalStrain).
/// Per rib 2–10 (kindig_rib fit-failure, 20 beams): 0.2510 0.6341 0.5196 0.6938 0.8322 0.6382
/// 0.8048 0.7908 1.2021 %, geometric mean 0.6586 % (uniaxial total strain at failure 1.424 %, about
/// half of Kemper's coupon 2.7 %). The section points sample the outer fibre at about 0.87 of
/// the surface strain, so the surface strain at the onset is about 1.6 %.
inline constexpr double kKindigFailurePlasticStrain = 0.006586;

/// Part::erosionFraction of the "plasticity_kindig_failure" rib parts (ThoraxOptions::
/// ribErosionFraction, KindigOptions::erosionFraction): any value ≤ 1/(points per element) makes
/// the FIRST failed section point erode its element (deformable/solver: ⌈fraction·points⌉ ≥ 1),
/// so the fracture is the one the calibration defines (the Kindig onset) and the rib separates
/// there, as a fractured PMHS rib does. (With 1 = every point, a partly failed section stays,
/// rings at ±300 N in the Kindig fixture and the body counts it only once every point failed.)
inline constexpr double kErodeOnFirstFailedPoint = 1e-9;

/// Total uniaxial strain [-] at which the "plasticity" rib bone with effective plastic failure
/// strain `fail` fails in monotonic uniaxial tension: ε_f = fail + σ_y(fail)/E, σ_y(ε̄ᵖ) = 93.9 MPa
/// + E_p ε̄ᵖ, E_p = E·ETAN/(E − ETAN), E = 13.9 GPa, ETAN = 1.67 GPa (Kemper 2005 means). Small
/// strain (the hypoelastic update integrates the rate, so a finite-strain coupon differs by O(ε²)).
double ribFailureTotalStrain(double fail);

}  // namespace costa::models
