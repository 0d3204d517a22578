// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_DATA_SAMPLE_SET_HPP_
#define KFB_DATA_SAMPLE_SET_HPP_

#include <vector>

#include <Eigen/Core>

#include "kfb/data/fwd.hpp"
#include "kfb/macros.hpp"

namespace kfb {

/// \brief Training samples (x, y) for a surrogate — for the GST pipeline x is a state on an
/// optimal trajectory and y = p its costate (the value-function gradient) — with the
/// trajectory each sample comes from and its time along it.
///
/// Row i of `x` (N × d) and of `y` (N × q) is sample i; `trajectory[i]` is its trajectory id
/// (any integer; samples of one trajectory need not be contiguous) and `time[i]` its time.
template <typename Scalar_>
struct SampleSetTpl {
  using Scalar = Scalar_;
  using VectorXs = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using MatrixXs = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;

  MatrixXs x;
  MatrixXs y;
  std::vector<long long> trajectory;
  VectorXs time;

  /// \brief An empty set of samples R^d → R^q.
  static SampleSetTpl empty(Eigen::Index input_dim, Eigen::Index output_dim);

  Eigen::Index size() const { return x.rows(); }
  Eigen::Index inputDim() const { return x.cols(); }
  Eigen::Index outputDim() const { return y.cols(); }
  /// Number of distinct trajectory ids.
  Eigen::Index numTrajectories() const;
  /// \brief Distinct trajectory ids among the given rows (e.g. the centres VKOGA chose).
  Eigen::Index numTrajectoriesAmong(const std::vector<Eigen::Index>& rows) const;

  /// \brief Appends the samples of one trajectory (rows of x and y, times), all with id `id`.
  void appendTrajectory(long long id,
                        const Eigen::Ref<const VectorXs>& times,
                        const Eigen::Ref<const MatrixXs>& states,
                        const Eigen::Ref<const MatrixXs>& values);
  /// \brief Appends another set of the same dimensions.
  void append(const SampleSetTpl& other);
  /// \brief The sets one after the other (one allocation; append() in a loop would copy
  /// quadratically). Empty sets are skipped; all must have the given dimensions.
  static SampleSetTpl concatenate(const std::vector<SampleSetTpl>& parts,
                                  Eigen::Index input_dim,
                                  Eigen::Index output_dim);

  /// \brief Samples `first`, …, size() − 1 (what was appended after the first `first`).
  /// \throws InvalidArgument unless 0 ≤ first ≤ size()
  SampleSetTpl rowsFrom(Eigen::Index first) const;
  /// \brief Samples `first`, …, first + count − 1.
  /// \throws InvalidArgument unless 0 ≤ first, 0 ≤ count and first + count ≤ size()
  SampleSetTpl rows(Eigen::Index first, Eigen::Index count) const;

  /// \throws InvalidArgument for inconsistent sizes, d or q < 1, or non-finite entries.
  void validate() const;
};

}  // namespace kfb

#include "kfb/data/sample-set.hxx"

KFB_DECLARE_EXTERN_TEMPLATE_STRUCT(kfb::SampleSetTpl)

#endif  // KFB_DATA_SAMPLE_SET_HPP_
