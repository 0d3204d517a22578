// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_OCP_BOUND_CONSTRAINTS_HPP_
#define KFB_OCP_BOUND_CONSTRAINTS_HPP_

#include <string>
#include <vector>

#include "kfb/macros.hpp"
#include "kfb/ocp/fwd.hpp"
#include "kfb/ocp/state-constraints.hpp"

namespace kfb {

/// \brief Bounds on single state entries — a wall, a joint limit, a speed limit:
/// \f[ C_i(x) = x_{j_i} - b_i \;\text{(upper bound)}, \qquad C_i(x) = b_i - x_{j_i}
///     \;\text{(lower bound)}, \f]
/// each affine in one entry (local dimension 1, gradient ±1, Hessian 0). Unbounded above, so the
/// penalty's sharpness is not capped by a supremum: keep β·(the largest violation the solver may
/// visit) well below kMaxPenaltyExponent.
template <typename Scalar_>
class BoundConstraintsTpl : public StateConstraintsTpl<Scalar_> {
  using Base = StateConstraintsTpl<Scalar_>;

 public:
  using Scalar = Scalar_;
  using typename Base::LocalMatrix;
  using typename Base::LocalVector;
  using typename Base::VectorXs;

  /// One bound: x[entry] ≤ value (upper) or x[entry] ≥ value (lower).
  struct Bound {
    int entry = 0;
    Scalar value = 0;
    bool upper = true;
  };

  /// \param[in] state_dim N \param[in] bounds each with 0 ≤ entry < N and a finite value
  /// \throws InvalidArgument naming the bound that does not fit
  BoundConstraintsTpl(int state_dim, const std::vector<Bound>& bounds);

  const Bound& bound(int i) const { return bounds_[std::size_t(i)]; }

  Scalar evaluate(const Eigen::Ref<const VectorXs>& x,
                  int i,
                  LocalVector* gradient,
                  LocalMatrix* hessian) const override;

 protected:
  std::string violation(const Eigen::Ref<const VectorXs>& x, int i, Scalar c) const override;

 private:
  std::vector<Bound> bounds_;
};

}  // namespace kfb

#include "kfb/ocp/bound-constraints.hxx"
KFB_DECLARE_EXTERN_TEMPLATE_CLASS(kfb::BoundConstraintsTpl)

#endif  // KFB_OCP_BOUND_CONSTRAINTS_HPP_
