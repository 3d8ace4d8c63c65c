// costa/rigid/skeleton.h — the GEBOD rigid skeleton on Simbody: public API.
//
// A Skeleton is built once from a URDF file (models/gebod/gebod_m50.urdf) plus its `costa:`
// extension (ball joints, per-axis stops, torque–rotation and damping curves; README
// "Skeleton URDF extension"). It owns the Simbody MultibodySystem and its State and advances
// them with a fixed-step symplectic Euler integrator suited to co-stepping with the explicit
// FE solver (one realization per step; shared/DEPENDENCIES.md).
//
// This header does NOT include Simbody (pimpl), so translation units that only use the
// skeleton (contact, cases, FE couplings) keep NDEBUG and full optimisation. Simbody types are
// reachable through rigid/skeleton_simbody.h, which #errors under NDEBUG (see that file).
//
// Frames and units (SI): Ground G has x anterior, y left, z up (superior), origin on the floor
// below the body in the nominal standing posture. Each body frame B sits at its proximal joint
// centre (the root, lower torso, at the hip-joint height on the mid-sagittal line) with axes
// parallel to G in the nominal posture. Names carry frames: p_GB = position of B's origin in G,
// R_GB = orientation of B in G, w_GB / v_GB = angular velocity of B / velocity of B's origin,
// both expressed in G.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "src/core/load_curve.h"

namespace costa {
namespace rigid {

using Vec3 = Eigen::Vector3d;
using Mat33 = Eigen::Matrix3d;

/// Pose of a frame in Ground: x_G = R_GB·x_B + p_GB (m).
struct Pose {
  Mat33 R_GB = Mat33::Identity();
  Vec3 p_GB = Vec3::Zero();
};

/// Velocity of a body: angular velocity w_GB (rad/s) and velocity of the body origin v_GB (m/s),
/// both expressed in Ground.
struct Velocity {
  Vec3 w_GB = Vec3::Zero();
  Vec3 v_GB = Vec3::Zero();
};

/// A spatial force on a body in Ground: torque about the BODY ORIGIN (N·m) and force (N).
struct SpatialForce {
  Vec3 torque_G = Vec3::Zero();
  Vec3 force_G = Vec3::Zero();
};

/// One rigid segment (URDF link): mass properties and its contact/visual ellipsoid.
struct Segment {
  std::string name;       ///< URDF link name, e.g. "upper_torso", "left_upper_arm"
  double mass_kg = 0;
  Vec3 com_B = Vec3::Zero();        ///< centre of mass in B (m)
  Mat33 inertia_com_B = Mat33::Zero();  ///< inertia about the COM, in B axes (kg·m²)
  Vec3 semi_axes_m = Vec3::Zero();  ///< ellipsoid semi-axes along the ellipsoid frame E axes (m)
  Pose X_BE;                        ///< ellipsoid frame E in B (R_GB/p_GB fields hold R_BE/p_BE)
  int parent = -1;                  ///< index of the parent segment (-1 for the root)
  int joint = -1;                   ///< index of the joint to the parent (-1 for the root)
};

/// An extra rigid body with no joint: a Free mobilizer (6 dof) from Ground, added after the
/// URDF's segments (e.g. a pendulum impactor, cases/pendulum). Its segment has parent = joint
/// = −1; pose(), velocity(), externalForces(), addMassProperties() and energy() treat it like
/// any segment. Gravity acts on it as on every body (SkeletonOptions::gravity).
struct FreeBodySpec {
  std::string name;                     ///< unique among all segments, e.g. "impactor"
  double mass_kg = 0;                   ///< > 0
  Vec3 com_B = Vec3::Zero();            ///< centre of mass in B (m)
  Mat33 inertia_com_B = Mat33::Zero();  ///< about the COM, B axes (kg·m²); symmetric, principal
                                        ///< moments > 0 and satisfying the triangle inequality
  Vec3 semi_axes_m = Vec3::Constant(0.01);  ///< its ellipsoid (visual/contact), semi-axes > 0 (m)
  Pose X_BE;                            ///< ellipsoid frame E in B (R_GB/p_GB hold R_BE/p_BE)
  Pose X_GB;                            ///< initial pose of B in Ground
};

enum class JointType { kBall, kRevolute };

/// Per-axis joint law: stops, neutral angle, torque scale, damping (thesis Tables 2.14, 2.15).
struct JointAxis {
  char axis = 'x';             ///< rotation axis label in the joint frame ('x','y','z')
  double min_rad = 0, max_rad = 0;  ///< stop angles, measured from the nominal posture
  double neutral_rad = 0;      ///< angle of zero spring torque
};

/// One joint (URDF joint + costa:joint extension).
struct Joint {
  std::string name;             ///< e.g. "pelvis", "left_shoulder", "right_knee"
  JointType type = JointType::kBall;
  int parent = -1, child = -1;  ///< segment indices
  Vec3 p_PJ = Vec3::Zero();     ///< joint centre in the parent body frame (m)
  /// Ball: the three angles of child relative to parent, body-fixed, about `sequence` axes in
  /// that order (default "xyz"); the first and third are continuous past ±180° (unwrapped
  /// against the last step), the middle one must stay within ±90°. Revolute: one axis.
  std::string sequence = "xyz";
  std::vector<JointAxis> axes;  ///< one per angle, in sequence order
  double torque_scale_Nm = 0;   ///< Table 2.14 "torque curve scale factor"
  double damping_Nms_per_rad = 0;  ///< Table 2.14 "friction curve scale factor"
  double unloading = 1;         ///< torque factor while moving back toward neutral (1 = elastic)
};

/// The two standard curves of the skeleton file (README "Skeleton URDF extension").
struct JointCurves {
  /// g(ξ): dimensionless torque vs normalised rotation ξ (ξ = ±1 at the stops), ξ ≥ 0.
  LoadCurve torque;
  /// h(ω): dimensionless damping vs angular rate ω (rad/s), odd.
  LoadCurve damping;
};

/// Fixed-step integrators of Skeleton::step().
enum class Integrator {
  /// Symplectic (semi-implicit) Euler, one realization per step: the co-stepping default
  /// (GEBOD, 15 bodies: 42 µs CPU per step measured on a loaded 2-core machine; ~31 µs idle per
  /// DEPENDENCIES.md). First order: energy and momentum errors scale with dt.
  kSymplecticEuler,
  /// Classical Runge–Kutta 4, four realizations per step: for reference runs and tests.
  kRungeKutta4,
};

struct SkeletonOptions {
  Integrator integrator = Integrator::kSymplecticEuler;
  bool gravity = true;
  Vec3 gravity_G{0.0, 0.0, -9.80665};  ///< m/s²
  bool joint_torques = true;  ///< stop/curve torques of the costa:joint laws
  bool joint_damping = true;  ///< damping torques of the costa:joint laws
};

/// Energies of the skeleton (J).
struct Energy {
  double kinetic = 0;
  double gravity = 0;       ///< m·|g|·height, zero at z = 0 (gravity on) or 0 (gravity off)
  double joint_spring = 0;  ///< elastic energy stored in the joint curves (∫ torque dθ)
  double total() const { return kinetic + gravity + joint_spring; }
};

class Skeleton {
public:
  /// Parses `urdf_path` with urdfdom, re-reads the costa: extension with tinyxml2, validates
  /// both and builds the Simbody system. Throws costa::InputError naming file:line and what was
  /// expected on any malformed input. The state is the nominal posture, at rest, time 0.
  static Skeleton fromUrdf(const std::string& urdf_path, const SkeletonOptions& options = {});
  /// Same, plus `free_bodies` (FreeBodySpec), segment indices segmentCount(URDF) + k in order.
  /// Throws InputError naming the free body and what was expected on a bad spec.
  static Skeleton fromUrdf(const std::string& urdf_path, const std::vector<FreeBodySpec>& free_bodies,
                           const SkeletonOptions& options = {});

  Skeleton(Skeleton&&) noexcept;
  Skeleton& operator=(Skeleton&&) noexcept;
  ~Skeleton();

  // ---- model (immutable after construction) -----------------------------------------------
  const std::vector<Segment>& segments() const;
  const std::vector<Joint>& joints() const;
  int segmentCount() const;
  /// Index of a segment / joint by name; throws InputError("unknown segment ...") otherwise.
  int segmentIndex(const std::string& name) const;
  int jointIndex(const std::string& name) const;
  double totalMass() const;  ///< kg
  const std::string& sourceFile() const;

  // ---- positioning (between steps) ---------------------------------------------------------
  /// Sets the root (lower torso) pose in Ground, keeping joint angles.
  void setRootPose(const Pose& X_G_root);
  /// True for a FreeBodySpec segment (not the URDF root).
  bool isFreeBody(int segment) const;
  /// Pose / velocity (of the body origin, Ground) of a free body; InputError for other segments.
  void setFreeBodyPose(int segment, const Pose& X_GB);
  void setFreeBodyVelocity(int segment, const Velocity& V_GB);
  /// Joint angles (rad) in the joint's sequence order (size 3 for ball, 1 for revolute).
  void setJointAngles(int joint, const std::vector<double>& angles_rad);
  std::vector<double> jointAngles(int joint) const;
  /// The same into q_rad[0..n), n = the returned count (1 or 3); no allocation (per-step loops).
  int jointAngles(int joint, double q_rad[3]) const;
  /// Joint angle rates (rad/s) in sequence order; sets the joint's generalized speeds.
  void setJointRates(int joint, const std::vector<double>& rates_rad_per_s);
  std::vector<double> jointRates(int joint) const;
  /// The same into qd[0..n), n = the returned count (1 or 3) [rad/s]; no allocation.
  int jointRates(int joint, double qd_rad_per_s[3]) const;
  /// Applies a named posture from a postures file (models/gebod/postures.xml); unknown names,
  /// joints or malformed entries throw InputError with file:line. Resets all joint angles to
  /// neutral first, then applies the posture's rotations.
  void applyPosture(const std::string& postures_file, const std::string& posture_name);
  /// Every body moves with the same velocity v_G (m/s): root speed = v, joint rates = 0, and
  /// every free body translating at v without spin.
  void setUniformVelocity(const Vec3& v_G);
  /// Brings every body to rest.
  void setAtRest();
  /// Adds a rigid mass distribution to `segment` (e.g. FE nodes tied to it, couplings/): mass
  /// (kg, ≥ 0), its centre of mass in B (m) and its inertia about that centre in B axes
  /// (kg·m²). The segment's mass, COM and inertia become the combined ones (parallel-axis
  /// theorem, I = Σ I_c,k + m_k(|d_k|²1 − d_k d_kᵀ), d_k = c_k − c). Rebuilds the Simbody
  /// topology and keeps q, u and time; call between steps, not per step.
  void addMassProperties(int segment, double mass_kg, const Vec3& com_B, const Mat33& inertia_com_B);
  /// Adds a free body (FreeBodySpec) to a built skeleton, e.g. one built by models/body: the same
  /// as passing it to fromUrdf. Returns its segment index (segmentCount() before the call).
  /// Rebuilds the Simbody topology and keeps every existing q, u and the time; the new body sits
  /// at spec.X_GB at rest. Call between steps, before anything sizes itself on segmentCount().
  int addFreeBody(const FreeBodySpec& spec);

  // ---- stepping -----------------------------------------------------------------------------
  /// One step of size dt (s) with options.integrator; symplectic Euler:
  /// u += dt·udot(q,u,f); q += dt·N(q)·u. Time becomes t0 + (n+1)·dt exactly (no round-off
  /// drift). External forces in externalForces() are held over the step.
  void step(double dt);
  double time() const;  ///< s
  long stepCount() const;

  // ---- kinematics, valid at any time between steps ----------------------------------------
  Pose pose(int segment) const;             ///< body frame B in Ground
  Velocity velocity(int segment) const;     ///< of the body origin
  Pose ellipsoidPose(int segment) const;    ///< ellipsoid frame E in Ground
  Vec3 comLocation(int segment) const;      ///< segment COM in Ground (m)
  Vec3 comVelocity(int segment) const;      ///< segment COM velocity in Ground (m/s)
  Vec3 systemComLocation() const;
  Vec3 systemComVelocity() const;
  Vec3 linearMomentum() const;              ///< Σ m·v_com (kg·m/s), Ground
  Vec3 angularMomentumAboutCom() const;     ///< about the system COM (kg·m²/s), Ground
  Energy energy() const;  ///< no allocation
  /// Energy::kinetic alone (Simbody's ½ uᵀM u), without the gravity and joint-spring sums [J].
  double kineticEnergy() const;

  // ---- external forces --------------------------------------------------------------------
  /// One spatial force per segment (index = segment index), applied during the next step()s
  /// until changed. Contact fills it before each step from pose()/velocity().
  std::vector<SpatialForce>& externalForces();
  const std::vector<SpatialForce>& externalForces() const;
  void clearExternalForces();
  /// Adds force F_G (N) acting at the Ground point p_G (m) on `segment` to the buffer.
  void addForceAtPoint(int segment, const Vec3& p_G, const Vec3& F_G);
  /// Work done by the external forces so far (J), accumulated per step as
  /// Σ (τ·w + F·v)·dt with the velocities at the start and end of the step averaged.
  double externalWork() const;

  // ---- joint laws (for tests, sensors) -----------------------------------------------------
  /// Spring + damping torque per angle (N·m, in sequence order) at the current state; these
  /// are the generalized forces fq conjugate to the joint angles (applied as fu = ~N·fq).
  std::vector<double> jointTorques(int joint) const;
  const JointCurves& jointCurves() const;

  struct Impl;
  Impl& impl() { return *impl_; }
  const Impl& impl() const { return *impl_; }

private:
  explicit Skeleton(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// Spring torque of one joint axis (N·m) at angle q (rad) and rate qdot (rad/s):
///   ξ = (q − q_n)/(q_max − q_n) for q ≥ q_n,  ξ = (q − q_n)/(q_n − q_min) for q < q_n;
///   τ_s = −S·g(|ξ|)·sign(ξ), times `unloading` while q̇·(q − q_n) < 0 (moving back);
/// S = torque_scale_Nm (Table 2.14).
double jointSpringTorque(const Joint& joint, const JointAxis& axis, const JointCurves& curves,
                         double q, double qdot);
/// Damping torque (N·m): τ_d = −C·h(q̇), C = damping_Nms_per_rad (Table 2.14).
double jointDampingTorque(const Joint& joint, const JointCurves& curves, double qdot);
/// Elastic energy stored in one axis (J): S·∫_0^{|ξ|} g dξ'·(q_stop − q_n) on the side of ξ.
double jointSpringEnergy(const Joint& joint, const JointAxis& axis, const JointCurves& curves,
                         double q);

}  // namespace rigid
}  // namespace costa
