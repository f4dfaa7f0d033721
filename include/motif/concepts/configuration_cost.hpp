// Plug-in point: features of one joint configuration (seed sec 4.3, the IK domain).
//
// Where a TrajectoryCost scores a whole rollout, a configuration cost scores a single joint
// vector q: the redundancy-resolution cost C(q) that null_space_ik descends (eq 4.8) and
// that inverse RL learns as C(q) = w . phi(q). A feature set is
//
//   struct MyFeatures {
//     static constexpr int compile_time_dof = 7;              // or Eigen::Dynamic
//     Index feature_count() const;                            // F
//     void features(const JointVector<7>& q,                  // dof entries
//                   Eigen::Ref<Eigen::VectorXd> phi) const;   // F entries
//   };
//
// and a DifferentiableConfigurationFeatures also writes the Jacobian d phi / d q:
//
//     void features(const JointVector<7>& q, Eigen::Ref<Eigen::VectorXd> phi,
//                   Eigen::Ref<Eigen::MatrixXd> jacobian) const;   // F x dof
//
// `feature_names()` (one name per feature) is optional and used for reports. Calls must be
// const and safe from several threads at once.
#pragma once

#include <Eigen/Core>
#include <concepts>

#include "motif/core/types.hpp"

namespace motif {

template <class F>
concept ConfigurationFeatures = requires(const F& f, const JointVector<F::compile_time_dof>& q,
                                         Eigen::Ref<Eigen::VectorXd> phi) {
  { F::compile_time_dof } -> std::convertible_to<int>;
  { f.feature_count() } -> std::convertible_to<Index>;
  f.features(q, phi);
};

template <class F>
concept DifferentiableConfigurationFeatures = ConfigurationFeatures<F> &&
    requires(const F& f, const JointVector<F::compile_time_dof>& q, Eigen::Ref<Eigen::VectorXd> phi,
             Eigen::Ref<Eigen::MatrixXd> jacobian) {
  f.features(q, phi, jacobian);
};

}  // namespace motif
