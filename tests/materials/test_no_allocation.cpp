// Hot-loop rule: updateStress allocates nothing (checked by counting global operator new
// calls while it runs, tests/common/allocation_counter.h) — for every material.
#include <gtest/gtest.h>

#include "material_driver.h"
#include "sample_materials.h"
#include "tests/common/allocation_counter.h"

namespace costa::fe {
namespace {

template <class M>
class MaterialNoAllocation : public ::testing::Test {};

using AllMaterials = ::testing::Types<LinearElastic, ElasticFailure, PiecewiseLinearPlasticity,
                                      SimplifiedRubber, Guccione, Lung, Viscoelastic>;
TYPED_TEST_SUITE(MaterialNoAllocation, AllMaterials);

TYPED_TEST(MaterialNoAllocation, UpdateStressDoesNotAllocate) {
  const auto params = testing::sampleParams<TypeParam>();
  typename TypeParam::History h{};
  Eigen::Matrix3d G;
  G << 2e-3, 1e-3, 0, -1e-3, -1e-3, 5e-4, 0, 2e-4, 1e-3;
  PointKinematics k;
  k.dt = 1e-6;
  k.L = G / (1000 * k.dt);
  Voigt6 out{};
  test_support::AllocationCounter counter;
  for (int i = 1; i <= 1000; ++i) {
    k.F = Eigen::Matrix3d::Identity() + G * (i / 1000.0);
    k.J = k.F.determinant();
    TypeParam::updateStress(params, h, k, out);
  }
  EXPECT_EQ(counter.stop(), 0);
  EXPECT_GT(voigtToMatrix(out).norm(), 0.0);
}

}  // namespace
}  // namespace costa::fe
