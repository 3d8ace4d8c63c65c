// costa/models/thorax/thoracic_wall.h — the deformable thorax of the hybrid body: 12 rib pairs,
// costal cartilage, sternum and the thoracic-wall tissue, generated from models/skeleton's
// Anatomy (Ground G: x anterior, y left, z up, m).
//
// Ribs. Each rib's Holcombe 2016 centroidal path (rib_geometry.h) is placed with its origin at
// the rib-head centre Anatomy::costovertebral_G and its plane oriented by three documented
// angles (kRibAngles in thoracic_wall.cpp, left side; the right side is the mirror image y → −y):
// starting from the rib's local axes X (head → distal end) = +x, Y (toward the peak) = +y,
// Z = +z, the rib is turned by
//   γ (bucket handle) about X: Y tips down for γ < 0 (the lateral shaft hangs below the chord),
//   β (pump handle) about +y: the distal end drops for β > 0 (ribs slope down anteriorly),
//   ψ (lateral swing) about +z: the distal end swings laterally for ψ > 0,
// i.e. x_G = head + R_z(ψ) R_y(β) R_x(γ) (X, Y, 0). The angles were chosen BY EYE (front, side and
// top views against the sternum landmarks of Anatomy) so that costochondral ends lie behind and
// lateral of the sternum and the lower ends reach the costal margin; they are not fitted to a
// data set. Beams: Belytschko–Schwer (elements/beam2_bs.h) with the rib's cross-section
// (ribSection), one part per rib and side ("rib6_left"), elastic with rate-independent tensile
// failure (elastic_rate_failure, E = 26 GPa, thesis 2.3.1) or Kemper 2005 plasticity.
//
// Cartilage (part "costal_cartilage"): ribs 1–7 from the distal rib end to the sternum edge at
// its attachment height (rib 1 halfway down the manubrium, rib 2 at the sternal angle, ribs 3–7 evenly
// down the body to the xiphisternal junction); ribs 8–10 to 60 % along the cartilage of the rib
// above (beam-only nodes); ribs 11–12 a two-element free tip. Elastic, E = 400 MPa (thesis 3.4
// baseline) or "literature" 40 MPa (thesis 3.4: 400 MPa is "an increase of one magnitude as
// compared to actual costal cartilage"). Sternocostal joints (ThoraxOptions::sternocostal):
// pair 1 is a rigid beam connection (thesis 2.1: "a primary cartilaginous joint with zero
// freedom of motion"); pairs 2–7 either rigid too or, by default, "compliant": the thesis's
// spherical joints (with Schultz 1974 moment curves) are replaced by an equivalent near-pin,
// the last cartilage element of each chain carrying a section of low bending and torsion
// stiffness (part "sternocostal_joint", see thoracic_wall.cpp for the number and its basis).
//
// Sternum (parts "manubrium", "sternum_body", "xiphoid"): beams along the mid-sagittal line
// through the ring's anterior midline nodes, from the jugular notch to the xiphoid tip, plus
// short cross beams from the midline to the cartilage attachment at each rib row; sternum
// material as the ribs (thesis 2.3.1).
//
// Thoracic wall (part "thoracic_wall", one-point hexes): a structured grid of rings, one per rib
// row (plus interpolated rows in "standard"), each ring running from the posterior midline
// (a bridge between the left and right rib angles, behind the spine) along the rib from its
// angle (its most posterior point) to the distal end, then along the cartilage (rows 1–7) or
// a convex anterior path (rows 8–12) to the anterior midline (the sternum for rows 1–8), and
// back along the right side. The inner surface of the wall SHARES the rib, cartilage and
// sternum nodes (the rib neck between head and angle is beam only); intercostal spaces are
// filled by the same grid. The outer (skin) surface is the inner surface offset along its
// horizontal outward normal by t(n) = t_f max(n_x,0)² + t_b max(−n_x,0)² + t_s n_y², with the
// front, back and side thicknesses t_f, t_b, t_s CALIBRATED (solved, not measured) so that the
// skin section at Anatomy::chest_level_z_m has the chest depth and width of the Anatomy
// (237 mm, 327 mm). Where that straight offset makes hexes outside the mesh-quality limits
// (rib 1's roof at the neck, the costal margin, the scapular recess's taper), their mid-layer and
// skin nodes are moved by the quality smoother (hex_smooth.h; skin nodes in the skin's tangent
// plane, inner nodes never; ThoraxOptions::smoothWall). Material: simplified rubber (MAT_181) with K = 2480 MPa and ρ = 2400 kg/m³
// (thesis Tables 3.1–3.2, thoracic layout); the stress–strain table is the caller's
// (ThoraxOptions::tissueMaterial, e.g. the tissue owner's Table 3.1 card) or an ASSUMED
// placeholder (thoracic_wall.cpp) when none is given.
//
// Resolutions: "coarse" (tests, calibration) and "standard" (2× along the rib, 2× between
// ribs — the thesis's refinement of 3.2.2 — and 2 hexes through the wall).
#pragma once

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "deformable/mesh.h"
#include "models/skeleton/anatomy.h"

namespace costa::models {

struct ThoraxOptions {
  std::string resolution = "coarse";  ///< "coarse" | "standard"
  std::string cartilage = "thesis";   ///< "thesis" (E = 400 MPa) | "literature" (E = 40 MPa)
  /// > 0: costal cartilage (and sternocostal joint) Young's modulus [Pa] instead of the
  /// `cartilage` value (a sensitivity option: the thesis's 400 MPa is "elevated to account for
  /// the void spaces", thesis 3.4 / 4.3.1; 0 = the `cartilage` choice).
  double cartilageYoungs_Pa = 0.0;
  double tissueDensity = 2400.0;      ///< ρ [kg/m³], thesis Table 3.2 (thoracic)
  double ribDensity = 2000.0;         ///< ρ [kg/m³], ribs and sternum (ASSUMED cortical bone)
  /// Ribs and sternum: "elastic_rate_failure" (thesis 2.3.1) or "plasticity" (Kemper 2005),
  /// see ribBoneMaterial (rib_geometry.h).
  std::string ribMaterial = "elastic_rate_failure";
  double ribYoungs = 26e9;            ///< E [Pa], thesis 2.3.1 (elastic_rate_failure)
  /// Tensile failure stress of ribs and sternum [Pa]: Kemper et al. 2005 (Stapp 49:199) mean
  /// ultimate stress of rib cortical coupons, 124.2 MPa (the thesis gives none); 0 = no failure.
  double ribFailureStress = 124.2e6;
  /// ribMaterial "elastic_rate_failure": what a fractured rib or sternum section point carries:
  /// "erode" (nothing; the element erodes when all its points have failed) | "crack_closure"
  /// (compression across the closed crack, σ = E min(ε, 0); no erosion;
  /// deformable/materials/elastic_failure.h). InputError for other values, and for
  /// "crack_closure" with ribMaterial "plasticity".
  std::string ribFracture = "erode";
  bool solidRibSections = false;      ///< true: solid ellipses instead of cortical shells
  /// > 0: uniform cortical thickness of every rib section [m] instead of ribSectionDims'
  /// ASSUMED table (sensitivity option; see ribSection and models/thorax/README.md).
  double ribCortex_m = 0.0;
  /// Uniform scale of every rib section's a, b and t [-] (ribSection's `scale`; 1 = the ASSUMED
  /// table). The rib model "plasticity_kindig_section" of models/body uses ribMaterial
  /// "plasticity" with kKindigSectionScale (rib_geometry.h: calibrated to Kindig 2009 initial
  /// stiffness). Ribs only: the sternum's sections do not change.
  double ribSectionScale = 1.0;
  /// ribMaterial "plasticity": effective plastic strain at failure of the RIBS [-] (ribBoneMaterial's
  /// plasticFailureStrain); < 0: Kemper's 1.81 %. The rib model "plasticity_kindig_failure" of
  /// models/body sets kKindigFailurePlasticStrain (CALIBRATED TO KINDIG 2009 FAILURE DISPLACEMENT).
  /// Ribs only: the sternum keeps Kemper's 1.81 % (the calibration is of ribs).
  double ribPlasticFailureStrain = -1.0;
  /// Part::erosionFraction of the rib parts (1 = an element erodes when all its section points
  /// have failed; kErodeOnFirstFailedPoint = at its first failed point, the
  /// "plasticity_kindig_failure" rib model). Ribs only.
  double ribErosionFraction = 1.0;
  double cartilageDensity = 1100.0;   ///< ρ [kg/m³] (ASSUMED)
  /// Uniform scale of the Holcombe rib paths [-] (1 = the mean male shapes). With 1 the cage is
  /// narrow for the GEBOD chest breadth and the calibrated lateral wall is 51 mm thick; > 1
  /// widens the cage (a sensitivity option, not a fitted value).
  double ribScale = 1.0;
  /// Sternocostal joints of pairs 2–7: "rigid" (the cartilage is one continuous beam into the
  /// sternum) or "compliant" (thesis 2.1 / issue #6: pair 1 fixed, pairs 2–7 through spherical
  /// joints; here the equivalent compliance: the last cartilage element of each of pairs 2–7 is
  /// part "sternocostal_joint", same material and area as the cartilage but a section whose
  /// bending and torsion stiffness give the joint a rotational stiffness of about
  /// kSternocostalJointStiffness_Nm_per_rad — a near-pin that still carries axial and shear
  /// force). Pair 1 stays rigid in both.
  std::string sternocostal = "compliant";
  /// Element of the thoracic wall (part `thoracic_wall`): "one_point" (fe::ElementType::
  /// kHex8OnePoint, Flanagan–Belytschko one-point hex + the part's hourglass control: the
  /// default) | "selective" (fe::ElementType::kHex8Selective: 2x2x2 Gauss deviatoric + mean
  /// dilatation, no hourglass modes, so no hourglass control and no hourglass energy; ~8x the
  /// material calls per element). The wall is one hex layer thick at coarse, two at standard
  /// (thoracic_wall.cpp Res::l): the selective hex resists bending through the thickness with its own
  /// stiffness, but one layer of it LOCKS in bending (parasitic shear; measured in
  /// tests/deformable/test_wall_slab_bending.cpp and models/thorax/README.md item 7).
  std::string wallElement = "one_point";
  /// Thoracic-wall material (e.g. models/tissue's Table 3.1 rubber card); empty: the ASSUMED
  /// placeholder rubber with the thesis K and the tissueDensity above.
  std::optional<fe::SolidMaterial> tissueMaterial;
  /// Scapular recess (issue #6 (b): models/shoulder's FE scapula glides on the cage). Empty: none
  /// (the wall's one hex layer runs from the ribs to the skin everywhere, and the rigid scapula
  /// lies inside it). Set (models/shoulder scapularRecess() does, for ShoulderOptions::fe_bones):
  /// on each side the wall cells that hold a point of the blade (their hex from the inner face
  /// to the skin pushed `margin_m` further out) are cut back to `floorDepth_m` along the wall
  /// normal: the ribs and the wall's inner surface are unchanged, the cells' outer face becomes
  /// the recess FLOOR, the master surface the blade slides on (cells next to the recess taper
  /// from the floor to the skin). The tissue outside the scapula is then models/shoulder's layer
  /// on the blade. See the .cpp for why a recess (and not a split wall).
  struct ScapularRecess {
    std::vector<std::array<double, 3>> points_m;  ///< left blade points (x, y > 0, z) [m], Ground
    double floorDepth_m = 0.009;                  ///< wall thickness at the floor [m]
    double margin_m = 0.005;                      ///< outward reach beyond the skin [m]
  };
  std::optional<ScapularRecess> scapularRecess;
  /// Quality smoothing of the wall's mid-layer and skin nodes where the straight offset makes
  /// hexes outside the limits of models/body/mesh_quality.h (thoracic_wall.cpp, "wall node
  /// positions"; models/thorax/README.md "Wall mesh quality at the neck"). false: the straight
  /// offset of before (coarse 12 of 252 hexes outside, standard 86 of 1 872, with the body's
  /// recess) — for comparison and for tests of the offset rule.
  bool smoothWall = true;
};

/// The thoracic-wall material of these options: tissueMaterial, or the ASSUMED placeholder
/// rubber with tissueDensity (models/shoulder gives the tissue over the scapula the same card).
fe::SolidMaterial thoracicWallMaterial(const ThoraxOptions& options);

struct ThoraxMesh {
  std::map<std::string, int> parts;  ///< part index by name
  int part(const std::string& name) const;  ///< throws InputError naming the part
  /// Node indices of each rib, head first, distal end last: ribNodes[rib-1][side 0 left, 1 right].
  std::array<std::array<std::vector<int>, 2>, 12> ribNodes;
  std::array<std::array<int, 2>, 12> ribHeadNode{};   ///< ribNodes[r][s].front()
  /// Element ids (fe::ElementBlock::elementIds) of each rib part's beams, head first:
  /// ribElements[rib-1][side]. Each rib part holds only these beams, in this order, so entry k
  /// is also element k of the part's block (e.g. for the erosion status of BlockState).
  std::array<std::array<std::vector<int>, 2>, 12> ribElements;
  /// Arc length from the rib head to the midpoint of each of those elements, along the rib's
  /// beam chain in the reference configuration [m], and the same as a fraction s/L of the
  /// chain's length L (ribLength) [-] — where along the rib a fracture lies.
  std::array<std::array<std::vector<double>, 2>, 12> ribElementArcLength;
  std::array<std::array<std::vector<double>, 2>, 12> ribElementArcFraction;
  std::array<std::array<double, 2>, 12> ribLength{};  ///< L: head to distal end [m]
  /// Element ids of the sternocostal joint elements of pairs 2–7 ([pair-2][side]; −1 when
  /// ThoraxOptions::sternocostal is "rigid"): the last cartilage element of each chain.
  std::array<std::array<int, 2>, 6> sternocostalJointElements{};
  std::vector<int> sternumNodes;                      ///< every sternum beam node
  int jugularNode = -1;                               ///< top of the manubrium
  std::vector<int> cartilageNodes;
  /// Each rib's cartilage chain, distal rib end first: [rib-1][side]. Ribs 1–7 end on the
  /// sternum edge, 8–10 on a node of the chain above, 11–12 at a free tip.
  std::array<std::array<std::vector<int>, 2>, 12> cartilageChains;
  std::vector<int> skinNodes;                         ///< outer surface
  std::vector<std::array<int, 4>> skinQuads;          ///< outer faces (outward normal)
  std::vector<int> innerNodes;                        ///< inner surface (cage side)
  std::vector<std::array<int, 4>> innerQuads;         ///< inner faces (normal into the cavity)
  /// Inner nodes of the posterior bridge behind the spine (to tie to the vertebrae); no rib node.
  std::vector<int> posteriorNodes;
  /// ThoraxOptions::scapularRecess: the outer (floor) nodes of the recessed cells [side], and
  /// the number of recessed cells per side (0 without a recess). The floor faces are skinQuads.
  std::array<std::vector<int>, 2> recessFloorNodes;
  std::array<int, 2> recessCells{};
  /// Skin rings (ordered around the body, starting at the posterior midline, left side first).
  std::vector<int> chestBandRib4, chestBandXiphoid, chestBandRib10;
  std::array<int, 2> accelerometerRib4{}, accelerometerRib8{};  ///< lateral-most rib node [side]
  // Calibration and measurement (m).
  double thicknessFront = 0, thicknessBack = 0, thicknessSide = 0;  ///< t_f, t_b, t_s
  /// Skin section at Anatomy::chest_level_z_m, from the built outer nodes (the recess included).
  double chestDepth = 0, chestWidth = 0;
  double tissueMass = 0;                  ///< [kg] (from the wall volume and density)
  /// Wall mesh quality smoothing (thoracic_wall.cpp, hex_smooth.h): the least normalised hex
  /// quality q (≥ 1: within the limits of models/body/mesh_quality.h) of the straight offset and
  /// after smoothing, the hexes with q < 1 before and after, the nodes moved and the largest
  /// move of a skin node [m].
  double wallQualityBefore = 1, wallQualityAfter = 1;
  int wallHexesBelowBefore = 0, wallHexesBelowAfter = 0, wallNodesMoved = 0;
  double wallSkinMaxMove_m = 0;
  int hexCount = 0, beamCount = 0;
};

/// Rotational stiffness of a compliant sternocostal joint element [N·m/rad] (ASSUMED, see
/// thoracic_wall.cpp).
inline constexpr double kSternocostalJointStiffness_Nm_per_rad = 1.0;

/// Documented rib-plane angles of the left rib `rib` (1..12): {ψ, β, γ} [deg] (see above).
std::array<double, 3> ribPlaneAnglesDeg(int rib);

/// Adds the thorax to `builder` (materials, sections, parts, nodes, elements) and returns the
/// part and node-set map. Throws InputError on unknown options or geometry that cannot be meshed.
ThoraxMesh buildThorax(fe::MeshBuilder& builder, const Anatomy& anatomy,
                       const ThoraxOptions& options = {});

/// Extent of the section of the closed quad surface `quads` (node positions X, 3 per node) with
/// the plane z = z0: {min x, max x, min y, max y} [m] of the cut polygon.
std::array<double, 4> sectionExtent(const std::vector<double>& X,
                                    const std::vector<std::array<int, 4>>& quads, double z0);

}  // namespace costa::models
