// costa/models/body/cage_spine_contact.cpp — see cage_spine_contact.h.
#include "models/body/cage_spine_contact.h"

#include "models/body/hybrid_body.h"
#include "src/core/error.h"

namespace costa::models {

std::vector<VertebralBodyPrimitive> thoracicVertebralBodyPrimitives(const Anatomy& a, double inflation_m) {
  if (!(inflation_m >= 0)) throw InputError("cage_spine_contact: inflation must be >= 0 m");
  std::vector<VertebralBodyPrimitive> out;
  for (int t = 1; t <= 12; ++t) {
    const std::string name = "T" + std::to_string(t);
    const int i = a.vertebraIndex(name);
    // Anatomy::disc_centre_G[i] lies between vertebra i and i + 1 (superior → inferior order):
    // the disc above vertebra i is i − 1, the one below is i (C7/T1 above T1, T12/L1 below T12).
    if (i < 1 || i >= static_cast<int>(a.disc_centre_G.size()))
      throw InputError("cage_spine_contact: no disc centres around vertebra " + name);
    const Vec3 above = a.disc_centre_G[static_cast<std::size_t>(i - 1)];
    const Vec3 below = a.disc_centre_G[static_cast<std::size_t>(i)];
    const Vec3 span = above - below;
    const double L = span.norm();
    if (!(L > 0)) throw InputError("cage_spine_contact: vertebra " + name + " has coincident disc centres");
    const Vec3 z = span / L;
    // x_O: the anterior direction normal to the axis in the sagittal plane (+x Ground projected),
    // y_O = z_O × x_O (left for an upright axis).
    Vec3 x = Vec3::UnitX() - Vec3::UnitX().dot(z) * z;
    x.normalize();
    const Vec3 y = z.cross(x);
    VertebralBodyPrimitive p;
    p.vertebra = name;
    p.X_GO.R_GB.col(0) = x;
    p.X_GO.R_GB.col(1) = y;
    p.X_GO.R_GB.col(2) = z;
    p.X_GO.p_GB = 0.5 * (above + below);
    const double R = 0.5 * a.vertebra_depth_m[static_cast<std::size_t>(i)] + inflation_m;
    p.shape = couplings::Primitive::cylinder(R, 0.5 * L, kCageSpineEdgeRadius_m);
    p.shape.validate(("cage_spine_contact " + name).c_str());
    out.push_back(p);
  }
  return out;
}

void addCageSpineContact(BodyAssembly& a, const Anatomy& anatomy, const std::vector<int>& nodes) {
  const rigid::Skeleton& ref = a.skeleton();
  for (const VertebralBodyPrimitive& p : thoracicVertebralBodyPrimitives(anatomy, 0.5 * anatomy.sternum_thickness_m)) {
    // The primitive in the vertebra link's frame B at the reference (nominal) pose:
    //   R_BO = R_GBᵀ R_GO,  p_BO = R_GBᵀ (p_GO − p_GB).
    const rigid::Pose X_GB = ref.pose(ref.segmentIndex(p.vertebra));
    couplings::RigidContactSpec spec;
    spec.name = "cage_spine_" + p.vertebra;
    spec.X_BO.R_GB = X_GB.R_GB.transpose() * p.X_GO.R_GB;
    spec.X_BO.p_GB = X_GB.R_GB.transpose() * (p.X_GO.p_GB - X_GB.p_GB);
    spec.primitive = p.shape;
    spec.nodes = nodes;
    spec.soft_scale = kCageSpineSoftScale;
    spec.damping_ratio = kCageSpineDampingRatio;
    a.rigidContact(spec, p.vertebra);
  }
}

}  // namespace costa::models
