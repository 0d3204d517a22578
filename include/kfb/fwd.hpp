// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_FWD_HPP_
#define KFB_FWD_HPP_

/// \file
/// \brief Forward declarations of every module's class templates and their `double` aliases.
/// Each module has its own (`kfb/<module>/fwd.hpp`), which its headers include.

#include "kfb/bvp/fwd.hpp"
#include "kfb/data/fwd.hpp"
#include "kfb/feedback/fwd.hpp"
#include "kfb/fem/fwd.hpp"
#include "kfb/kernels/fwd.hpp"
#include "kfb/linalg/fwd.hpp"
#include "kfb/ocp/fwd.hpp"
#include "kfb/training/fwd.hpp"

#endif  // KFB_FWD_HPP_
