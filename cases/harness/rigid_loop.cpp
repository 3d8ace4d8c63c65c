// costa/cases/harness/rigid_loop.cpp — see rigid_loop.h.
#include "cases/harness/rigid_loop.h"

#include <algorithm>
#include <cmath>

namespace costa::cases {

namespace {
long everySteps(double interval_s, double dt_s) {
  return std::max(1L, static_cast<long>(std::llround(interval_s / dt_s)));
}
}  // namespace

StepSchedule StepSchedule::make(double dt_s, double end_time_s, double output_interval_s, double summary_interval_s,
                                double vtk_interval_s) {
  StepSchedule s;
  s.steps = static_cast<long>(std::ceil(end_time_s / dt_s - 1e-9));
  s.output_every = everySteps(output_interval_s, dt_s);
  s.summary_every = everySteps(summary_interval_s, dt_s);
  s.vtk_every = vtk_interval_s > 0 ? everySteps(vtk_interval_s, dt_s) : 0;
  return s;
}

ObstacleContacts obstacleContacts(const rigid::contact::ContactEvaluation& ev, int obstacle) {
  ObstacleContacts out;
  for (const auto& c : ev.contacts)
    if (c.obstacle == obstacle) {
      ++out.count;
      out.deepest_m = std::max(out.deepest_m, c.depth_m);
    }
  return out;
}

void addJointDampingWork(const rigid::Skeleton& skel, double dt_s, double& work_J) {
  const auto& joints = skel.joints();
  const auto& curves = skel.jointCurves();
  for (std::size_t k = 0; k < joints.size(); ++k) {
    const std::vector<double> qd = skel.jointRates(static_cast<int>(k));
    for (const double w : qd) work_J -= rigid::jointDampingTorque(joints[k], curves, w) * w * dt_s;
  }
}

EllipsoidAnimation::EllipsoidAnimation(const std::string& out_dir, const rigid::contact::ContactModel& model,
                                       int segment_count)
    : frames_(out_dir), poses_(static_cast<std::size_t>(segment_count)) {
  frames_.writeObstacles(model);
}

void EllipsoidAnimation::write(double time_s, const rigid::Skeleton& skel) {
  for (int i = 0; i < skel.segmentCount(); ++i) {
    const rigid::Pose E = skel.ellipsoidPose(i);
    poses_[static_cast<std::size_t>(i)] = {E.p_GB, E.R_GB, skel.segments()[static_cast<std::size_t>(i)].semi_axes_m};
  }
  frames_.writeFrame(time_s, poses_);
}

ImpactTraces::ImpactTraces(const std::string& who)
    : force{{}, {}, "impact_force", "N"},
      ma{{}, {}, who + "_force_ma", "N"},
      deflection{{}, {}, "deflection", "m"},
      displacement{{}, {}, who + "_displacement", "m"},
      t1{{}, {}, who + "_T1_deflection", "m"} {}

void ImpactTraces::push(double t_s, double force_N, double force_ma_N, double deflection_m, double displacement_m,
                        double t1_deflection_m) {
  for (analysis::Series* s : {&force, &ma, &deflection, &displacement, &t1}) s->t.push_back(t_s);
  force.y.push_back(force_N);
  ma.y.push_back(force_ma_N);
  deflection.y.push_back(deflection_m);
  displacement.y.push_back(displacement_m);
  t1.y.push_back(t1_deflection_m);
}

}  // namespace costa::cases
