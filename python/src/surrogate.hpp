// SPDX-License-Identifier: BSD-3-Clause
// kernelfeedback.Surrogate: a multi-stage surrogate with what Python needs beside it.
#ifndef KFB_PYTHON_SURROGATE_HPP_
#define KFB_PYTHON_SURROGATE_HPP_

#include <string>
#include <vector>

#include "kfb/kernels/multi-stage-surrogate.hpp"
#include "kfb/kernels/multi-stage-trainer.hpp"

namespace kfb::python {

struct Surrogate {
  MultiStageSurrogateTpl<double> surrogate;
  std::string coordinates;  ///< its file's coordinates tag ("" for a model's own state)
  std::vector<StageReportTpl<double>> reports;  ///< of the stages fitted in this process
};

}  // namespace kfb::python

#endif  // KFB_PYTHON_SURROGATE_HPP_
