// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_KFB_HPP_
#define KFB_KFB_HPP_

/// \file
/// \brief Umbrella header: the whole templated library (Eigen only).

#include "kfb/config.hpp"
#include "kfb/errors.hpp"
#include "kfb/fwd.hpp"

#include "kfb/fem/assembler.hpp"
#include "kfb/fem/gripper-coupling.hpp"
#include "kfb/fem/gst-model.hpp"
#include "kfb/fem/gst-parameters.hpp"
#include "kfb/fem/modal-spectrum.hpp"
#include "kfb/fem/q1-element.hpp"
#include "kfb/fem/structured-mesh.hpp"

#include "kfb/bvp/almost-block-diagonal.hpp"
#include "kfb/bvp/boundary-conditions.hpp"
#include "kfb/bvp/bvp-solution.hpp"
#include "kfb/bvp/collocation-solver.hpp"

#include "kfb/ocp/ball-obstacle.hpp"
#include "kfb/ocp/bound-constraints.hpp"
#include "kfb/ocp/descriptor-ocp.hpp"
#include "kfb/ocp/exponential-penalty.hpp"
#include "kfb/ocp/gst-ocp.hpp"
#include "kfb/ocp/lqr.hpp"
#include "kfb/ocp/lyapunov.hpp"
#include "kfb/ocp/open-loop-solver.hpp"
#include "kfb/ocp/penalized-pmp.hpp"
#include "kfb/ocp/reduced-ball-obstacle.hpp"
#include "kfb/ocp/riccati.hpp"
#include "kfb/ocp/state-constraints.hpp"

#include "kfb/kernels/gamma-cross-validation.hpp"
#include "kfb/kernels/kernel-expansion.hpp"
#include "kfb/kernels/kernel.hpp"
#include "kfb/kernels/multi-stage-surrogate.hpp"
#include "kfb/kernels/multi-stage-trainer.hpp"
#include "kfb/kernels/power-function.hpp"
#include "kfb/kernels/vkoga.hpp"

#include "kfb/data/sample-set.hpp"

#include "kfb/feedback/box-limited-feedback-law.hpp"
#include "kfb/feedback/closed-loop-verdict.hpp"
#include "kfb/feedback/feedback-law.hpp"
#include "kfb/feedback/function-feedback-law.hpp"
#include "kfb/feedback/lqr-feedback-law.hpp"
#include "kfb/feedback/plan-tracking-law.hpp"
#include "kfb/feedback/surrogate-feedback-law.hpp"
#include "kfb/feedback/trajectory-error.hpp"

#endif  // KFB_KFB_HPP_
