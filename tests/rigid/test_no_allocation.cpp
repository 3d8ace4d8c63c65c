// Hot-loop rule for the skeleton queries a coupled run makes every step (couplings
// CoupledSimulation::step: energy() before and after the rigid step; cases/harness HybridCase:
// kineticEnergy() and the joint rates for the dampers' work): they allocate nothing (counted by
// replacing the global operator new, tests/common/allocation_counter.h), and the array forms
// give the vector forms' values.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "rigid/skeleton.h"
#include "test_util.h"
#include "tests/common/allocation_counter.h"

namespace costa::rigid {

// A seated, tumbling GEBOD body with joint springs, gravity and dampers on (past some stops).
TEST(SkeletonNoAllocation, EnergyKineticEnergyAndJointArraysDoNotAllocate) {
  Skeleton sk = Skeleton::fromUrdf(test::urdfPath());
  sk.applyPosture(test::posturesPath(), "seated-arms-up");
  sk.setUniformVelocity(Vec3(6.67, -1.0, 0.5));
  for (std::size_t k = 0; k < sk.joints().size(); ++k) {
    std::vector<double> qd;
    for (std::size_t i = 0; i < sk.joints()[k].axes.size(); ++i) qd.push_back(2.0 * std::sin(1.0 + k + 3.0 * i));
    sk.setJointRates(static_cast<int>(k), qd);
  }
  sk.step(1e-5);
  const Energy e_first = sk.energy();  // any lazy Simbody cache is realized here
  ASSERT_GT(e_first.joint_spring, 0.0);
  double sum = 0, q[3], qd[3];
  test_support::AllocationCounter counter;
  const Energy e = sk.energy();
  const double T = sk.kineticEnergy();
  for (std::size_t j = 0; j < sk.joints().size(); ++j) {
    const int n = sk.jointAngles(static_cast<int>(j), q);
    const int m = sk.jointRates(static_cast<int>(j), qd);
    for (int i = 0; i < n; ++i) sum += q[i];
    for (int i = 0; i < m; ++i) sum += qd[i];
  }
  EXPECT_EQ(counter.stop(), 0);
  EXPECT_TRUE(std::isfinite(sum));
  EXPECT_EQ(T, e.kinetic);
  EXPECT_EQ(e.kinetic, e_first.kinetic);
  EXPECT_EQ(e.joint_spring, e_first.joint_spring);
  for (std::size_t j = 0; j < sk.joints().size(); ++j) {
    const std::vector<double> qv = sk.jointAngles(static_cast<int>(j)), qdv = sk.jointRates(static_cast<int>(j));
    ASSERT_EQ(static_cast<int>(qv.size()), sk.jointAngles(static_cast<int>(j), q));
    ASSERT_EQ(static_cast<int>(qdv.size()), sk.jointRates(static_cast<int>(j), qd));
    for (std::size_t i = 0; i < qv.size(); ++i) {
      EXPECT_EQ(qv[i], q[i]);
      EXPECT_EQ(qdv[i], qd[i]);
    }
  }
}

}  // namespace costa::rigid
