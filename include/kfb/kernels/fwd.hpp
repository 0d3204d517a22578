// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_KERNELS_FWD_HPP_
#define KFB_KERNELS_FWD_HPP_

/// \file
/// \brief Forward declarations of kernels/ (kernels, VKOGA and the multi-stage surrogate) and their
/// `double` aliases.

namespace kfb {

template <typename Scalar>
class KernelTpl;
template <typename Scalar>
class KernelExpansionTpl;
template <typename Scalar>
class PowerFunctionTpl;
template <typename Scalar>
struct VkogaOptionsTpl;
template <typename Scalar>
struct VkogaResultTpl;
template <typename Scalar>
class VkogaTpl;
template <typename Scalar>
class MultiStageSurrogateTpl;
template <typename Scalar>
class GammaCrossValidationTpl;
template <typename Scalar>
struct StageSpecTpl;
template <typename Scalar>
struct StageReportTpl;
template <typename Scalar>
class MultiStageTrainerTpl;

using Kernel = KernelTpl<double>;
using KernelExpansion = KernelExpansionTpl<double>;
using PowerFunction = PowerFunctionTpl<double>;
using VkogaOptions = VkogaOptionsTpl<double>;
using VkogaResult = VkogaResultTpl<double>;
using Vkoga = VkogaTpl<double>;
using MultiStageSurrogate = MultiStageSurrogateTpl<double>;
using GammaCrossValidation = GammaCrossValidationTpl<double>;
using StageSpec = StageSpecTpl<double>;
using StageReport = StageReportTpl<double>;
using MultiStageTrainer = MultiStageTrainerTpl<double>;

}  // namespace kfb

#endif  // KFB_KERNELS_FWD_HPP_
