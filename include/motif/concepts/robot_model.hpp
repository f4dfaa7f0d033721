// Plug-in point: a robot model (DESIGN.md "Plug-in points"), in the model/data style: a
// read-only model and a caller-owned data object that forward kinematics fills, so that one
// model serves many threads, each with its own data.
//
//   struct MyRobot {
//     using Scalar = double;
//     using Data = MyData;                     // filled by forward_kinematics
//     static constexpr int compile_time_dof = 4;   // or Eigen::Dynamic
//     Index dof() const;                       // number of joints (= compile_time_dof if fixed)
//     Index link_count() const;                // links 1 .. link_count(); link 0 is the base
//     Data make_data() const;
//     JointVector<4> lower_limits() const;     // may be -inf / +inf
//     JointVector<4> upper_limits() const;
//   };
//   // Free functions found by argument-dependent lookup, in motif's argument order:
//   // model; what the call reads; the data it fills; its outputs.
//   void forward_kinematics(const MyRobot&, const JointVector<4>& q, MyData& data);
//   Eigen::Vector3d link_point(const MyRobot&, const MyData&, Index link, const Eigen::Vector3d& p_in_link);
//   void point_jacobian(const MyRobot&, const MyData&, Index link, const Eigen::Vector3d& p_world,
//                       Eigen::Matrix<double, 3, 4>& jac);   // d p_world / dq, p moving with `link`
//
// That is all the obstacle cost (eq 3.30) needs: body spheres are (link, centre, radius)
// triples placed by link_point and differentiated by point_jacobian. A model may also offer
// add_point_jacobian_transpose(model, data, link, p_world, g, out) (out += J' g without
// forming J), which the obstacle gradient then uses, and
// sphere_centers(model, spheres, x, centers) (every body sphere's world centre at every
// column of a trajectory at once, (3 S) x T), which the obstacle value and clearance test
// then use; SerialChain has both (the second runs several columns per SIMD pass).
// Refinements:
// - FrameModel adds link_pose(model, data, link, offset) -> Eigen::Isometry3d and the 6 x dof
//   geometric jacobian(model, data, link, point_in_link, jac) (task constraints, IK);
// - DynamicsModel adds inverse_dynamics(model, q, qd, qdd, gravity, data, tau) (torque cost).
// A model may have `void validate(std::string_view where) const`, throwing
// std::invalid_argument; algorithms call it once at their entry (validate_model).
//
// motif::SerialChain<Dof> (robot/chain.hpp) models all three. tests/test_robot_models.cpp has
// a free-flying body that is not a chain.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <concepts>
#include <string_view>

#include "motif/core/types.hpp"

namespace motif {

template <class M>
concept RobotModel = requires {
  typename M::Scalar;
  typename M::Data;
  { M::compile_time_dof } -> std::convertible_to<int>;
}
&&requires(const M& m, typename M::Data& d, const typename M::Data& cd,
           const JointVector<M::compile_time_dof, typename M::Scalar>& q, Index link,
           const Eigen::Matrix<typename M::Scalar, 3, 1>& p,
           Eigen::Matrix<typename M::Scalar, 3, M::compile_time_dof>& jac) {
  { m.dof() } -> std::convertible_to<Index>;
  { m.link_count() } -> std::convertible_to<Index>;
  { m.make_data() } -> std::same_as<typename M::Data>;
  { m.lower_limits() } -> std::convertible_to<JointVector<M::compile_time_dof, typename M::Scalar>>;
  { m.upper_limits() } -> std::convertible_to<JointVector<M::compile_time_dof, typename M::Scalar>>;
  forward_kinematics(m, q, d);
  { link_point(m, cd, link, p) } -> std::convertible_to<Eigen::Matrix<typename M::Scalar, 3, 1>>;
  point_jacobian(m, cd, link, p, jac);
};

template <class M>
concept FrameModel = RobotModel<M> &&
    requires(const M& m, const typename M::Data& cd, Index link, const Eigen::Matrix<typename M::Scalar, 3, 1>& p,
             Eigen::Matrix<typename M::Scalar, 6, M::compile_time_dof>& jac6) {
  { link_pose(m, cd, link) } -> std::convertible_to<Eigen::Transform<typename M::Scalar, 3, Eigen::Isometry>>;
  jacobian(m, cd, link, p, jac6);
};

template <class M>
concept DynamicsModel = RobotModel<M> &&
    requires(const M& m, typename M::Data& d, const JointVector<M::compile_time_dof, typename M::Scalar>& q,
             const Eigen::Matrix<typename M::Scalar, 3, 1>& gravity,
             JointVector<M::compile_time_dof, typename M::Scalar>& tau) {
  inverse_dynamics(m, q, q, q, gravity, d, tau);
};

namespace detail {
/// static_asserts that name the first missing member of a RobotModel (or DynamicsModel),
/// for a short message at an algorithm's entry instead of a long substitution failure.
template <class M>
constexpr bool explain_robot_model() {
  static_assert(
      requires { typename M::Scalar; }, "motif::RobotModel: the model needs `using Scalar = double;`");
  static_assert(
      requires { typename M::Data; },
      "motif::RobotModel: the model needs `using Data = ...;` (what forward_kinematics fills)");
  static_assert(
      requires { M::compile_time_dof; },
      "motif::RobotModel: the model needs `static constexpr int compile_time_dof` (or Eigen::Dynamic)");
  static_assert(
      requires(const M& m) {
        m.dof();
        m.link_count();
      },
      "motif::RobotModel: the model needs `Index dof() const` and `Index link_count() const`");
  static_assert(
      requires(const M& m) {
        { m.make_data() } -> std::same_as<typename M::Data>;
      },
      "motif::RobotModel: the model needs `Data make_data() const`");
  static_assert(
      requires(const M& m) {
        m.lower_limits();
        m.upper_limits();
      },
      "motif::RobotModel: the model needs `lower_limits()` and `upper_limits()` (joint vectors)");
  static_assert(
      requires(const M& m, typename M::Data& d, const JointVector<M::compile_time_dof, typename M::Scalar>& q) {
        forward_kinematics(m, q, d);
      },
      "motif::RobotModel: needs a free function `forward_kinematics(const Model&, const JointVector& q, Data&)`");
  static_assert(
      requires(const M& m, const typename M::Data& d, Index l, const Eigen::Matrix<typename M::Scalar, 3, 1>& p) {
        link_point(m, d, l, p);
      },
      "motif::RobotModel: needs a free function `Vector3 link_point(const Model&, const Data&, Index link, const "
      "Vector3& p)`");
  static_assert(RobotModel<M>,
                "motif::RobotModel: needs a free function `point_jacobian(const Model&, const Data&, Index link, const "
                "Vector3& p_world, Eigen::Matrix<Scalar, 3, Dof>& jac)`");
  return true;
}
template <class M>
constexpr bool explain_dynamics_model() {
  static_assert(explain_robot_model<M>());
  static_assert(
      DynamicsModel<M>,
      "motif::DynamicsModel: needs a free function `inverse_dynamics(const Model&, q, qd, qdd, const Vector3& "
      "gravity, Data&, JointVector& tau)`");
  return true;
}
}  // namespace detail

/// Checks a model once at an algorithm's entry (its own validate(), if it has one).
template <RobotModel M>
void validate_model(const M& model, std::string_view where) {
  if constexpr (requires { model.validate(where); }) model.validate(where);
}

}  // namespace motif
