// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_OCP_REDUCED_GST_OCP_HPP_
#define KFB_OCP_REDUCED_GST_OCP_HPP_

#include "kfb/fem/craig-bampton-reduction.hpp"
#include "kfb/fem/gst-model.hpp"
#include "kfb/macros.hpp"
#include "kfb/ocp/descriptor-ocp.hpp"
#include "kfb/ocp/fwd.hpp"

namespace kfb {

/// \brief The Craig–Bampton reduction of a GST model with the gripper as its interface:
/// r fixed-interface modes of the body plus the gripper's two dofs, kept as they are.
/// \throws as CraigBamptonReductionTpl (r out of [0, 2·free nodes])
template <typename Scalar>
CraigBamptonReductionTpl<Scalar> reduceGstModel(const GstModelTpl<Scalar>& model, int modes);
/// \brief The same with r the fewest modes that leave at most `tolerance` of the effective mass
/// out (CraigBamptonReductionTpl::withNeglectedEffectiveMass).
/// \throws as CraigBamptonReductionTpl; InvalidArgument unless 0 < tolerance < 1
template <typename Scalar>
CraigBamptonReductionTpl<Scalar> reduceGstModelToNeglectedEffectiveMass(
    const GstModelTpl<Scalar>& model, Scalar tolerance);

/// \brief The GST problem on a reduced model, in the same descriptor form: with T̃ = diag(T, T)
/// on x = [q; q̇],
/// \f[ E_r = \mathrm{diag}(I, T^\top M T),\quad
///     A_r = \begin{pmatrix} 0 & I \\ -T^\top K T & -T^\top C T \end{pmatrix},\quad
///     D_r = \tilde T^\top D,\quad Q_r = \tilde T^\top Q \tilde T,\quad R_r = R, \f]
/// so Riccati/LQR, the open-loop solver and the feedback laws run on it unchanged; a full state
/// maps to x_r = reduction.projectState(x) and back by liftState(). With r = 2·free nodes (every
/// mode) it is the full problem in other coordinates: the same LQR values and costs.
///
/// The obstacle is the full one seen through the basis (ReducedBallObstacleTpl): the same
/// watched nodes, their displacements T z, so the penalty and its derivatives cost O(m r²) per
/// state and nothing of the full size.
/// \throws InvalidArgument if `reduction` is not of `model` (its size)
template <typename Scalar>
DescriptorOcpTpl<Scalar> makeReducedGstOcp(const GstModelTpl<Scalar>& model,
                                           const CraigBamptonReductionTpl<Scalar>& reduction);

}  // namespace kfb

#include "kfb/ocp/reduced-gst-ocp.hxx"

#ifdef KFB_EXPLICIT_INSTANTIATION
namespace kfb {
extern template CraigBamptonReductionTpl<double> reduceGstModel(const GstModelTpl<double>&, int);
extern template CraigBamptonReductionTpl<double> reduceGstModelToNeglectedEffectiveMass(
    const GstModelTpl<double>&, double);
extern template DescriptorOcpTpl<double> makeReducedGstOcp(const GstModelTpl<double>&,
                                                           const CraigBamptonReductionTpl<double>&);
}  // namespace kfb
#endif

#endif  // KFB_OCP_REDUCED_GST_OCP_HPP_
