// SPDX-License-Identifier: BSD-3-Clause
// The GST model and its LQR, built once per test suite, and the closed-loop matrix of the LQR law:
// the linear loop whose closed forms (matrix exponentials) the closed-loop tests compare against.
#ifndef KFB_TEST_LQR_LOOP_FIXTURE_HPP_
#define KFB_TEST_LQR_LOOP_FIXTURE_HPP_

#include <memory>

#include <gtest/gtest.h>

#include "kfb/fem/gst-model.hpp"
#include "kfb/ocp/lqr.hpp"

class LqrLoopFixture : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    model_ = std::make_unique<kfb::GstModel>();
    lqr_ = std::make_unique<kfb::Lqr>(*model_);
  }
  static void TearDownTestSuite() {
    lqr_.reset();
    model_.reset();
  }
  // The closed-loop matrix Ã − B̃G of the LQR law.
  static Eigen::MatrixXd closedLoopMatrix() {
    return lqr_->aTilde() - lqr_->bTilde() * lqr_->gain();
  }
  static inline std::unique_ptr<kfb::GstModel> model_;
  static inline std::unique_ptr<kfb::Lqr> lqr_;
};

#endif  // KFB_TEST_LQR_LOOP_FIXTURE_HPP_
