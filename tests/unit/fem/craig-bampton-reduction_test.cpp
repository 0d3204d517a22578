// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/fem/craig-bampton-reduction.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "kfb/errors.hpp"
#include "kfb/fem/gst-model.hpp"
#include "kfb/fem/modal-spectrum.hpp"
#include "kfb_test/expect-error.hpp"

namespace {

using kfb::CraigBamptonReduction;
using Sparse = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

CraigBamptonReduction gstReduction(const kfb::GstModel& model, int modes) {
  const int gripper = model.coupling().gripperDof();
  return CraigBamptonReduction(model.massGS(), model.stiffnessGS(), {gripper, gripper + 1}, modes);
}

// The undamped frequencies of the reduced system Tᵀ K T, Tᵀ M T.
Eigen::VectorXd reducedOmega(const kfb::GstModel& model, const CraigBamptonReduction& cb) {
  return kfb::ModalSpectrum::compute(Sparse(cb.reduce(model.stiffnessGS()).sparseView()),
                                     Sparse(cb.reduce(model.massGS()).sparseView()))
      .omega;
}

TEST(CraigBamptonReduction, EveryModeKeptIsAChangeOfCoordinates) {
  const kfb::GstModel model;
  const int internal = model.numReducedDofs() - 2;
  const CraigBamptonReduction cb = gstReduction(model, internal);
  EXPECT_EQ(cb.reducedDim(), model.numReducedDofs());
  EXPECT_EQ(cb.firstNeglectedOmega(), std::numeric_limits<double>::infinity());
  const Eigen::VectorXd full =
      kfb::ModalSpectrum::compute(model.stiffnessGS(), model.massGS()).omega;
  const Eigen::VectorXd reduced = reducedOmega(model, cb);
  ASSERT_EQ(reduced.size(), full.size());
  for (Eigen::Index k = 2; k < full.size(); ++k)  // the two rigid modes are ~0 in both
    EXPECT_NEAR(reduced(k), full(k), 1e-9 * full(k)) << k;
  const Eigen::VectorXd q = Eigen::VectorXd::Random(model.numReducedDofs());
  EXPECT_LE((cb.lift(cb.project(q)) - q).norm(), 1e-10 * q.norm());
}

// A rigid translation with the gripper (every start at rest, every LQR superposition start) lies
// in the range of the static modes: exact for any number of modes.
TEST(CraigBamptonReduction, RigidTranslationsAreExactForAnyModes) {
  const kfb::GstModel model;
  for (int modes : {0, 3}) {
    const CraigBamptonReduction cb = gstReduction(model, modes);
    EXPECT_EQ(cb.reducedDim(), modes + 2);
    const Eigen::VectorXd x = model.startState(8, 4, -2, 3);
    const Eigen::VectorXd xr = cb.projectState(x);
    EXPECT_LE((cb.liftState(xr) - x).norm(), 1e-12 * x.norm()) << modes;
    // The gripper's coordinates are the reduced interface coordinates themselves.
    const int g = model.coupling().gripperDof();
    EXPECT_NEAR(xr(cb.reducedInterfaceDof(0)), x(g), 1e-12);
    EXPECT_NEAR(xr(cb.reducedDim() + cb.reducedInterfaceDof(1)), x(model.numReducedDofs() + g + 1),
                1e-12);
  }
}

// orthonormalized(): the same subspace (lift ∘ project unchanged on it), T'ᵀMT' = I so reduced
// distances are those of the mass inner product (mesh-independent), the first two coordinates
// the rigid translations times √(total mass), the same reduced frequencies; no coordinate is an
// interface dof any more.
TEST(CraigBamptonReduction, OrthonormalizedCoordinatesKeepTheSubspaceInTheMassMetric) {
  const kfb::GstModel model;
  const CraigBamptonReduction cb = gstReduction(model, 5);
  const CraigBamptonReduction on = cb.orthonormalized();
  EXPECT_TRUE(on.orthonormal());
  EXPECT_FALSE(cb.orthonormal());
  const Eigen::MatrixXd& t = on.basis();
  const Eigen::MatrixXd m = Eigen::MatrixXd(model.massGS());
  EXPECT_LE((t.transpose() * m * t - Eigen::MatrixXd::Identity(7, 7)).norm(), 1e-12);
  EXPECT_LE((on.projector() * t - Eigen::MatrixXd::Identity(7, 7)).norm(), 1e-10);
  const Eigen::VectorXd z = Eigen::VectorXd::Random(cb.reducedDim());
  const Eigen::VectorXd q = cb.lift(z);  // in the subspace
  EXPECT_LE((on.lift(on.project(q)) - q).norm(), 1e-10 * q.norm());
  EXPECT_NEAR(on.project(q).squaredNorm(), q.dot(m * q), 1e-10 * q.dot(m * q));
  const Eigen::VectorXd x = model.startState(8, 4, -2, 3);
  const Eigen::VectorXd xr = on.projectState(x);
  const Eigen::VectorXd unit_x = model.startState(1, 0, 0, 0).head(model.numReducedDofs());
  const double root_mass = std::sqrt(unit_x.dot(m * unit_x));
  EXPECT_NEAR(root_mass * root_mass, 7.0, 1e-12);  // the body and the gripper (docs/benchmark.md)
  EXPECT_NEAR(xr(0), 8 * root_mass, 1e-10);
  EXPECT_NEAR(xr(1), 4 * root_mass, 1e-10);
  EXPECT_NEAR(xr(on.reducedDim()), -2 * root_mass, 1e-10);
  EXPECT_LE(xr.segment(2, 5).norm(), 1e-10);
  const Eigen::VectorXd omega = reducedOmega(model, cb), omega_on = reducedOmega(model, on);
  for (Eigen::Index k = 2; k < omega.size(); ++k)
    EXPECT_NEAR(omega_on(k), omega(k), 1e-9 * omega(k));
  EXPECT_EQ(on.firstNeglectedOmega(), cb.firstNeglectedOmega());
  EXPECT_TRUE(kfb_test::throwsWith<kfb::InvalidArgument>([&] { on.reducedInterfaceDof(0); },
                                                         {"no coordinate is an interface dof"}));
}

// Rayleigh–Ritz: the reduced frequencies bound the full ones from above, and more modes bring
// them closer; the first neglected fixed-interface frequency is reported as the indicator.
TEST(CraigBamptonReduction, ReducedFrequenciesBoundTheFullOnesAndConverge) {
  kfb::GstParameters p;
  p.mesh.nx = 6;
  p.mesh.ny = 4;
  const kfb::GstModel model(p);
  const Eigen::VectorXd full =
      kfb::ModalSpectrum::compute(model.stiffnessGS(), model.massGS()).omega;
  double previous_error = std::numeric_limits<double>::infinity();
  for (int modes : {2, 6, 12}) {
    const CraigBamptonReduction cb = gstReduction(model, modes);
    const Eigen::VectorXd reduced = reducedOmega(model, cb);
    for (Eigen::Index k = 2; k < reduced.size(); ++k)
      EXPECT_GE(reduced(k), full(k) * (1 - 1e-10)) << modes << " modes, k = " << k;
    const double error = (reduced(2) - full(2)) / full(2);  // the lowest elastic mode
    EXPECT_LT(error, previous_error) << modes;
    previous_error = error;
    EXPECT_EQ(cb.firstNeglectedOmega(), cb.fixedInterfaceOmega()(modes));
  }
  EXPECT_LT(previous_error, 1e-3);
}

// The effective-mass indicator against its claim: the body's response to a harmonic motion of
// the gripper, solved on the full model and on the reduced one (Galerkin on T, not through the
// modal formula), differs by at most (ω²/(ω_{r+1}² − ω²))² ε(r) Σ m_j in the M_bb-norm.
TEST(CraigBamptonReduction, NeglectedEffectiveMassBoundsTheHarmonicResponseError) {
  kfb::GstParameters p;
  p.mesh.nx = 6;
  p.mesh.ny = 4;
  const kfb::GstModel model(p);
  const Eigen::MatrixXd k = Eigen::MatrixXd(model.stiffnessGS()),
                        m = Eigen::MatrixXd(model.massGS());
  const int gripper = model.coupling().gripperDof(), n = int(k.rows());
  std::vector<int> internal;
  for (int d = 0; d < n; ++d)
    if (d != gripper && d != gripper + 1) internal.push_back(d);
  const std::vector<int> interface = {gripper, gripper + 1};
  const Eigen::MatrixXd kbb = k(internal, internal), mbb = m(internal, internal);
  const Eigen::MatrixXd psi = -kbb.llt().solve(k(internal, interface));
  const Eigen::MatrixXd f = mbb * psi + m(internal, interface);
  // Σ_j m_j = tr(Fᵀ M_bb⁻¹ F): the modes' masses add up to the load's.
  const double total = (f.transpose() * mbb.llt().solve(f)).trace();

  double previous = 2;  // ε(0) = 1
  for (int modes : {0, 2, 6, 12}) {
    const CraigBamptonReduction cb = gstReduction(model, modes);
    EXPECT_NEAR(cb.effectiveMasses().sum(), total, 1e-9 * total);
    const double eps = cb.neglectedEffectiveMass(modes);
    EXPECT_LT(eps, previous) << modes;
    previous = eps;
    const double omega_next = cb.firstNeglectedOmega();
    const Eigen::MatrixXd kr = cb.reduce(model.stiffnessGS()), mr = cb.reduce(model.massGS());
    for (double fraction : {0.3, 0.7, 0.95}) {
      const double w2 = std::pow(fraction * omega_next, 2);
      const Eigen::MatrixXd full_dynamic = (kbb - w2 * mbb).partialPivLu().solve(w2 * f);
      double error2 = 0;
      for (int dir = 0; dir < 2; ++dir) {
        Eigen::VectorXd q_full = Eigen::VectorXd::Zero(n);
        q_full(internal) = psi.col(dir) + full_dynamic.col(dir);
        q_full(interface[std::size_t(dir)]) = 1;
        // Reduced: the modes' rows of (K_r − ω²M_r) z = 0 with the interface coordinate given.
        const Eigen::MatrixXd s = kr - w2 * mr;
        Eigen::VectorXd z = Eigen::VectorXd::Zero(modes + 2);
        z(modes + dir) = 1;
        if (modes > 0)
          z.head(modes) =
              -s.topLeftCorner(modes, modes).partialPivLu().solve(s.col(modes + dir).head(modes));
        const Eigen::VectorXd e = q_full - cb.lift(z);
        error2 += e.dot(m * e);
      }
      const double bound = std::pow(w2 / (omega_next * omega_next - w2), 2) * eps * total;
      EXPECT_LE(error2, bound * (1 + 1e-8)) << modes << " modes, ω = " << fraction << " ω_{r+1}";
      EXPECT_GT(error2, 1e-3 * bound) << "the bound is not vacuous";
    }
  }
  const CraigBamptonReduction all = gstReduction(model, int(internal.size()));
  EXPECT_EQ(all.neglectedEffectiveMass(int(internal.size())), 0.0);
  // r from a tolerance: the smallest r with ε(r) ≤ tol.
  const int r = all.modesForNeglectedEffectiveMass(1e-3);
  EXPECT_LE(all.neglectedEffectiveMass(r), 1e-3);
  ASSERT_GT(r, 0);
  EXPECT_GT(all.neglectedEffectiveMass(r - 1), 1e-3);
  EXPECT_TRUE(kfb_test::throwsWith<kfb::InvalidArgument>(
      [&] { all.modesForNeglectedEffectiveMass(0); }, {"reduction.tol", "(0, 1)"}));
  // The same r picked in one construction: the reduction with r modes, its basis included.
  const auto picked = CraigBamptonReduction::withNeglectedEffectiveMass(
      model.massGS(), model.stiffnessGS(), interface, 1e-3);
  EXPECT_EQ(picked.numModes(), r);
  const CraigBamptonReduction with_r = gstReduction(model, r);
  ASSERT_EQ(picked.basis().cols(), with_r.basis().cols());
  EXPECT_LE((picked.basis() - with_r.basis()).norm(), 1e-12 * with_r.basis().norm());
  EXPECT_LE((picked.projector() - with_r.projector()).norm(), 1e-12 * with_r.projector().norm());
  EXPECT_EQ(picked.firstNeglectedOmega(), with_r.firstNeglectedOmega());
  for (const double bad : {0.0, 1.0, std::nan("")})
    EXPECT_TRUE(kfb_test::throwsWith<kfb::InvalidArgument>(
        [&] {
          CraigBamptonReduction::withNeglectedEffectiveMass(model.massGS(), model.stiffnessGS(),
                                                            interface, bad);
        },
        {"reduction.tol", "(0, 1)"}));
}

TEST(CraigBamptonReduction, BadInputIsRefusedWithItsName) {
  const kfb::GstModel model;
  const int internal = model.numReducedDofs() - 2;
  EXPECT_TRUE(kfb_test::throwsWith<kfb::InvalidArgument>([&] { gstReduction(model, internal + 1); },
                                                         {"reduction modes", "[0, 16]"}));
  EXPECT_TRUE(kfb_test::throwsWith<kfb::InvalidArgument>([&] { gstReduction(model, -1); },
                                                         {"reduction modes"}));
  EXPECT_TRUE(kfb_test::throwsWith<kfb::InvalidArgument>(
      [&] { CraigBamptonReduction(model.massGS(), model.stiffnessGS(), {}, 2); },
      {"no interface dofs"}));
  EXPECT_TRUE(kfb_test::throwsWith<kfb::InvalidArgument>(
      [&] {
        CraigBamptonReduction(model.massGS(), model.stiffnessGS(), {3, 3}, 2);
      },
      {"interface dof 3", "repeated"}));
  // With only one dof held the body still rotates and slides: K_bb is singular.
  EXPECT_TRUE(kfb_test::throwsWith<kfb::NumericalError>(
      [&] { CraigBamptonReduction(model.massGS(), model.stiffnessGS(), {0}, 2); },
      {"K_bb is singular", "rigid motion"}));
  std::vector<int> every(static_cast<std::size_t>(model.numReducedDofs()));
  for (std::size_t d = 0; d < every.size(); ++d) every[d] = static_cast<int>(d);
  EXPECT_TRUE(kfb_test::throwsWith<kfb::InvalidArgument>(
      [&] { CraigBamptonReduction(model.massGS(), model.stiffnessGS(), every, 0); },
      {"every dof is an interface dof"}));
  const CraigBamptonReduction cb = gstReduction(model, 4);
  EXPECT_THROW(cb.lift(Eigen::VectorXd::Zero(5)), kfb::InvalidArgument);
  EXPECT_THROW(cb.projectState(Eigen::VectorXd::Zero(7)), kfb::InvalidArgument);
  EXPECT_THROW(cb.reduce(Sparse(3, 3)), kfb::InvalidArgument);
}

}  // namespace
