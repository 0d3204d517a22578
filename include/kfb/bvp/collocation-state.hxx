// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_BVP_COLLOCATION_STATE_HXX_
#define KFB_BVP_COLLOCATION_STATE_HXX_

#include <exception>
#include <thread>

#include <Eigen/Core>

#include "kfb/bvp/almost-block-diagonal.hpp"

/// \cond INTERNAL
namespace kfb {
namespace internal {

/// What every collocation formula shares on one mesh during a solve: the mesh, f = 𝓜⁻¹G at its
/// nodes, the solution at the interval midpoints, the component scales and the elimination of
/// the almost-block-diagonal Newton matrix.
template <typename Scalar>
struct CollocationState {
  using VectorXs = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using MatrixXs = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;

  int n = 0;       // ODE dimension
  int na = 0;      // rows of the left boundary conditions
  int m = 0;       // intervals
  VectorXs t;      // the mesh t_0 < … < t_M
  MatrixXs f;      // f = 𝓜⁻¹G at the nodes (n × (M+1))
  MatrixXs mid;    // the solution at the interval midpoints (n × M)
  VectorXs scale;  // the component scales w_k (size n)
  AlmostBlockDiagonalSolverTpl<Scalar> abd;

  Scalar step(int i) const { return t(i + 1) - t(i); }
  /// The unknowns at the mesh nodes, n·(M+1); a formula's interior stages follow them.
  Eigen::Index nodeUnknowns() const { return static_cast<Eigen::Index>(n) * (m + 1); }
};

/// Values at mesh nodes (a Jacobian, say), kept in the slot of the node's parity, so that
/// consecutive block rows, in either direction, reuse the node they share.
template <typename Value>
struct NodeSlots {
  int node[2] = {-1, -1};
  Value value[2];

  void clear() { node[0] = node[1] = -1; }
  /// The value at node i, from `evaluate(Value&)` unless its slot holds it already.
  template <typename Evaluate>
  const Value& at(int i, const Evaluate& evaluate) {
    const int slot = i % 2;
    if (node[slot] != i) {
      evaluate(value[slot]);
      node[slot] = i;
    }
    return value[slot];
  }
};

/// Streams the block rows into w.abd (after its begin()) in the order of its two sweeps:
/// `add(i, half)` assembles block row i with the scratch of `half` and adds it, for i = 0 … k−1
/// (half 0) and i = M−1 … k (half 1), k = w.abd.middle(). With threads ≠ 1 (0: if the hardware
/// has two cores) the halves run on two threads at once, so `add` must then be safe to call
/// concurrently for different halves; the factorisation is the same bit for bit either way.
template <typename Scalar, typename AddBlockRow>
void addBlockRowsBySweep(const CollocationState<Scalar>& w, int threads, const AddBlockRow& add) {
  const int middle = w.abd.middle();
  const auto sweep = [&](long half) {
    if (half == 0)
      for (int i = 0; i < middle; ++i) add(i, 0);
    else
      for (int i = w.m - 1; i >= middle; --i) add(i, 1);
  };
  if (threads == 1 || (threads == 0 && std::thread::hardware_concurrency() < 2)) {
    sweep(0);
    sweep(1);
    return;
  }
  // A thread of its own rather than the library's pool (src/parallel-for.cpp): the headers are
  // usable without libkfb. Half 0's error wins if both fail, so the message is deterministic.
  std::exception_ptr failure;
  std::thread other([&] {
    try {
      sweep(1);
    } catch (...) {
      failure = std::current_exception();
    }
  });
  try {
    sweep(0);
  } catch (...) {
    other.join();
    throw;
  }
  other.join();
  if (failure) std::rethrow_exception(failure);
}

/// The vectors of one Newton iteration and its damping state.
template <typename Scalar>
struct NewtonIterate {
  using VectorXs = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  VectorXs r;          // the residual at z
  VectorXs delta;      // the Newton correction (or the simplified one, in a chord step)
  VectorXs z_trial;    // z + λΔ
  VectorXs r_trial;    // its residual
  VectorXs delta_bar;  // its simplified correction
  Scalar lambda = Scalar(1), theta = Scalar(0);  // damping factor, contraction ‖Δ̄‖/‖Δ‖
};

}  // namespace internal
}  // namespace kfb
/// \endcond

#endif  // KFB_BVP_COLLOCATION_STATE_HXX_
