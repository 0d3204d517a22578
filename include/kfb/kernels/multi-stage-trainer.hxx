// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_KERNELS_MULTI_STAGE_TRAINER_HXX_
#define KFB_KERNELS_MULTI_STAGE_TRAINER_HXX_

#include <chrono>
#include <string>
#include <utility>

#include "kfb/errors.hpp"
#include "kfb/validation.hpp"

/// \cond INTERNAL
namespace kfb {

template <typename Scalar>
void StageSpecTpl<Scalar>::validate() const {
  vkoga.validate();
  requireAllFinite(name + ": input_map", input_map);
  if (kernel == KernelType::kLinear) {
    if (gamma != Scalar(0) || !gamma_grid.empty())
      throw InvalidArgument(name + ": the linear kernel has no gamma (gamma and gamma_grid unset)");
    return;
  }
  if (gamma_grid.empty()) return requirePositive(name + ": gamma", gamma);
  for (Scalar g : gamma_grid) requirePositive(name + ": gamma", g);
  if (folds < 2) internal::throwOutOfRange(name + ": folds", folds, "an integer >= 2");
}

template <typename Scalar>
MultiStageTrainerTpl<Scalar>::MultiStageTrainerTpl(Eigen::Index input_dim, Eigen::Index output_dim)
    : surrogate_(input_dim, output_dim) {}

template <typename Scalar>
MultiStageTrainerTpl<Scalar>::MultiStageTrainerTpl(Surrogate base) : surrogate_(std::move(base)) {}

template <typename Scalar>
const typename MultiStageTrainerTpl<Scalar>::StageReport& MultiStageTrainerTpl<Scalar>::addStage(
    const StageSpec& spec,
    const Eigen::Ref<const MatrixXs>& x,
    const Eigen::Ref<const MatrixXs>& y,
    const std::vector<long long>& groups,
    const Progress& progress) {
  const auto start = std::chrono::steady_clock::now();
  spec.validate();
  if (x.cols() != surrogate_.inputDim() || y.cols() != surrogate_.outputDim() ||
      x.rows() != y.rows())
    throw InvalidArgument(spec.name + ": data x " + std::to_string(x.rows()) + " × " +
                          std::to_string(x.cols()) + ", y " + std::to_string(y.rows()) + " × " +
                          std::to_string(y.cols()) + " for a surrogate R^" +
                          std::to_string(surrogate_.inputDim()) + " -> R^" +
                          std::to_string(surrogate_.outputDim()));
  if (x.rows() == 0) throw InvalidArgument(spec.name + ": no data");
  if (spec.input_map.size() && spec.input_map.cols() != x.cols())
    throw InvalidArgument(spec.name + ": input_map has " + std::to_string(spec.input_map.cols()) +
                          " columns, expected the state dimension " + std::to_string(x.cols()));
  auto report = [&](const std::string& activity) {
    return [&progress, activity](Eigen::Index done, Eigen::Index total) {
      if (progress) progress(activity, done, total);
    };
  };
  const MatrixXs target = surrogate_.residual(x, y);
  MatrixXs mapped;
  if (spec.input_map.size()) mapped.noalias() = x * spec.input_map.transpose();
  const Eigen::Ref<const MatrixXs> z =
      spec.input_map.size() ? Eigen::Ref<const MatrixXs>(mapped) : x;

  VkogaOptionsTpl<Scalar> options = spec.vkoga;
  options.progress = nullptr;
  std::optional<GammaCrossValidationResultTpl<Scalar>> curve;
  Scalar gamma = spec.gamma;
  if (!spec.gamma_grid.empty()) {
    curve = GammaCrossValidationTpl<Scalar>(options, spec.folds)
                .run(spec.kernel, spec.gamma_grid, z, target, groups,
                     report(spec.name + ": cross-validating gamma"));
    gamma = curve->bestGamma();
  }
  const KernelTpl<Scalar> kernel = KernelTpl<Scalar>::make(spec.kernel, gamma);
  options.progress = report(spec.name + ": " + kernel.describe());
  StageReport out(spec, VkogaTpl<Scalar>(options).fit(kernel, z, target));
  if (spec.input_map.size()) {
    const auto& fitted = out.fit.expansion;
    out.fit.expansion =
        KernelExpansionTpl<Scalar>(kernel, fitted.centers(), fitted.coefficients(), spec.input_map);
  }
  out.cross_validation = std::move(curve);
  out.max_residual_before = target.rows() ? target.rowwise().norm().maxCoeff() : Scalar(0);
  surrogate_.addStage(out.fit.expansion);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  reports_.push_back(std::move(out));
  return reports_.back();
}

}  // namespace kfb
/// \endcond

#endif  // KFB_KERNELS_MULTI_STAGE_TRAINER_HXX_
