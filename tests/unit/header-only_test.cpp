// SPDX-License-Identifier: BSD-3-Clause
// Links only KernelFeedback::headers: every template is instantiated here, for float as well.
#include <gtest/gtest.h>

#include "kfb/kfb.hpp"

#ifdef KFB_EXPLICIT_INSTANTIATION
#error "the header-only test must not see KFB_EXPLICIT_INSTANTIATION"
#endif

namespace {

TEST(HeaderOnly, FloatModelAgreesWithDouble) {
  const kfb::GstModelTpl<double> md;
  const kfb::GstModelTpl<float> mf;
  EXPECT_EQ(md.stateDim(), mf.stateDim());
  EXPECT_NEAR(mf.totalMass(), md.totalMass(), 1e-5);
  const auto sd = kfb::ModalSpectrumTpl<double>::compute(md.stiffnessGS(), md.massGS());
  const auto sf = kfb::ModalSpectrumTpl<float>::compute(mf.stiffnessGS(), mf.massGS(), 1e-5f);
  EXPECT_EQ(sf.num_rigid_modes, 2);
  EXPECT_NEAR(sf.omega_min, sd.omega_min, 1e-3 * sd.omega_min);
  EXPECT_NEAR(sf.omega_max, sd.omega_max, 1e-3 * sd.omega_max);
}

TEST(HeaderOnly, LqrInstantiatesWithoutTheCompiledLibrary) {
  const kfb::LqrTpl<double> lqr{kfb::GstModelTpl<double>()};
  EXPECT_LE(lqr.solution().relative_residual, 1e-10);
}

}  // namespace
