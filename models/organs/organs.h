// costa/models/organs/organs.h — the thoracic organs of the hybrid body (issue #6): heart,
// left and right lungs, aorta and superior vena cava, diaphragm, generated from parameters
// inside the rib-cage envelope given by the skeletal landmarks (models/skeleton/anatomy.h).
//
// Frames and units: Ground G of the GEBOD skeleton (x anterior, y LEFT, z up), metres, SI.
// Every organ is a structured hex mesh generated from a few numbers (sizes from anatomy texts,
// cited in organs.cpp next to each number; "ASSUMED" where no source fixes it):
//   * cavity envelope: per height z an ellipse (centre x_c, AP semi-axis a, lateral semi-axis
//     b) between the diaphragm (xiphoid / rib-10 level) and rib 1, from the sternum, the
//     vertebral column and the chest depth / width minus the thoracic wall (CavityEnvelope);
//   * heart: an ellipsoid (Guccione myocardium, thesis eq. 2.3–2.4) around a blood core
//     (elastic blood-like solid, as the thesis's "chambers filled with linear elastic fluid"),
//     long axis from the base (right, posterior, superior) to the apex (left, anterior,
//     inferior); fibres by a rule (Streeter 1969 helix), see applyHeartFibres;
//   * lungs: the envelope section lateral to the mediastinum (spine, heart, great vessels)
//     meshed by a transfinite (Coons) map per level, stacked from the diaphragm to rib 1
//     (Fung/Vawter lung strain energy, thesis eq. 2.1–2.2);
//   * aorta (ascending, arch, descending just left of the spine) and superior vena cava:
//     swept tubes of hexes (elastic blood-like solid) whose outer surface carries a
//     Belytschko–Tsay shell wall sharing its nodes (thesis 2.3.4: "shelled elements filled
//     with linear elastic solid elements to represent blood");
//   * diaphragm: a shell disc closing the cavity at z_diaphragm.
// Cavity layout (OrganOptions::cavity): "thesis" = the organs leave a void of `thesis_gap_m`
// to the cage and to each other (the thesis model's voids, Deng 1999 / Chang 2001, which the
// thesis compensated with 2400 kg/m³ wall tissue and 400 MPa cartilage — both owned by the
// thorax and tissue parts, not here); "filled" = the organs fill the cavity up to
// `filled_gap_m` (thesis recommendation 6.2) with literature densities.
#pragma once

#include <Eigen/Core>
#include <array>
#include <map>
#include <string>
#include <vector>

#include "deformable/materials/registry.h"
#include "deformable/mesh.h"
#include "deformable/state.h"
#include "models/skeleton/anatomy.h"

namespace costa::models {

/// One level of the cage's inner envelope: the ellipse ((x − x_c)/a)² + (y/b)² ≤ 1 at height z.
struct CavityLevel {
  double z = 0;         ///< [m]
  double x_centre = 0;  ///< x_c [m]
  double semi_ap = 0;   ///< a, antero-posterior semi-axis [m]
  double semi_lat = 0;  ///< b, lateral semi-axis [m]
};

/// The inner surface of the thoracic wall as a stack of ellipses, linear in z between levels
/// (levels at the rib-head heights of ribs 1..10 and at the diaphragm), closed by the
/// diaphragm plane below and the rib-1 plane above.
struct CavityEnvelope {
  std::vector<CavityLevel> levels;  ///< ascending z
  double z_bottom() const { return levels.front().z; }
  double z_top() const { return levels.back().z; }
  CavityLevel at(double z) const;   ///< interpolated, clamped to [z_bottom, z_top]
  /// Signed clearance [m] of p to the envelope (> 0 inside): the least of the distances to the
  /// top and bottom planes and to the level's ellipse (exact point-to-ellipse distance in the
  /// horizontal plane; negative outside).
  double clearance(const Eigen::Vector3d& p) const;
  bool contains(const Eigen::Vector3d& p, double tol_m = 1e-9) const {
    return clearance(p) >= -tol_m;
  }
};

struct ThoraxMesh;  // models/thorax/thoracic_wall.h

struct OrganOptions {
  std::string cavity = "filled";       ///< "thesis" | "filled"
  std::string resolution = "coarse";   ///< "coarse" | "standard"
  /// Thoracic wall thickness subtracted from the chest depth and width (skin to the inner
  /// surface of the cage) [m]: 20–25 mm (ribs + intercostals + muscle, issue #6 brief);
  /// 22.5 mm the middle. ASSUMED, the same at every level.
  double wall_thickness_m = 0.0225;
  /// "thesis": void between organs and cage and between organs [m]. ASSUMED (the thesis gives
  /// no number; 10 mm reads as the visible gaps of its Figures 2.6b, 2.8b, 3.1).
  double thesis_gap_m = 0.010;
  /// "filled": clearance left so the surfaces start just apart for contact [m].
  double filled_gap_m = 0.002;
  /// Bulk modulus of the blood-like solid (heart core, vessels) [Pa]: water's 2.2 GPa by
  /// default. Its 5 mm vessel cells set the organs' stable step (≈ 1.4 µs coarse); a lower
  /// value (e.g. 0.22 GPa: dt × 3.2) trades blood compressibility for speed.
  double blood_bulk_modulus_Pa = 2.2e9;
  /// The deformable thorax built into the SAME builder before the organs (models/thorax;
  /// its innerQuads, normal into the cavity). nullptr: the organs fill the landmark envelope
  /// (cavityEnvelope). Given: the envelope is inscribed in the wall's inner surface and
  /// corrected until every organ node keeps its clearance to the wall by signed distance
  /// (InnerWall): the layout's gap (thesis_gap_m or filled_gap_m), the diaphragm
  /// min(gap, filled_gap_m). OrgansMesh::envelope is then the fitted one.
  const ThoraxMesh* wall = nullptr;
  /// Element of the heart's myocardium: "hex8_sri" (selective-reduced, no hourglass modes; the
  /// default) or "hex8_1pt" (one point, the part's default viscous hourglass control).
  std::string heart_element = "hex8_sri";
  /// Myocardium cell layers through the heart wall (the O-grid's radial shells between the
  /// blood–myocardium interface and the epicardium, equal thickness in the unit ball).
  /// 0 = the resolution's default (coarse 1, standard 2); 1..8 otherwise (InputError). At
  /// coarse resolution one layer is a 16–30 mm cell over 5–9 mm blood cells; 3 layers make the
  /// wall cells 5–10 mm thick (models/organs/README.md, "Impacts with the organ contacts").
  int heart_wall_layers = 0;
  /// The blood inside the heart: "solid" (the default: heart_blood hexes of the blood-like
  /// elastic solid, the thesis's "chambers filled with linear elastic fluid") or "fluid_cavity"
  /// (no blood elements: a closed-volume fluid, deformable/ FluidCavity, uniform pressure
  /// p(V) on the myocardium's inner surface; its mass ρ_blood V0 lumped onto that surface).
  std::string heart_blood = "solid";
  /// The myocardium's card: "guccione" (the default: thesis eq. 2.3–2.4, Guccione 1991's passive
  /// constants C = 0.88 kPa, b1 18.5, b2 3.58, b3 1.63, bulk penalty 2.2 GPa; its small-strain
  /// shear moduli C·b/2 ≈ 0.7–1.6 kPa, shear wave √(G/ρ) ≈ 1 m/s) or "muscle" (models/tissue's
  /// rate-dependent simplified rubber of thesis Table 3.1, K = 2.48 GPa, the heart's density: a
  /// skeletal-muscle stand-in for the impact-rate myocardium, ASSUMED — the thesis gives the
  /// heart only the passive Guccione law; models/organs/README.md "Impact options, session 6").
  /// With "muscle" the rule-based fibres are not used (the card is isotropic): applyHeartFibres
  /// then does nothing. InputError for other values.
  std::string heart_myocardium = "guccione";
  /// The blood of the aorta and the SVC: "solid" (the default: blood-like hexes inside the shell
  /// walls) or "fluid_cavity" (no blood hexes: each vessel's wall shells, closed at both ends by
  /// caps of wall shells, enclose a deformable/ FluidCavity, p = K ln(V0/V), K =
  /// blood_bulk_modulus_Pa, ρ V0 lumped onto the wall; the glues that ended on the blood then
  /// end on the wall). The lungs' contacts with the vessels are then left out (the surface
  /// contact needs hex faces). InputError for other values.
  std::string vessel_blood = "solid";
  /// ζ of every organ fluid cavity's volume mode (deformable/elements/fluid_cavity.h: a viscous
  /// pressure q = −(2ζ/ω)(K/V) V̇, its work to Energies::damping); 0 = undamped (the default,
  /// LS-DYNA's linear fluid). A numerical damping of the stiff cavity mode (the blood hexes it
  /// replaces had bulk viscosity), not a property of blood: ASSUMED values. 0 <= ζ < 10.
  double cavity_damping_ratio = 0;
  /// The lungs' mesh: "cgrid" (the default: the C-grid of Resolution::lung_nu × lung_nv cells
  /// per level, tips cut where a section is narrower than 15 mm) or "smooth" (fewer, thicker
  /// cells across — 2 coarse / 3 standard — and the section's tips limited to move at most
  /// 1 mm in x per mm in z between levels, so no cell is sheared by a tip that jumps; the
  /// lung loses the tip volume that would move faster). InputError for other values.
  std::string lung_mesh = "cgrid";
  /// Sweeps of the lungs' quality smoothing (models/thorax/hex_smooth.h, session 8): each lung's
  /// nodes moved in their level plane to raise the worst cell's quality (mesh_quality.h's
  /// limits, target 10 % inside them); every node stays inside its level's section as built
  /// (boundary nodes slide on it or move inward: the lung only shrinks, so no node leaves the
  /// envelope/wall or nears an obstacle). 0 = off (the meshes of session 7). 0..1000.
  int lung_smoothing_sweeps = 60;
};

/// Nodes to tie to a spine body (a vertebra of Anatomy::vertebra_names).
struct OrganSpineTie {
  std::string name;       ///< e.g. "aorta_T6"
  std::string vertebra;   ///< e.g. "T6"
  std::vector<int> nodes; ///< node indices in the builder
};
/// Nodes to glue (tied contact, node-to-surface with offset) onto a part's outer surface: the
/// organ attachments that run through soft structures (great vessels into the heart base,
/// pulmonary hilum, pericardial ligaments to the diaphragm).
struct OrganGlue {
  std::string name;
  std::vector<int> slave_nodes;
  std::string master;     ///< part name in OrgansMesh::part
  int master_part = -1;
};
/// A sliding contact the body owner wires (couplings/surface_contact.h): the organ part's
/// boundary nodes (slave) against the other side's faces. other_part = −1 with other
/// "thoracic_wall": the inner surface of the thoracic wall (models/thorax), not built here.
struct OrganContact {
  std::string name;
  int organ_part = -1;
  std::string other;
  int other_part = -1;
};

/// A closed-volume fluid of the organs (OrganOptions::heart_blood = "fluid_cavity"): the
/// myocardium's inner faces, added to the builder as a deformable/ FluidCavity.
struct OrganFluidCavity {
  std::string name;            ///< e.g. "heart_blood"
  std::vector<int> faces;      ///< 4 builder node indices per quad, right-hand normal OUT of the fluid
  double density_kg_m3 = 0;    ///< ρ of the fluid
  double bulk_modulus_Pa = 0;  ///< K of the fluid
  double volume_m3 = 0;        ///< V0, the enclosed reference volume (divergence theorem)
  int cavity = -1;             ///< index in the built Mesh's fluid cavities
};

struct OrganMass {
  double model_kg = 0;        ///< this model (parts listed in `parts`)
  double literature_kg = 0;   ///< reference value (0: none)
  std::string source;         ///< of the reference value
  std::vector<std::string> parts;
};

struct OrgansMesh {
  std::map<std::string, int> part;                    ///< part index by name
  std::map<std::string, double> part_mass_kg;         ///< ρ·V (solids), ρ·t·A (shells)
  std::map<std::string, OrganMass> organ_mass;        ///< heart, lungs, aorta, svc, diaphragm
  std::map<std::string, std::vector<int>> node_sets;  ///< named node sets (indices)
  std::vector<OrganSpineTie> spine_ties;
  std::vector<OrganGlue> glues;
  std::vector<OrganContact> contacts;
  /// heart_blood = "fluid_cavity": the heart's (first); vessel_blood = "fluid_cavity":
  /// "aorta_blood" and "svc_blood" (after the heart's, if any)
  std::vector<OrganFluidCavity> fluid_cavities;
  std::vector<int> nodes;                             ///< every organ node (indices)
  CavityEnvelope envelope;
  double z_diaphragm_m = 0;
  /// Unit fibre direction (reference) per heart myocardium element, in the part's element
  /// order (applyHeartFibres writes them into a State); empty with heart_myocardium = "muscle".
  std::vector<Eigen::Vector3d> heart_fibres;
  /// The heart ellipsoid: centre [m], axes (columns: long axis base→apex, breadth,
  /// thickness), semi-axes [m]; the vessel centrelines (stations of the swept meshes) and radii.
  Eigen::Vector3d heart_centre = Eigen::Vector3d::Zero();
  Eigen::Matrix3d heart_axes = Eigen::Matrix3d::Identity();
  Eigen::Vector3d heart_semi_axes = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> aorta_centreline, svc_centreline;
  std::vector<double> aorta_radius, svc_radius;
  /// Geometry summary for reports: name → value [m] (heart semi-axes, vessel radii, ...).
  std::map<std::string, double> geometry_m;
  double total_mass_kg() const;
};

/// The cage's inner envelope from the landmarks (wall thickness from options).
CavityEnvelope cavityEnvelope(const Anatomy& anatomy, const OrganOptions& options);

/// Checks the options that name a choice or a range (cavity, resolution, heart_wall_layers,
/// heart_blood, heart_myocardium, vessel_blood, cavity_damping_ratio, lung_mesh,
/// lung_smoothing_sweeps). The InputError names `key_prefix` + the option's name and the
/// expected values, e.g. "organs: heart_blood: expected solid or fluid_cavity, got `water`";
/// cases pass "--set organ_" so the message names the --set key (cases/harness/body_keys.cpp).
void checkOrganOptions(const OrganOptions& options, const std::string& key_prefix = "organs: ");

/// Adds the organs to `builder` (materials, parts, nodes, elements). Throws InputError for an
/// unknown cavity layout or resolution, or when the landmarks leave no room for an organ.
OrgansMesh buildOrgans(fe::MeshBuilder& builder, const Anatomy& anatomy,
                       const OrganOptions& options = {});

/// Writes the rule-based myocardial fibres into the Guccione history of the heart part's block
/// (History::fiber per point), so the material no longer uses its card's uniform (AX, AY, AZ).
/// Call after ExplicitSolver::initialState(). Throws InputError if the heart part is missing
/// or its element count does not match. No-op when the heart's card is not guccione_heart and
/// the organs were built with heart_myocardium = "muscle" (OrgansMesh::heart_fibres empty).
void applyHeartFibres(const fe::Mesh& mesh, const OrgansMesh& organs, fe::State& state);

/// The myocardium card of OrganOptions::heart_myocardium = "muscle" at density ρ [kg/m³]:
/// models/tissue's muscle curves (thesis Table 3.1) with TENSION −1 instead of the table's 0, so
/// that the rate term only dissipates (organs.cpp addMaterials says why).
fe::MaterialCard heartMuscleCard(double density_kg_m3);

/// Indices of organ nodes (OrgansMesh::nodes) whose reference position in `mesh` lies outside
/// the envelope by more than tol_m.
std::vector<int> nodesOutsideEnvelope(const fe::Mesh& mesh, const OrgansMesh& organs,
                                      double tol_m = 1e-9);

/// Signed Jacobian determinants at the 8 corners of a hex (LS-DYNA node order) scaled by the
/// edge lengths (scaled Jacobian, 1 for a cube, ≤ 0 inverted); returns the minimum.
double minScaledJacobian(const double x[8][3]);

}  // namespace costa::models
