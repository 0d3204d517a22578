// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/fem/modal-spectrum.hpp"

#include <gtest/gtest.h>

#include "kfb/errors.hpp"
#include "kfb/fem/gst-model.hpp"

namespace {

using kfb::ModalSpectrum;
using Sparse = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

TEST(ModalSpectrum, TwoMassSpringChainMatchesClosedForm) {
  // Free–free chain m–k–m: ω² ∈ {0, 2k/m}; one rigid mode.
  const double k = 3.0, m = 2.0;
  Eigen::MatrixXd kd(2, 2), md(2, 2);
  kd << k, -k, -k, k;
  md << m, 0, 0, m;
  const auto s = ModalSpectrum::compute(Sparse(kd.sparseView()), Sparse(md.sparseView()));
  EXPECT_EQ(s.num_rigid_modes, 1);
  EXPECT_NEAR(s.omega_min, std::sqrt(2 * k / m), 1e-12);
  EXPECT_NEAR(s.omega_max, std::sqrt(2 * k / m), 1e-12);
}

TEST(ModalSpectrum, GstModelHasTwoRigidModes) {
  const kfb::GstModel model;
  const auto s = ModalSpectrum::compute(model.stiffnessGS(), model.massGS());
  EXPECT_EQ(s.num_rigid_modes, 2);
  EXPECT_GT(s.omega_min, 0.0);
  EXPECT_LT(s.omega_min, s.omega_max);
}

TEST(ModalSpectrum, LowestFrequencyDecreasesUnderRefinement) {
  // Conforming Q1 with a consistent mass is a Rayleigh–Ritz method: refining the mesh enlarges
  // the trial space, so each eigenvalue decreases monotonically towards the continuum value.
  double previous = std::numeric_limits<double>::infinity();
  std::vector<double> omegas;
  for (const int level : {1, 2, 4}) {
    kfb::GstParameters p;
    p.mesh.nx = 3 * level;
    p.mesh.ny = 2 * level;
    const kfb::GstModel model(p);
    const double omega = ModalSpectrum::compute(model.stiffnessGS(), model.massGS()).omega_min;
    EXPECT_LT(omega, previous) << "level " << level;
    previous = omega;
    omegas.push_back(omega);
  }
  // Convergence: the second correction is smaller than the first.
  EXPECT_LT(omegas[1] - omegas[2], omegas[0] - omegas[1]);
}

TEST(ModalSpectrum, RejectsMismatchedSizes) {
  Sparse k(3, 3), m(2, 2);
  EXPECT_THROW(ModalSpectrum::compute(k, m), kfb::InvalidArgument);
}

}  // namespace
