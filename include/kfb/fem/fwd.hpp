// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_FEM_FWD_HPP_
#define KFB_FEM_FWD_HPP_

/// \file
/// \brief Forward declarations of fem/ (the GST model's mechanics) and their `double` aliases.

namespace kfb {

template <typename Scalar>
class StructuredMeshTpl;
template <typename Scalar>
struct PlaneStressMaterialTpl;
template <typename Scalar>
class Q1ElementTpl;
template <typename Scalar>
class FemAssemblerTpl;
template <typename Scalar>
class GripperCouplingTpl;
template <typename Scalar>
struct GstParametersTpl;
template <typename Scalar>
class GstModelTpl;
template <typename Scalar>
struct ModalSpectrumTpl;
template <typename Scalar>
struct WatchedPointsTpl;
template <typename Scalar>
class CraigBamptonReductionTpl;

using StructuredMesh = StructuredMeshTpl<double>;
using PlaneStressMaterial = PlaneStressMaterialTpl<double>;
using Q1Element = Q1ElementTpl<double>;
using FemAssembler = FemAssemblerTpl<double>;
using GripperCoupling = GripperCouplingTpl<double>;
using GstParameters = GstParametersTpl<double>;
using GstModel = GstModelTpl<double>;
using ModalSpectrum = ModalSpectrumTpl<double>;
using WatchedPoints = WatchedPointsTpl<double>;
using CraigBamptonReduction = CraigBamptonReductionTpl<double>;

}  // namespace kfb

#endif  // KFB_FEM_FWD_HPP_
