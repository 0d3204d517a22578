// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_KERNELS_GAMMA_CROSS_VALIDATION_HXX_
#define KFB_KERNELS_GAMMA_CROSS_VALIDATION_HXX_

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <string>
#include <utility>

#include "kfb/errors.hpp"
#include "kfb/validation.hpp"

/// \cond INTERNAL
namespace kfb {

template <typename Scalar>
GammaCrossValidationTpl<Scalar>::GammaCrossValidationTpl(VkogaOptionsTpl<Scalar> options,
                                                         Eigen::Index folds)
    : options_(std::move(options)), folds_(folds) {
  options_.validate();
  if (folds_ < 2) internal::throwOutOfRange("folds", folds_, "an integer >= 2");
}

template <typename Scalar>
std::vector<Eigen::Index> GammaCrossValidationTpl<Scalar>::foldsOf(
    Eigen::Index num_points, const std::vector<long long>& groups) const {
  std::vector<Eigen::Index> fold(static_cast<std::size_t>(num_points));
  if (groups.empty()) {
    if (num_points < folds_)
      throw InvalidArgument("cross-validation: " + std::to_string(num_points) +
                            " points for folds = " + std::to_string(folds_));
    for (Eigen::Index i = 0; i < num_points; ++i) fold[i] = i % folds_;
    return fold;
  }
  if (static_cast<Eigen::Index>(groups.size()) != num_points)
    throw InvalidArgument("cross-validation: " + std::to_string(groups.size()) + " group ids for " +
                          std::to_string(num_points) + " points");
  std::map<long long, Eigen::Index> group_fold;
  for (long long g : groups) group_fold.emplace(g, 0);
  if (static_cast<Eigen::Index>(group_fold.size()) < folds_)
    throw InvalidArgument("cross-validation: " + std::to_string(group_fold.size()) +
                          " distinct groups (trajectories) for folds = " + std::to_string(folds_) +
                          "; need at least as many groups as folds");
  Eigen::Index next = 0;
  for (auto& entry : group_fold) entry.second = next++ % folds_;
  for (Eigen::Index i = 0; i < num_points; ++i) fold[i] = group_fold.at(groups[i]);
  return fold;
}

template <typename Scalar>
typename GammaCrossValidationTpl<Scalar>::Result GammaCrossValidationTpl<Scalar>::run(
    KernelType type,
    const std::vector<Scalar>& gammas,
    const Eigen::Ref<const MatrixXs>& x,
    const Eigen::Ref<const MatrixXs>& y,
    const std::vector<long long>& groups,
    const std::function<void(Eigen::Index, Eigen::Index)>& progress) const {
  const auto start = std::chrono::steady_clock::now();
  if (type == KernelType::kLinear)
    throw InvalidArgument("cross-validation: the linear kernel has no gamma to choose");
  if (gammas.empty()) throw InvalidArgument("cross-validation: the gamma grid is empty");
  for (Scalar g : gammas) requirePositive("gamma", g);
  if (y.rows() != x.rows())
    throw InvalidArgument("cross-validation: " + std::to_string(x.rows()) + " points but " +
                          std::to_string(y.rows()) + " values");
  options_.requireNoiseLevelsFor(x.rows(), "cross-validation");
  const auto& levels = options_.noise_levels;
  const std::vector<Eigen::Index> fold = foldsOf(x.rows(), groups);

  // The data of each fold split, gathered once for all γ; a fold's fit keeps its points' noise.
  std::vector<MatrixXs> train_x(folds_), train_y(folds_), test_x(folds_), test_y(folds_);
  std::vector<VkogaTpl<Scalar>> vkoga;
  for (Eigen::Index k = 0; k < folds_; ++k) {
    std::vector<Eigen::Index> train, test;
    for (Eigen::Index i = 0; i < x.rows(); ++i) (fold[i] == k ? test : train).push_back(i);
    if (train.empty() || test.empty())
      throw InvalidArgument("cross-validation: fold " + std::to_string(k) + " is empty");
    train_x[k] = x(train, Eigen::all);
    train_y[k] = y(train, Eigen::all);
    test_x[k] = x(test, Eigen::all);
    test_y[k] = y(test, Eigen::all);
    VkogaOptionsTpl<Scalar> options = options_;
    if (levels.size()) options.noise_levels = levels(train);
    vkoga.emplace_back(std::move(options));
  }

  Result result;
  result.gammas = gammas;
  const Eigen::Index fits = static_cast<Eigen::Index>(gammas.size()) * folds_;
  Eigen::Index done = 0;
  for (Scalar gamma : gammas) {
    const KernelTpl<Scalar> kernel = KernelTpl<Scalar>::make(type, gamma);
    Scalar sum2 = 0, max_error = 0, centers = 0;
    for (Eigen::Index k = 0; k < folds_; ++k) {
      const auto fitted = vkoga[k].fit(kernel, train_x[k], train_y[k]);
      const MatrixXs error = test_y[k] - fitted.expansion.evaluateRows(test_x[k]);
      const auto norms2 = error.rowwise().squaredNorm();
      sum2 += norms2.sum();
      max_error = std::max(max_error, norms2.maxCoeff());
      centers += Scalar(fitted.expansion.numCenters());
      if (progress) progress(++done, fits);
    }
    using std::sqrt;
    result.rms_error.push_back(sqrt(sum2 / Scalar(x.rows())));
    result.max_error.push_back(sqrt(max_error));
    result.mean_centers.push_back(centers / Scalar(folds_));
  }
  result.best =
      static_cast<Eigen::Index>(std::min_element(result.rms_error.begin(), result.rms_error.end()) -
                                result.rms_error.begin());
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace kfb
/// \endcond

#endif  // KFB_KERNELS_GAMMA_CROSS_VALIDATION_HXX_
