// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_DATA_SAMPLE_SET_HXX_
#define KFB_DATA_SAMPLE_SET_HXX_

#include <set>
#include <string>

#include "kfb/errors.hpp"
#include "kfb/validation.hpp"

/// \cond INTERNAL
namespace kfb {

template <typename Scalar>
SampleSetTpl<Scalar> SampleSetTpl<Scalar>::empty(Eigen::Index input_dim, Eigen::Index output_dim) {
  if (input_dim < 1) internal::throwOutOfRange("input_dim", input_dim, "an integer >= 1");
  if (output_dim < 1) internal::throwOutOfRange("output_dim", output_dim, "an integer >= 1");
  SampleSetTpl s;
  s.x.resize(0, input_dim);
  s.y.resize(0, output_dim);
  s.time.resize(0);
  return s;
}

template <typename Scalar>
Eigen::Index SampleSetTpl<Scalar>::numTrajectories() const {
  return static_cast<Eigen::Index>(
      std::set<long long>(trajectory.begin(), trajectory.end()).size());
}

template <typename Scalar>
Eigen::Index SampleSetTpl<Scalar>::numTrajectoriesAmong(
    const std::vector<Eigen::Index>& rows) const {
  std::set<long long> ids;
  for (Eigen::Index r : rows) {
    if (r < 0 || r >= size())
      internal::throwOutOfRange("sample row", r, "in [0, " + std::to_string(size()) + ")");
    ids.insert(trajectory[static_cast<std::size_t>(r)]);
  }
  return static_cast<Eigen::Index>(ids.size());
}

template <typename Scalar>
void SampleSetTpl<Scalar>::appendTrajectory(long long id,
                                            const Eigen::Ref<const VectorXs>& times,
                                            const Eigen::Ref<const MatrixXs>& states,
                                            const Eigen::Ref<const MatrixXs>& values) {
  const Eigen::Index n = times.size();
  if (states.rows() != n || values.rows() != n)
    throw InvalidArgument("sample set: trajectory with " + std::to_string(n) + " times, " +
                          std::to_string(states.rows()) + " states and " +
                          std::to_string(values.rows()) + " values");
  if (states.cols() != inputDim() || values.cols() != outputDim())
    throw InvalidArgument("sample set: trajectory of dimensions " + std::to_string(states.cols()) +
                          " -> " + std::to_string(values.cols()) + ", expected " +
                          std::to_string(inputDim()) + " -> " + std::to_string(outputDim()));
  requireAllFinite("sample set: times", times);
  requireAllFinite("sample set: states", states);
  requireAllFinite("sample set: values", values);
  const Eigen::Index old = size();
  x.conservativeResize(old + n, Eigen::NoChange);
  y.conservativeResize(old + n, Eigen::NoChange);
  time.conservativeResize(old + n);
  x.bottomRows(n) = states;
  y.bottomRows(n) = values;
  time.tail(n) = times;
  trajectory.insert(trajectory.end(), static_cast<std::size_t>(n), id);
}

template <typename Scalar>
void SampleSetTpl<Scalar>::append(const SampleSetTpl& other) {
  other.validate();
  const Eigen::Index old = size();
  if (other.inputDim() != inputDim() || other.outputDim() != outputDim())
    throw InvalidArgument("sample set: cannot append samples of other dimensions");
  x.conservativeResize(old + other.size(), Eigen::NoChange);
  y.conservativeResize(old + other.size(), Eigen::NoChange);
  time.conservativeResize(old + other.size());
  x.bottomRows(other.size()) = other.x;
  y.bottomRows(other.size()) = other.y;
  time.tail(other.size()) = other.time;
  trajectory.insert(trajectory.end(), other.trajectory.begin(), other.trajectory.end());
}

template <typename Scalar>
SampleSetTpl<Scalar> SampleSetTpl<Scalar>::concatenate(const std::vector<SampleSetTpl>& parts,
                                                       Eigen::Index input_dim,
                                                       Eigen::Index output_dim) {
  SampleSetTpl out = empty(input_dim, output_dim);
  Eigen::Index rows = 0;
  for (const auto& part : parts) {
    if (part.size() == 0) continue;
    part.validate();
    if (part.inputDim() != input_dim || part.outputDim() != output_dim)
      throw InvalidArgument("sample set: cannot concatenate samples of other dimensions");
    rows += part.size();
  }
  out.x.resize(rows, input_dim);
  out.y.resize(rows, output_dim);
  out.time.resize(rows);
  out.trajectory.reserve(static_cast<std::size_t>(rows));
  Eigen::Index at = 0;
  for (const auto& part : parts) {
    if (part.size() == 0) continue;
    out.x.middleRows(at, part.size()) = part.x;
    out.y.middleRows(at, part.size()) = part.y;
    out.time.segment(at, part.size()) = part.time;
    out.trajectory.insert(out.trajectory.end(), part.trajectory.begin(), part.trajectory.end());
    at += part.size();
  }
  return out;
}

template <typename Scalar>
SampleSetTpl<Scalar> SampleSetTpl<Scalar>::rowsFrom(Eigen::Index first) const {
  if (first < 0 || first > size())
    throw InvalidArgument("sample set: rowsFrom(" + std::to_string(first) + ") outside 0 .. " +
                          std::to_string(size()));
  return rows(first, size() - first);
}

template <typename Scalar>
SampleSetTpl<Scalar> SampleSetTpl<Scalar>::rows(Eigen::Index first, Eigen::Index count) const {
  if (first < 0 || count < 0 || first + count > size())
    throw InvalidArgument("sample set: rows(" + std::to_string(first) + ", " +
                          std::to_string(count) + ") outside 0 .. " + std::to_string(size()));
  SampleSetTpl out;
  out.x = x.middleRows(first, count);
  out.y = y.middleRows(first, count);
  out.time = time.segment(first, count);
  out.trajectory.assign(trajectory.begin() + first, trajectory.begin() + first + count);
  return out;
}

template <typename Scalar>
void SampleSetTpl<Scalar>::validate() const {
  if (x.cols() < 1 || y.cols() < 1)
    throw InvalidArgument("sample set: input and output dimensions must be >= 1 (got " +
                          std::to_string(x.cols()) + " and " + std::to_string(y.cols()) + ")");
  if (y.rows() != x.rows() || time.size() != x.rows() ||
      static_cast<Eigen::Index>(trajectory.size()) != x.rows())
    throw InvalidArgument("sample set: " + std::to_string(x.rows()) + " states, " +
                          std::to_string(y.rows()) + " values, " + std::to_string(time.size()) +
                          " times and " + std::to_string(trajectory.size()) +
                          " trajectory ids; expected equal counts");
  requireAllFinite("sample set: states", x);
  requireAllFinite("sample set: values", y);
  requireAllFinite("sample set: times", time);
}

}  // namespace kfb
/// \endcond

#endif  // KFB_DATA_SAMPLE_SET_HXX_
