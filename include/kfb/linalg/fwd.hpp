// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_LINALG_FWD_HPP_
#define KFB_LINALG_FWD_HPP_

/// \file
/// \brief Forward declarations of linalg/ (sparse factorisations) and their `double` aliases.

namespace kfb {

class KluSolver;

}  // namespace kfb

#endif  // KFB_LINALG_FWD_HPP_
