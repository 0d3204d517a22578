// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_BVP_BVP_SOLUTION_HPP_
#define KFB_BVP_BVP_SOLUTION_HPP_

#include <string>

#include <Eigen/Core>

#include "kfb/bvp/fwd.hpp"
#include "kfb/macros.hpp"

namespace kfb {

/// \brief Outcome of a BVP solve.
enum class BvpStatus {
  kConverged,     ///< Newton converged and the error estimate meets the tolerance
  kMaxNodes,      ///< the tolerance needs more mesh nodes than allowed
  kSingular,      ///< the Newton matrix is singular (ill-posed BVP or bad guess)
  kNotConverged,  ///< Newton did not converge on the current mesh (take a smaller continuation
                  ///< step)
};

/// \brief Human-readable name: "converged", "max_nodes", "singular", "not_converged".
const char* toString(BvpStatus status);

/// \brief Where a collocation solve's time went (wall seconds; summed over solves by +=).
struct CollocationTimes {
  double factorizations = 0;  ///< assembling and eliminating the Newton matrices
  double mesh = 0;   ///< error estimation, mesh adaptation, moving the solution onto new meshes
  double total = 0;  ///< the whole solve: the rest is residuals and Newton (back-)substitutions
  CollocationTimes& operator+=(const CollocationTimes& other) {
    factorizations += other.factorizations;
    mesh += other.mesh;
    total += other.total;
    return *this;
  }
};

/// \brief Solution of a BVP on a mesh, with its diagnostics and a C¹ piecewise-polynomial
/// interpolant, the Lobatto IIIA collocation polynomial: for the 3-stage formula the Hermite cubic
/// through y_i, y_{i+1} with slopes z'(t_i), z'(t_{i+1}); for the 4-stage formula the quartic that
/// also passes through the midpoint value `y_mid` (the cubic plus 16(y_mid − cubic(½))s²(1−s)²).
template <typename Scalar_>
struct BvpSolutionTpl {
  using Scalar = Scalar_;
  using VectorXs = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using MatrixXs = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;

  BvpStatus status = BvpStatus::kNotConverged;
  std::string message;      ///< diagnostics of a failure
  VectorXs t;               ///< mesh t_0 = 0 < … < t_M = T (size M+1)
  MatrixXs y;               ///< z(t_i), column i (n × (M+1))
  MatrixXs dy;              ///< z'(t_i) = 𝓜⁻¹G(t_i, z(t_i)) (n × (M+1))
  MatrixXs y_mid;           ///< 4-stage formula: z at the interval midpoints (n × M); else empty
  VectorXs error_estimate;  ///< per interval (size M), compared against rel_tol
  Scalar max_error_estimate = 0;
  int newton_iterations = 0;  ///< over all meshes
  int factorizations = 0;     ///< numeric LU factorisations of the Newton matrix
  int mesh_iterations = 0;    ///< meshes tried
  CollocationTimes times;     ///< of the solve that gave it

  bool converged() const { return status == BvpStatus::kConverged; }
  int numNodes() const { return static_cast<int>(t.size()); }
  int dim() const { return static_cast<int>(y.rows()); }

  /// \brief z(τ) from the interpolant; τ is clamped into [t_0, t_M]. \return (size n)
  VectorXs evaluate(Scalar tau) const;
  /// \brief z at many times (each column one time). \param[in] times (size k) \return n × k
  MatrixXs evaluate(const VectorXs& times) const;
  /// \brief z'(τ) from the interpolant.
  VectorXs evaluateDerivative(Scalar tau) const;
  /// \brief The solution on [t0, T] as one on [0, T − t0]: the same interpolant, shifted in time.
  /// The interval that holds t0 is cut there (its piece is again a polynomial of the same kind,
  /// so the interpolant is reproduced exactly); its diagnostics are kept. This is the warm start
  /// of the same problem over the time that remains (a receding plan).
  /// \param[in] t0 the new start, in [t_0, t_M) \throws InvalidArgument outside that range
  BvpSolutionTpl tailFrom(Scalar t0) const;

 private:
  Eigen::Index intervalOf(Scalar tau) const;
  VectorXs midpointBump(Eigen::Index i) const;  // y_mid − cubic(½) on interval i
};

}  // namespace kfb

#include "kfb/bvp/bvp-solution.hxx"
KFB_DECLARE_EXTERN_TEMPLATE_STRUCT(kfb::BvpSolutionTpl)

#endif  // KFB_BVP_BVP_SOLUTION_HPP_
