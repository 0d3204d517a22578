// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_TRAINING_FULL_ORDER_PLANT_HPP_
#define KFB_TRAINING_FULL_ORDER_PLANT_HPP_

#include <string>

#include <Eigen/Core>

#include "kfb/ocp/descriptor-ocp.hpp"

namespace kfb {

/// \brief The full-order plant that the loops of a reduced problem run on: its problem and the
/// maps between the states, x = diag(T, …, T) z and z = diag(P, …, P) x with `blocks` copies of
/// the n × k basis T and the k × n projector P (2 for x = [q; q̇]), as for
/// ProjectedFeedbackLawTpl. The law acts on the projected state, so the loops meet what the law
/// will meet online.
struct FullOrderPlant {
  DescriptorOcpTpl<double> ocp;
  Eigen::MatrixXd basis, projector;
  int blocks = 2;
  /// \brief z = diag(P, …) x for the columns of `states`.
  Eigen::MatrixXd project(const Eigen::MatrixXd& states) const;
  /// \brief x = diag(T, …) z for the columns of `states`.
  Eigen::MatrixXd lift(const Eigen::MatrixXd& states) const;
  /// \throws InvalidArgument, the message starting with `what`, unless the basis and the
  /// projector in `blocks` blocks map the plant's N states onto `reduced_dim` and back.
  void requireMapsOnto(Eigen::Index reduced_dim, const std::string& what) const;
};

}  // namespace kfb

#endif  // KFB_TRAINING_FULL_ORDER_PLANT_HPP_
