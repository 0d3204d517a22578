// SPDX-License-Identifier: BSD-3-Clause
// kfb fit: one VKOGA stage on a sample set (optionally on the residual of a saved surrogate).
#ifndef KFB_CLI_FIT_COMMAND_HPP_
#define KFB_CLI_FIT_COMMAND_HPP_

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace kfb::cli {

struct FitOptions {
  std::string data;                 ///< sample set (.kfbd binary, or .csv)
  std::string kernel = "lingauss";  ///< linear | gauss | lingauss
  double gamma = 0.03;              ///< used unless gamma_cv is given
  std::vector<double> gamma_cv;     ///< γ grid for k-fold cross-validation (by trajectory)
  int folds = 5;
  long long max_centers = 100;
  double tol = 1e-10;        ///< residual tolerance: max ‖r‖₂
  double power_tol = 1e-12;  ///< relative to max k(x, x)
  double regularization = 0;
  std::string rule = "f";   ///< f | p | fp
  std::string base;         ///< surrogate whose residual is fitted (empty: none)
  std::string out;          ///< surrogate file written: base stages + the new stage
  std::string history_csv;  ///< per-step max residual and power (empty: none)
  int threads = 0;
};

nlohmann::json runFit(const FitOptions& options);

}  // namespace kfb::cli

#endif  // KFB_CLI_FIT_COMMAND_HPP_
