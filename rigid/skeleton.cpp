// costa/rigid/skeleton.cpp — building the GEBOD skeleton in Simbody and stepping it.
//
// Build: urdfdom parses links/joints/inertias; readUrdfExtension() (tinyxml2, same file) gives
// the costa: joint laws. The root link (lower torso) gets a Free mobilizer, URDF "floating"
// joints become Ball mobilizers, "revolute" joints Pin mobilizers turning about the URDF axis.
// One Force::Custom applies every joint torque and the external force buffer.
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <iostream>
#include <map>

#include "rigid/skeleton_simbody.h"
#include "src/core/error.h"

namespace costa {
namespace rigid {

using SimTK::Rotation;
using SimTK::SpatialVec;
using SimTK::Transform;

namespace {

SimTK::Vec3 toSimTK(const Vec3& v) { return SimTK::Vec3(v.x(), v.y(), v.z()); }
Vec3 toEigen(const SimTK::Vec3& v) { return Vec3(v[0], v[1], v[2]); }
rigid::Mat33 toEigen(const SimTK::Mat33& m) {
  rigid::Mat33 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = m(i, j);
  return r;
}
SimTK::CoordinateAxis axisOf(char c) {
  return c == 'x' ? SimTK::CoordinateAxis(SimTK::XAxis)
                  : c == 'y' ? SimTK::CoordinateAxis(SimTK::YAxis) : SimTK::CoordinateAxis(SimTK::ZAxis);
}
Pose toPose(const Transform& X) {
  Pose p;
  p.R_GB = toEigen(X.R().asMat33());
  p.p_GB = toEigen(X.p());
  return p;
}
Transform fromUrdfPose(const urdf::Pose& p) {
  double x, y, z, w;
  p.rotation.getQuaternion(x, y, z, w);
  return Transform(Rotation(SimTK::Quaternion(w, x, y, z)),
                   SimTK::Vec3(p.position.x, p.position.y, p.position.z));
}

}  // namespace

// ---- ball-joint angle kinematics ------------------------------------------------------------

BallAngles calcBallAngles(const Rotation& R_FM, const std::string& seq) {
  BallAngles b;
  b.q = R_FM.convertThreeAxesRotationToThreeAngles(SimTK::BodyRotationSequence, axisOf(seq[0]),
                                                   axisOf(seq[1]), axisOf(seq[2]));
  // Columns of W: the three rotation axes, each expressed in F after the earlier rotations.
  auto unit = [](char c) { return c == 'x' ? Vec3::UnitX() : c == 'y' ? Vec3::UnitY() : Vec3::UnitZ(); };
  const Eigen::AngleAxisd R1(b.q[0], unit(seq[0]));
  const Eigen::AngleAxisd R2(b.q[1], unit(seq[1]));
  b.W.col(0) = unit(seq[0]);
  b.W.col(1) = R1 * unit(seq[1]);
  b.W.col(2) = R1 * (R2 * unit(seq[2]));
  b.N = b.W.inverse();
  return b;
}

Rotation rotationFromBallAngles(const SimTK::Vec3& q, const std::string& seq) {
  return Rotation(SimTK::BodyRotationSequence, q[0], axisOf(seq[0]), q[1], axisOf(seq[1]), q[2],
                  axisOf(seq[2]));
}

// ---- the one custom force ---------------------------------------------------------------

class SkeletonForces : public SimTK::Force::Custom::Implementation {
public:
  explicit SkeletonForces(const Skeleton::Impl& impl) : impl_(impl) {}

  void calcForce(const SimTK::State& s, SimTK::Vector_<SpatialVec>& body_forces,
                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector& mobility_forces) const override {
    const SkeletonOptions& o = impl_.options;
    if (o.joint_torques || o.joint_damping) {
      for (std::size_t k = 0; k < impl_.joints.size(); ++k) {
        const Joint& j = impl_.joints[k];
        const SimTK::MobilizedBody& mb = impl_.body(j.child);
        if (j.type == JointType::kRevolute) {
          const double q = mb.getOneQ(s, 0), qd = mb.getOneU(s, 0);
          double f = 0;
          if (o.joint_torques) f += jointSpringTorque(j, j.axes[0], impl_.curves, q, qd);
          if (o.joint_damping) f += jointDampingTorque(j, impl_.curves, qd);
          mb.applyOneMobilityForce(s, 0, f, mobility_forces);
          continue;
        }
        // Ball: angles q and rates q̇ = N·w with N = W⁻¹; torques fq per angle; fu = ~N·fq.
        const BallAngles b = impl_.ballAngles(s, k);
        const Vec3 w_FM(mb.getOneU(s, 0), mb.getOneU(s, 1), mb.getOneU(s, 2));
        const Vec3 qd = b.N * w_FM;
        Vec3 fq = Vec3::Zero();
        for (int i = 0; i < 3; ++i) {
          if (o.joint_torques) fq[i] += jointSpringTorque(j, j.axes[i], impl_.curves, b.q[i], qd[i]);
          if (o.joint_damping) fq[i] += jointDampingTorque(j, impl_.curves, qd[i]);
        }
        const Vec3 fu = b.N.transpose() * fq;
        for (int i = 0; i < 3; ++i) mb.applyOneMobilityForce(s, i, fu[i], mobility_forces);
      }
    }
    // External buffer: torque about the body origin and force, both in Ground.
    for (std::size_t i = 0; i < impl_.external.size(); ++i) {
      const SpatialForce& f = impl_.external[i];
      body_forces[impl_.mobod[i]] += SpatialVec(toSimTK(f.torque_G), toSimTK(f.force_G));
    }
  }

  SimTK::Real calcPotentialEnergy(const SimTK::State& s) const override {
    if (!impl_.options.joint_torques) return 0;
    double e = 0;
    for (std::size_t k = 0; k < impl_.joints.size(); ++k) {
      const Joint& j = impl_.joints[k];
      const SimTK::MobilizedBody& mb = impl_.body(j.child);
      if (j.type == JointType::kRevolute) {
        e += jointSpringEnergy(j, j.axes[0], impl_.curves, mb.getOneQ(s, 0));
      } else {
        const BallAngles b = impl_.ballAngles(s, k);
        for (int i = 0; i < 3; ++i) e += jointSpringEnergy(j, j.axes[i], impl_.curves, b.q[i]);
      }
    }
    return e;
  }
  bool dependsOnlyOnPositions() const override { return false; }

private:
  const Skeleton::Impl& impl_;
};

BallAngles Skeleton::Impl::ballAngles(const SimTK::State& s, std::size_t k) const {
  const Joint& j = joints[k];
  BallAngles b = calcBallAngles(body(j.child).getMobilizerTransform(s).R(), j.sequence);
  // q ← q + 2π·round((q_ref − q)/2π) for the first and third angles (same rotation, W unchanged).
  for (int i : {0, 2}) b.q[i] += 2.0 * M_PI * std::round((ball_ref[k][i] - b.q[i]) / (2.0 * M_PI));
  return b;
}

void Skeleton::Impl::updateBallReference() {
  for (std::size_t k = 0; k < joints.size(); ++k)
    if (joints[k].type == JointType::kBall) ball_ref[k] = ballAngles(state, k).q;
}

double Skeleton::Impl::externalPower() const {
  double p = 0;
  for (std::size_t i = 0; i < external.size(); ++i) {
    const SpatialVec& V = matter.getMobilizedBody(mobod[i]).getBodyVelocity(state);
    p += toEigen(V[0]).dot(external[i].torque_G) + toEigen(V[1]).dot(external[i].force_G);
  }
  return p;
}

// ---- building ---------------------------------------------------------------------------

Skeleton Skeleton::fromUrdf(const std::string& file, const SkeletonOptions& options) {
  return fromUrdf(file, std::vector<FreeBodySpec>{}, options);
}

namespace {
// Checks one FreeBodySpec: mass > 0, finite COM, symmetric inertia whose principal moments
// I1, I2, I3 are > 0 and satisfy I_i ≤ I_j + I_k (a physical rigid body), semi-axes > 0.
void validateFreeBody(const FreeBodySpec& f, const std::vector<Segment>& segments) {
  const std::string where = "free body '" + f.name + "': ";
  if (f.name.empty()) throw InputError("free body: name must not be empty");
  for (const Segment& s : segments)
    if (s.name == f.name) throw InputError(where + "name already used by another segment");
  if (!(f.mass_kg > 0) || !std::isfinite(f.mass_kg))
    throw InputError(where + "mass_kg must be a finite number > 0 kg");
  if (!f.com_B.allFinite() || !f.inertia_com_B.allFinite() || !f.X_GB.p_GB.allFinite() ||
      !f.X_GB.R_GB.allFinite())
    throw InputError(where + "com_B, inertia_com_B and X_GB must be finite");
  if ((f.inertia_com_B - f.inertia_com_B.transpose()).norm() > 1e-12 * (1.0 + f.inertia_com_B.norm()))
    throw InputError(where + "inertia_com_B must be symmetric (kg·m²)");
  const Eigen::SelfAdjointEigenSolver<rigid::Mat33> eig(f.inertia_com_B);
  const Vec3 I = eig.eigenvalues();  // ascending
  if (!(I[0] > 0) || I[2] > I[0] + I[1] + 1e-12 * I[2])
    throw InputError(where + "inertia_com_B must have principal moments > 0 that satisfy the "
                     "triangle inequality I3 <= I1 + I2 (kg·m²)");
  if (!(f.semi_axes_m.minCoeff() > 0)) throw InputError(where + "semi_axes_m must be > 0 m");
  if ((f.X_GB.R_GB * f.X_GB.R_GB.transpose() - rigid::Mat33::Identity()).norm() > 1e-9)
    throw InputError(where + "X_GB.R_GB must be a rotation matrix");
}
}  // namespace

Skeleton Skeleton::fromUrdf(const std::string& file, const std::vector<FreeBodySpec>& free_bodies,
                            const SkeletonOptions& options) {
  // 1. The costa: extension and the URDF's own structure, with line numbers (tinyxml2).
  UrdfExtension ext = readUrdfExtension(file);
  // 2. urdfdom for links, joints, inertias (it prints its own reasons to stderr).
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(file);
  if (!model)
    throw InputError(file, 0, "urdfdom could not parse the URDF (its message is above on stderr)");

  auto impl = std::make_unique<Impl>();
  impl->file = file;
  impl->options = options;
  impl->curves = ext.curves;
  impl->root_xyz_m = ext.root_xyz_m;

  // Segments in depth-first order from the root; parents before children.
  urdf::LinkConstSharedPtr root = model->getRoot();
  if (!root) throw InputError(file, 0, "the URDF has no root link");
  std::vector<urdf::LinkConstSharedPtr> order{root};
  for (std::size_t k = 0; k < order.size(); ++k)
    for (const auto& c : order[k]->child_links) order.push_back(c);
  std::map<std::string, int> index;
  for (std::size_t k = 0; k < order.size(); ++k) index[order[k]->name] = static_cast<int>(k);

  for (const auto& link : order) {
    const int line = ext.urdf_link_lines.count(link->name) ? ext.urdf_link_lines.at(link->name) : 0;
    Segment s;
    s.name = link->name;
    if (!link->inertial || !(link->inertial->mass > 0))
      throw InputError(file, line, "<link name=\"" + s.name + "\">",
                       "needs an <inertial> with mass > 0 (kg)");
    const urdf::Inertial& in = *link->inertial;
    s.mass_kg = in.mass;
    const Transform X_BI = fromUrdfPose(in.origin);
    s.com_B = toEigen(X_BI.p());
    SimTK::Mat33 I_I(in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz);
    const SimTK::Mat33 I_B = X_BI.R() * I_I * ~X_BI.R();  // I about the COM, in B axes
    s.inertia_com_B = toEigen(I_B);
    // The ellipsoid: a collision mesh "unit_sphere" scaled by the semi-axes.
    urdf::CollisionConstSharedPtr col = link->collision;
    if (!col || !col->geometry || col->geometry->type != urdf::Geometry::MESH)
      throw InputError(file, line, "<link name=\"" + s.name + "\">",
                       "needs a <collision> with <mesh filename=\"unit_sphere\" scale=\"a b c\"/>"
                       " (the ellipsoid semi-axes, m)");
    const auto* mesh = static_cast<const urdf::Mesh*>(col->geometry.get());
    s.semi_axes_m = Vec3(mesh->scale.x, mesh->scale.y, mesh->scale.z);
    if (!(s.semi_axes_m.minCoeff() > 0))
      throw InputError(file, line, "<link name=\"" + s.name + "\">", "ellipsoid semi-axes must be > 0");
    const Transform X_BE = fromUrdfPose(col->origin);
    s.X_BE.R_GB = toEigen(X_BE.R().asMat33());
    s.X_BE.p_GB = toEigen(X_BE.p());
    impl->segments.push_back(s);
    impl->total_mass_kg += s.mass_kg;
  }

  // Joints: one per non-root segment, with its costa: law.
  for (std::size_t k = 1; k < order.size(); ++k) {
    const urdf::JointConstSharedPtr uj = order[k]->parent_joint;
    const JointExtension& je = ext.joints.at(uj->name);
    Joint j = je.joint;
    j.parent = index.at(uj->parent_link_name);
    j.child = static_cast<int>(k);
    const Transform X_PJ = fromUrdfPose(uj->parent_to_joint_origin_transform);
    j.p_PJ = toEigen(X_PJ.p());
    if (j.type == JointType::kRevolute) {
      // The stop's axis label must be the URDF axis.
      const Vec3 a(uj->axis.x, uj->axis.y, uj->axis.z);
      const Vec3 want = j.axes[0].axis == 'x' ? Vec3::UnitX() : j.axes[0].axis == 'y' ? Vec3::UnitY() : Vec3::UnitZ();
      if ((a - want).norm() > 1e-12)
        throw InputError(file, je.line, "<costa:joint name=\"" + j.name + "\">",
                         std::string("stop axis '") + j.axes[0].axis +
                             "' must be the URDF <axis> of the joint, a unit x, y or z vector");
    }
    impl->segments[k].parent = j.parent;
    impl->segments[k].joint = static_cast<int>(impl->joints.size());
    impl->joints.push_back(j);
  }

  // Free bodies (FreeBodySpec) after the URDF's segments: no parent, no joint.
  const std::size_t n_urdf = impl->segments.size();
  for (const FreeBodySpec& f : free_bodies) {
    validateFreeBody(f, impl->segments);
    Segment s;
    s.name = f.name;
    s.mass_kg = f.mass_kg;
    s.com_B = f.com_B;
    s.inertia_com_B = 0.5 * (f.inertia_com_B + f.inertia_com_B.transpose());
    s.semi_axes_m = f.semi_axes_m;
    s.X_BE = f.X_BE;
    impl->segments.push_back(s);
    impl->total_mass_kg += s.mass_kg;
  }

  // 3. Simbody: bodies and mobilizers, in the same order.
  Impl& m = *impl;
  m.mobod.resize(m.segments.size());
  for (std::size_t k = 0; k < m.segments.size(); ++k) {
    const Segment& s = m.segments[k];
    const SimTK::Vec3 com = toSimTK(s.com_B);
    SimTK::Mat33 Ic;
    for (int i = 0; i < 3; ++i)
      for (int jj = 0; jj < 3; ++jj) Ic(i, jj) = s.inertia_com_B(i, jj);
    const SimTK::Inertia I_com(SimTK::SymMat33(Ic(0, 0), Ic(1, 0), Ic(1, 1), Ic(2, 0), Ic(2, 1), Ic(2, 2)));
    // MassProperties wants the inertia about the body origin: I_Bo = I_com + m·(|c|²1 − c cᵀ).
    const SimTK::Body::Rigid body(SimTK::MassProperties(s.mass_kg, com, I_com.shiftFromMassCenter(com, s.mass_kg)));
    if (k == 0 || k >= n_urdf) {  // the URDF root and every free body: Free from Ground
      SimTK::MobilizedBody::Free root(m.matter.Ground(), Transform(), body, Transform());
      m.mobod[k] = root.getMobilizedBodyIndex();
      continue;
    }
    const Joint& j = m.joints[static_cast<std::size_t>(s.joint)];
    const urdf::JointConstSharedPtr uj = order[k]->parent_joint;
    const Transform X_PJ = fromUrdfPose(uj->parent_to_joint_origin_transform);
    SimTK::MobilizedBody& parent = m.matter.updMobilizedBody(m.mobod[static_cast<std::size_t>(j.parent)]);
    if (j.type == JointType::kBall) {
      SimTK::MobilizedBody::Ball ball(parent, X_PJ, body, Transform());
      m.mobod[k] = ball.getMobilizedBodyIndex();
    } else {
      // Pin turns about the z axes of F and M: align z with the URDF axis a (in J = B frame).
      const Rotation R_JF(SimTK::UnitVec3(uj->axis.x, uj->axis.y, uj->axis.z), SimTK::ZAxis);
      SimTK::MobilizedBody::Pin pin(parent, X_PJ * Transform(R_JF), body, Transform(R_JF));
      m.mobod[k] = pin.getMobilizedBodyIndex();
    }
  }
  if (options.gravity)
    SimTK::Force::Gravity(m.forces, m.matter, toSimTK(options.gravity_G));
  m.external.assign(m.segments.size(), SpatialForce{});
  SimTK::Force::Custom(m.forces, new SkeletonForces(m));

  m.state = m.system.realizeTopology();
  m.qdot.resize(m.state.getNQ());
  m.ball_ref.assign(m.joints.size(), SimTK::Vec3(0));
  m.q0.resize(m.state.getNQ());
  m.u0.resize(m.state.getNU());
  for (int k = 0; k < 4; ++k) {
    m.kq[k].resize(m.state.getNQ());
    m.ku[k].resize(m.state.getNU());
  }
  Skeleton sk(std::move(impl));
  sk.setRootPose(Pose{rigid::Mat33::Identity(), sk.impl().root_xyz_m});
  for (std::size_t k = 0; k < free_bodies.size(); ++k)
    sk.setFreeBodyPose(static_cast<int>(n_urdf + k), free_bodies[k].X_GB);
  return sk;
}

Skeleton::Skeleton(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Skeleton::Skeleton(Skeleton&&) noexcept = default;
Skeleton& Skeleton::operator=(Skeleton&&) noexcept = default;
Skeleton::~Skeleton() = default;

// ---- model -------------------------------------------------------------------------------

const std::vector<Segment>& Skeleton::segments() const { return impl_->segments; }
const std::vector<Joint>& Skeleton::joints() const { return impl_->joints; }
int Skeleton::segmentCount() const { return static_cast<int>(impl_->segments.size()); }
double Skeleton::totalMass() const { return impl_->total_mass_kg; }
const std::string& Skeleton::sourceFile() const { return impl_->file; }
const JointCurves& Skeleton::jointCurves() const { return impl_->curves; }

int Skeleton::segmentIndex(const std::string& name) const {
  for (std::size_t i = 0; i < impl_->segments.size(); ++i)
    if (impl_->segments[i].name == name) return static_cast<int>(i);
  std::string known;
  for (const auto& s : impl_->segments) known += (known.empty() ? "" : ", ") + s.name;
  throw InputError("unknown segment '" + name + "'; expected one of " + known);
}

int Skeleton::jointIndex(const std::string& name) const {
  for (std::size_t i = 0; i < impl_->joints.size(); ++i)
    if (impl_->joints[i].name == name) return static_cast<int>(i);
  std::string known;
  for (const auto& j : impl_->joints) known += (known.empty() ? "" : ", ") + j.name;
  throw InputError("unknown joint '" + name + "'; expected one of " + known);
}

// ---- positioning -------------------------------------------------------------------------

namespace {
const Joint& jointAt(const Skeleton::Impl& m, int joint) {
  if (joint < 0 || joint >= static_cast<int>(m.joints.size()))
    throw InputError("joint index " + std::to_string(joint) + " out of range");
  return m.joints[static_cast<std::size_t>(joint)];
}
void checkSize(const Joint& j, std::size_t n) {
  const std::size_t want = j.type == JointType::kBall ? 3 : 1;
  if (n != want)
    throw InputError("joint '" + j.name + "' takes " + std::to_string(want) + " values, got " +
                     std::to_string(n));
}
}  // namespace

void Skeleton::setRootPose(const Pose& X) {
  Impl& m = *impl_;
  SimTK::Mat33 R;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R(i, j) = X.R_GB(i, j);
  m.body(0).setQToFitTransform(m.state, Transform(Rotation(R), toSimTK(X.p_GB)));
  m.realizeVelocity();
}

bool Skeleton::isFreeBody(int segment) const {
  // The URDF root (index 0) is the only URDF segment without a parent; free bodies follow.
  return segment > 0 && segment < segmentCount() &&
         impl_->segments[static_cast<std::size_t>(segment)].parent < 0;
}

void Skeleton::setFreeBodyPose(int segment, const Pose& X) {
  Impl& m = *impl_;
  if (!isFreeBody(segment))
    throw InputError("setFreeBodyPose: segment " + std::to_string(segment) + " is not a free body");
  SimTK::Mat33 R;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R(i, j) = X.R_GB(i, j);
  m.body(segment).setQToFitTransform(m.state, Transform(Rotation(R), toSimTK(X.p_GB)));
  m.realizeVelocity();
}

void Skeleton::setFreeBodyVelocity(int segment, const Velocity& V) {
  Impl& m = *impl_;
  if (!isFreeBody(segment))
    throw InputError("setFreeBodyVelocity: segment " + std::to_string(segment) + " is not a free body");
  // Free mobilizer from Ground: u = (w_GB, v_GB of the body origin), both in Ground.
  m.body(segment).setUToFitVelocity(m.state, SpatialVec(toSimTK(V.w_GB), toSimTK(V.v_GB)));
  m.realizeVelocity();
}

void Skeleton::setJointAngles(int joint, const std::vector<double>& q) {
  Impl& m = *impl_;
  const Joint& j = jointAt(m, joint);
  checkSize(j, q.size());
  const SimTK::MobilizedBody& mb = m.body(j.child);
  if (j.type == JointType::kRevolute)
    mb.setOneQ(m.state, 0, q[0]);
  else {
    mb.setQToFitRotation(m.state, rotationFromBallAngles(SimTK::Vec3(q[0], q[1], q[2]), j.sequence));
    m.ball_ref[static_cast<std::size_t>(joint)] = SimTK::Vec3(q[0], q[1], q[2]);  // the branch asked for
  }
  m.realizeVelocity();
}

std::vector<double> Skeleton::jointAngles(int joint) const {
  double q[3];
  const int n = jointAngles(joint, q);
  return std::vector<double>(q, q + n);
}

int Skeleton::jointAngles(int joint, double q[3]) const {
  const Impl& m = *impl_;
  const Joint& j = jointAt(m, joint);
  const SimTK::MobilizedBody& mb = m.body(j.child);
  if (j.type == JointType::kRevolute) {
    q[0] = mb.getOneQ(m.state, 0);
    return 1;
  }
  const BallAngles b = m.ballAngles(m.state, static_cast<std::size_t>(joint));
  for (int i = 0; i < 3; ++i) q[i] = b.q[i];
  return 3;
}

void Skeleton::setJointRates(int joint, const std::vector<double>& qd) {
  Impl& m = *impl_;
  const Joint& j = jointAt(m, joint);
  checkSize(j, qd.size());
  const SimTK::MobilizedBody& mb = m.body(j.child);
  if (j.type == JointType::kRevolute) {
    mb.setOneU(m.state, 0, qd[0]);
  } else {
    // w_FM = W·q̇
    const BallAngles b = m.ballAngles(m.state, static_cast<std::size_t>(joint));
    mb.setUToFitAngularVelocity(m.state, toSimTK(b.W * Vec3(qd[0], qd[1], qd[2])));
  }
  m.realizeVelocity();
}

std::vector<double> Skeleton::jointRates(int joint) const {
  double qd[3];
  const int n = jointRates(joint, qd);
  return std::vector<double>(qd, qd + n);
}

int Skeleton::jointRates(int joint, double qd_out[3]) const {
  const Impl& m = *impl_;
  const Joint& j = jointAt(m, joint);
  const SimTK::MobilizedBody& mb = m.body(j.child);
  if (j.type == JointType::kRevolute) {
    qd_out[0] = mb.getOneU(m.state, 0);
    return 1;
  }
  const BallAngles b = m.ballAngles(m.state, static_cast<std::size_t>(joint));
  const Vec3 qd = b.N * Vec3(mb.getOneU(m.state, 0), mb.getOneU(m.state, 1), mb.getOneU(m.state, 2));
  for (int i = 0; i < 3; ++i) qd_out[i] = qd[i];
  return 3;
}

void Skeleton::setUniformVelocity(const Vec3& v_G) {
  Impl& m = *impl_;
  m.state.updU() = 0;
  m.body(0).setUToFitLinearVelocity(m.state, toSimTK(v_G));
  for (int k = 1; k < segmentCount(); ++k)
    if (isFreeBody(k)) m.body(k).setUToFitLinearVelocity(m.state, toSimTK(v_G));
  m.realizeVelocity();
}

void Skeleton::setAtRest() {
  impl_->state.updU() = 0;
  impl_->realizeVelocity();
}

void Skeleton::addMassProperties(int segment, double m_add, const Vec3& c_add, const Mat33& I_add) {
  Impl& m = *impl_;
  if (segment < 0 || segment >= segmentCount())
    throw InputError("addMassProperties: segment index " + std::to_string(segment) + " out of range");
  if (!(m_add >= 0) || !std::isfinite(m_add))
    throw InputError("addMassProperties: mass must be >= 0 kg, got " + std::to_string(m_add));
  if (m_add == 0) return;
  Segment& s = m.segments[static_cast<std::size_t>(segment)];
  // Combined mass, COM and central inertia (parallel-axis theorem).
  const double M = s.mass_kg + m_add;
  const Vec3 c = (s.mass_kg * s.com_B + m_add * c_add) / M;
  const auto shift = [](double mass, const Vec3& d) {
    return rigid::Mat33(mass * (d.squaredNorm() * rigid::Mat33::Identity() - d * d.transpose()));
  };
  const rigid::Mat33 I = s.inertia_com_B + shift(s.mass_kg, s.com_B - c) + I_add + shift(m_add, c_add - c);
  s.mass_kg = M;
  s.com_B = c;
  s.inertia_com_B = I;
  m.total_mass_kg += m_add;
  // Simbody's default mass properties are Topology-stage: rebuild, keeping q, u and t.
  const SimTK::Vector q = m.state.getQ(), u = m.state.getU();
  const double t = m.state.getTime();
  const SimTK::Inertia I_com(SimTK::SymMat33(I(0, 0), I(1, 0), I(1, 1), I(2, 0), I(2, 1), I(2, 2)));
  m.matter.updMobilizedBody(m.mobod[static_cast<std::size_t>(segment)])
      .setDefaultMassProperties(SimTK::MassProperties(M, toSimTK(c), I_com.shiftFromMassCenter(toSimTK(c), M)));
  m.state = m.system.realizeTopology();
  m.state.updQ() = q;
  m.state.updU() = u;
  m.state.setTime(t);
  m.qdot.resize(m.state.getNQ());
  m.q0.resize(m.state.getNQ());
  m.u0.resize(m.state.getNU());
  for (int k = 0; k < 4; ++k) {
    m.kq[k].resize(m.state.getNQ());
    m.ku[k].resize(m.state.getNU());
  }
  m.realizeVelocity();
}

int Skeleton::addFreeBody(const FreeBodySpec& f) {
  Impl& m = *impl_;
  validateFreeBody(f, m.segments);
  Segment s;
  s.name = f.name;
  s.mass_kg = f.mass_kg;
  s.com_B = f.com_B;
  s.inertia_com_B = 0.5 * (f.inertia_com_B + f.inertia_com_B.transpose());
  s.semi_axes_m = f.semi_axes_m;
  s.X_BE = f.X_BE;
  // Keep the state: the new mobilizer's q and u come after every existing one (Simbody orders
  // them by mobilized-body index), so the old vectors are prefixes of the new ones.
  const SimTK::Vector q = m.state.getQ(), u = m.state.getU();
  const double t = m.state.getTime();
  const SimTK::Mat33 Ic(s.inertia_com_B(0, 0), s.inertia_com_B(0, 1), s.inertia_com_B(0, 2),
                        s.inertia_com_B(1, 0), s.inertia_com_B(1, 1), s.inertia_com_B(1, 2),
                        s.inertia_com_B(2, 0), s.inertia_com_B(2, 1), s.inertia_com_B(2, 2));
  const SimTK::Inertia I_com(SimTK::SymMat33(Ic(0, 0), Ic(1, 0), Ic(1, 1), Ic(2, 0), Ic(2, 1), Ic(2, 2)));
  const SimTK::Vec3 com = toSimTK(s.com_B);
  const SimTK::Body::Rigid body(SimTK::MassProperties(s.mass_kg, com, I_com.shiftFromMassCenter(com, s.mass_kg)));
  SimTK::MobilizedBody::Free free(m.matter.Ground(), Transform(), body, Transform());
  m.mobod.push_back(free.getMobilizedBodyIndex());
  m.segments.push_back(s);
  m.total_mass_kg += s.mass_kg;
  m.external.push_back(SpatialForce{});
  m.state = m.system.realizeTopology();
  for (int i = 0; i < q.size(); ++i) m.state.updQ()[i] = q[i];
  for (int i = 0; i < u.size(); ++i) m.state.updU()[i] = u[i];
  m.state.setTime(t);
  m.qdot.resize(m.state.getNQ());
  m.q0.resize(m.state.getNQ());
  m.u0.resize(m.state.getNU());
  for (int k = 0; k < 4; ++k) {
    m.kq[k].resize(m.state.getNQ());
    m.ku[k].resize(m.state.getNU());
  }
  const int index = segmentCount() - 1;
  setFreeBodyPose(index, f.X_GB);  // realizes to Velocity
  return index;
}

// ---- stepping ----------------------------------------------------------------------------

void Skeleton::Impl::stepSymplecticEuler(double dt) {
  // Symplectic (semi-implicit) Euler, one realization per step (DEPENDENCIES.md):
  //   udot = M⁻¹(f(q,u,t) − C(q,u));  u ← u + dt·udot;  q ← q + dt·N(q)·u.
  SimTK::State& s = state;
  system.realize(s, SimTK::Stage::Acceleration);
  const SimTK::Vector& udot = s.getUDot();
  SimTK::Vector& u = s.updU();
  for (int i = 0; i < u.size(); ++i) u[i] += dt * udot[i];
  matter.multiplyByN(s, false, u, qdot);
  SimTK::Vector& q = s.updQ();
  for (int i = 0; i < q.size(); ++i) q[i] += dt * qdot[i];
}

void Skeleton::Impl::stepRungeKutta4(double dt) {
  // Classical RK4 on y = (q, u), y' = (N(q)·u, udot(q, u)):
  //   k1 = f(y), k2 = f(y + dt/2·k1), k3 = f(y + dt/2·k2), k4 = f(y + dt·k3),
  //   y ← y + dt/6·(k1 + 2k2 + 2k3 + k4).
  SimTK::State& s = state;
  const double t = s.getTime();
  q0 = s.getQ();  // sizes fixed at build: assignment reuses the storage
  u0 = s.getU();
  const double c[4] = {0.0, 0.5, 0.5, 1.0};
  for (int k = 0; k < 4; ++k) {
    if (k > 0) {
      SimTK::Vector& q = s.updQ();
      SimTK::Vector& u = s.updU();
      for (int i = 0; i < q.size(); ++i) q[i] = q0[i] + c[k] * dt * kq[k - 1][i];
      for (int i = 0; i < u.size(); ++i) u[i] = u0[i] + c[k] * dt * ku[k - 1][i];
      s.setTime(t + c[k] * dt);
    }
    system.realize(s, SimTK::Stage::Acceleration);
    kq[k] = s.getQDot();
    ku[k] = s.getUDot();
  }
  SimTK::Vector& q = s.updQ();
  SimTK::Vector& u = s.updU();
  for (int i = 0; i < q.size(); ++i)
    q[i] = q0[i] + dt / 6.0 * (kq[0][i] + 2.0 * kq[1][i] + 2.0 * kq[2][i] + kq[3][i]);
  for (int i = 0; i < u.size(); ++i)
    u[i] = u0[i] + dt / 6.0 * (ku[0][i] + 2.0 * ku[1][i] + 2.0 * ku[2][i] + ku[3][i]);
}

void Skeleton::step(double dt) {
  Impl& m = *impl_;
  if (!(dt > 0) || !std::isfinite(dt)) throw InputError("Skeleton::step: dt must be > 0 s");
  SimTK::State& s = m.state;
  const double p0 = m.externalPower();
  if (dt != m.last_dt) {  // a new step size restarts the t0 + n·dt count
    m.t0 = s.getTime();
    m.steps_since_t0 = 0;
    m.last_dt = dt;
  }
  if (m.options.integrator == Integrator::kRungeKutta4)
    m.stepRungeKutta4(dt);
  else
    m.stepSymplecticEuler(dt);
  m.matter.normalizeQuaternions(s);
  ++m.steps;
  ++m.steps_since_t0;
  s.setTime(m.t0 + static_cast<double>(m.steps_since_t0) * dt);
  m.system.realize(s, SimTK::Stage::Velocity);
  m.updateBallReference();
  // External work, trapezoidal in the power: W += ½(P(t) + P(t+dt))·dt  [J].
  m.external_work_J += 0.5 * (p0 + m.externalPower()) * dt;
}

double Skeleton::time() const { return impl_->state.getTime(); }
long Skeleton::stepCount() const { return impl_->steps; }

// ---- kinematics --------------------------------------------------------------------------

Pose Skeleton::pose(int segment) const { return toPose(impl_->body(segment).getBodyTransform(impl_->state)); }

Velocity Skeleton::velocity(int segment) const {
  const SpatialVec& V = impl_->body(segment).getBodyVelocity(impl_->state);
  Velocity v;
  v.w_GB = toEigen(V[0]);
  v.v_GB = toEigen(V[1]);
  return v;
}

Pose Skeleton::ellipsoidPose(int segment) const {
  const Pose B = pose(segment);
  const Pose& E = impl_->segments.at(static_cast<std::size_t>(segment)).X_BE;
  Pose out;
  out.R_GB = B.R_GB * E.R_GB;
  out.p_GB = B.p_GB + B.R_GB * E.p_GB;
  return out;
}

Vec3 Skeleton::comLocation(int segment) const {
  return toEigen(impl_->body(segment).findStationLocationInGround(
      impl_->state, toSimTK(impl_->segments.at(static_cast<std::size_t>(segment)).com_B)));
}

Vec3 Skeleton::comVelocity(int segment) const {
  return toEigen(impl_->body(segment).findStationVelocityInGround(
      impl_->state, toSimTK(impl_->segments.at(static_cast<std::size_t>(segment)).com_B)));
}

Vec3 Skeleton::systemComLocation() const {
  return toEigen(impl_->matter.calcSystemMassCenterLocationInGround(impl_->state));
}
Vec3 Skeleton::systemComVelocity() const {
  return toEigen(impl_->matter.calcSystemMassCenterVelocityInGround(impl_->state));
}
Vec3 Skeleton::linearMomentum() const {
  return toEigen(impl_->matter.calcSystemCentralMomentum(impl_->state)[1]);
}
Vec3 Skeleton::angularMomentumAboutCom() const {
  return toEigen(impl_->matter.calcSystemCentralMomentum(impl_->state)[0]);
}

Energy Skeleton::energy() const {
  const Impl& m = *impl_;
  Energy e;
  e.kinetic = m.matter.calcKineticEnergy(m.state);
  if (m.options.gravity)
    for (int i = 0; i < segmentCount(); ++i)
      e.gravity -= m.segments[static_cast<std::size_t>(i)].mass_kg * m.options.gravity_G.dot(comLocation(i));
  if (m.options.joint_torques)
    for (std::size_t k = 0; k < m.joints.size(); ++k) {
      const Joint& j = m.joints[k];
      double q[3];
      const int n = jointAngles(static_cast<int>(k), q);
      for (int i = 0; i < n; ++i)
        e.joint_spring += jointSpringEnergy(j, j.axes[static_cast<std::size_t>(i)], m.curves, q[i]);
    }
  return e;
}

double Skeleton::kineticEnergy() const { return impl_->matter.calcKineticEnergy(impl_->state); }

// ---- external forces ---------------------------------------------------------------------

std::vector<SpatialForce>& Skeleton::externalForces() { return impl_->external; }
const std::vector<SpatialForce>& Skeleton::externalForces() const { return impl_->external; }
void Skeleton::clearExternalForces() {
  for (SpatialForce& f : impl_->external) f = SpatialForce{};
}
void Skeleton::addForceAtPoint(int segment, const Vec3& p_G, const Vec3& F_G) {
  // Moving F from p to the body origin o adds the moment (p − o) × F.
  SpatialForce& f = impl_->external.at(static_cast<std::size_t>(segment));
  f.force_G += F_G;
  f.torque_G += (p_G - pose(segment).p_GB).cross(F_G);
}
double Skeleton::externalWork() const { return impl_->external_work_J; }

// ---- joint laws --------------------------------------------------------------------------

std::vector<double> Skeleton::jointTorques(int joint) const {
  const Impl& m = *impl_;
  const Joint& j = jointAt(m, joint);
  const std::vector<double> q = jointAngles(joint), qd = jointRates(joint);
  std::vector<double> f(q.size(), 0.0);
  for (std::size_t i = 0; i < q.size(); ++i) {
    if (m.options.joint_torques) f[i] += jointSpringTorque(j, j.axes[i], m.curves, q[i], qd[i]);
    if (m.options.joint_damping) f[i] += jointDampingTorque(j, m.curves, qd[i]);
  }
  return f;
}

}  // namespace rigid
}  // namespace costa
