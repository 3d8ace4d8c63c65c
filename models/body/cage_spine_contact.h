// costa/models/body/cage_spine_contact.h — a load path behind the sternum: the inner surface of
// the deformable cage (sternum, costal cartilage, ribs, the thoracic wall's inner layer) in
// node-to-primitive contact with the thoracic vertebral bodies T1..T12 (BodyOptions::
// cage_spine_contact, OFF by default; models/thorax/README.md "Why the frontal thorax is soft").
//
// WHY. After the ribs break in a frontal impact (kroell 6.67) the sternum travels on through the
// organs (whose contacts are off by default) and passes the spine: nothing in the model stops it.
// The vertebral bodies (and the discs between them) are the bony column behind the sternum.
//
// GEOMETRY, one primitive per vertebra (couplings/primitives.h rounded cylinder, rigid, fixed in
// the vertebra's link, so the vertebra body takes the reaction):
//   axis    from the centre of the disc below to the centre of the disc above (models/skeleton
//           Anatomy::disc_centre_G: the vertebra's body and half of each adjacent disc, so the
//           twelve cylinders abut and cover T1 top (C7/T1 disc centre) to T12 bottom (T12/L1));
//           with the 40° kyphosis they overlap anteriorly (the concave side), which is the side
//           the cage meets;
//   radius  R = d/2 + t_s/2: d the vertebral body's antero-posterior depth (Anatomy::
//           vertebra_depth_m, rounded Panjabi et al. 1991 trends, 16 mm at T1 → 32 mm at T12),
//           t_s the sternal-body thickness (Anatomy::sternum_thickness_m, ASSUMED 11 mm there):
//           the slave nodes lie on the bone CENTRELINES (the wall's inner layer is built on the
//           rib, cartilage and sternum beam nodes, models/thorax), so the bone's posterior
//           surface meets the vertebra when the centreline is half a bone thickness in front of
//           it. The cross-section is circular: ASSUMED (couplings has no elliptic cylinder); it
//           keeps the vertebral body's depth, i.e. its anterior surface, exact and under-states
//           its half width by (w − d)/2 (2 mm at T6, 4 mm at T12), where only the lateral
//           cage meets it;
//   edges   kCageSpineEdgeRadius_m (1 mm, ASSUMED: a small rounding so the abutting ends
//           have no sharp rim; the end caps lie inside the neighbours).
// The vertebral body dimensions and disc centres are the skeleton's own (the vertebra links'
// inertia and the rib heads use them): nothing is fitted here.
//
// CONTACT LAW: couplings RigidContactSpec (coupled_simulation.h): the soft-constraint penalty
// k = SOFSCL·mᵢ/dt₀² of every FE-vs-rigid contact of the project (LS-DYNA SOFT = 1; the
// node–spring frequency √SOFSCL/dt₀ stays below the central-difference limit 2/dt for
// SOFSCL < 4, whatever the node's stiffness; a node at the junction of two cylinders sees
// 2k, still √(2·SOFSCL) = 0.45 < 2), SOFSCL = 0.1 (LS-DYNA default, as the impactor and sled
// contacts), ζ = kCageSpineDampingRatio (0.1, ASSUMED as the impactor–skin contacts),
// frictionless (no value for a cage sliding on the anterior longitudinal ligament; ASSUMED).
// F_n = max(0, kδ + c δ̇) n on the node, −F_n on the vertebra at the node.
//
// SLAVES: Thorax sternum ∪ costal cartilage ∪ wall inner nodes (the ribs' beam nodes are among
// them), minus the posterior bridge (tied to the vertebrae). buildHybridBody then leaves out of
// every body rigid contact the nodes tied to a skeleton link and the nodes that start inside
// the primitive after positioning (listed in HybridBody::warnings): the rib necks next to the
// vertebral bodies, the costovertebral region.
#pragma once

#include <string>
#include <vector>

#include "couplings/primitives.h"
#include "models/skeleton/anatomy.h"
#include "rigid/skeleton.h"

namespace costa::models {

class BodyAssembly;

constexpr double kCageSpineEdgeRadius_m = 1e-3;  ///< ASSUMED, see above [m]
constexpr double kCageSpineSoftScale = 0.1;      ///< SOFSCL [-], LS-DYNA default
constexpr double kCageSpineDampingRatio = 0.1;   ///< ζ [-], ASSUMED (as the impactor–skin contacts)

/// One vertebral body's primitive in Ground at the anatomy's nominal standing posture.
struct VertebralBodyPrimitive {
  std::string vertebra;       ///< "T1".."T12" (= its skeleton link, models/skeleton vertebraLinkName)
  rigid::Pose X_GO;           ///< primitive frame: z_O the body's axis (inferior → superior), x_O anterior
  couplings::Primitive shape; ///< rounded cylinder (radius, half length, edge radius) [m]
};

/// The twelve thoracic primitives (geometry above), T1 first; `inflation_m` is added to every
/// radius (the half bone thickness of the slave centrelines, ≥ 0).
std::vector<VertebralBodyPrimitive> thoracicVertebralBodyPrimitives(const Anatomy& anatomy, double inflation_m);

/// Declares the contacts on the assembly: one RigidContactSpec "cage_spine_<T>" per thoracic
/// vertebra, carried by the vertebra's link (the primitive expressed in the link frame at the
/// reference skeleton's nominal pose), slaves `nodes`.
void addCageSpineContact(BodyAssembly& a, const Anatomy& anatomy, const std::vector<int>& nodes);

}  // namespace costa::models
