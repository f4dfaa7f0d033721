// Robot models that are not the WAM, for the RobotModel seam: a 3-link planar arm (a
// SerialChain) and a free-flying rigid body that is not a chain at all, plus the analytic
// distance fields the tests plan among. Each is the smallest conforming type of its kind.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <motif/concepts/robot_model.hpp>
#include <motif/core/check.hpp>
#include <motif/core/random.hpp>
#include <motif/robot/body.hpp>
#include <motif/robot/chain.hpp>
#include <string_view>
#include <vector>

namespace motif::test {

/// A configuration drawn uniformly from the middle `shrink` fraction of every joint's range.
template <int Dof>
JointVector<Dof> random_configuration(Xoshiro256& g, const SerialChain<Dof>& c, double shrink) {
  JointVector<Dof> q(c.dof());
  for (Index i = 0; i < c.dof(); ++i) {
    const double mid = 0.5 * (c.lower(i) + c.upper(i)), half = 0.5 * (c.upper(i) - c.lower(i));
    q(i) = mid + shrink * half * (2 * g.uniform() - 1);
  }
  return q;
}

/// Three revolute joints about z, links of 0.5 m along x, limits +-2.5 rad; a sphere of
/// radius 0.05 at the middle and end of every link.
inline SerialChain<3> planar_arm() {
  SerialChain<3> c;
  for (std::size_t i = 0; i < 3; ++i) {
    c.joints[i].before.translation = Eigen::Vector3d(i == 0 ? 0.0 : 0.5, 0, 0);
    c.links[i] = LinkInertia::from(1.0, Eigen::Vector3d(0.25, 0, 0), 0.001, 0.02, 0.02, 0, 0, 0);
  }
  c.lower = Eigen::Vector3d::Constant(-2.5);
  c.upper = Eigen::Vector3d::Constant(2.5);
  return c;
}
inline std::vector<BodySphere> planar_arm_spheres() {
  std::vector<BodySphere> s;
  for (Index link = 1; link <= 3; ++link)
    for (double x : {0.25, 0.5}) s.push_back({link, Eigen::Vector3d(x, 0, 0), 0.05});
  return s;
}

/// A free-flying rigid body with configuration (x, y, z, yaw): one link (the body), moved by
/// a translation and a rotation about the world z. Not a chain: its Jacobian has a constant
/// identity block, and its dynamics are m (a - g) for the position and I_z yaw'' for the yaw.
struct FreeFlyer {
  using Scalar = double;
  static constexpr int compile_time_dof = 4;
  struct Data {
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  };
  double mass = 2.0, yaw_inertia = 0.1;
  Eigen::Vector4d lower = Eigen::Vector4d(-5, -5, -5, -M_PI), upper = Eigen::Vector4d(5, 5, 5, M_PI);

  Index dof() const { return 4; }
  Index link_count() const { return 1; }
  Data make_data() const { return {}; }
  const Eigen::Vector4d& lower_limits() const { return lower; }
  const Eigen::Vector4d& upper_limits() const { return upper; }
  void validate(std::string_view where) const {
    detail::require_positive(where, "flyer.mass", mass);
    detail::require_positive(where, "flyer.yaw_inertia", yaw_inertia);
  }
};

template <class Q>
void forward_kinematics(const FreeFlyer&, const Eigen::MatrixBase<Q>& q, FreeFlyer::Data& d) {
  detail::require_size("FreeFlyer::forward_kinematics", "q", q.size(), 4);
  d.origin = q.template head<3>();
  d.rotation = Eigen::AngleAxisd(q(3), Eigen::Vector3d::UnitZ()).toRotationMatrix();
}
inline Eigen::Vector3d link_point(const FreeFlyer&, const FreeFlyer::Data& d, Index link, const Eigen::Vector3d& p) {
  return link == 0 ? p : Eigen::Vector3d(d.rotation * p + d.origin);
}
inline void point_jacobian(const FreeFlyer&, const FreeFlyer::Data& d, Index link, const Eigen::Vector3d& p,
                           Eigen::Matrix<double, 3, 4>& jac) {
  jac.setZero();
  if (link == 0) return;
  jac.leftCols<3>().setIdentity();
  jac.col(3) = Eigen::Vector3d::UnitZ().cross(p - d.origin);
}
inline Eigen::Isometry3d link_pose(const FreeFlyer&, const FreeFlyer::Data& d, Index link) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  if (link == 0) return t;
  t.linear() = d.rotation;
  t.translation() = d.origin;
  return t;
}
inline void jacobian(const FreeFlyer& f, const FreeFlyer::Data& d, Index link, const Eigen::Vector3d& p_in_link,
                     Eigen::Matrix<double, 6, 4>& jac) {
  jac.setZero();
  if (link == 0) return;
  Eigen::Matrix<double, 3, 4> jv;
  point_jacobian(f, d, link, link_point(f, d, link, p_in_link), jv);
  jac.topRows<3>() = jv;
  jac(5, 3) = 1.0;
}
template <class Q, class Qd, class Qdd, class Tau>
void inverse_dynamics(const FreeFlyer& f, const Eigen::MatrixBase<Q>&, const Eigen::MatrixBase<Qd>&,
                      const Eigen::MatrixBase<Qdd>& qdd, const Eigen::Vector3d& gravity, FreeFlyer::Data&,
                      Eigen::MatrixBase<Tau>& tau) {
  tau.template head<3>() = f.mass * (qdd.template head<3>() - gravity);
  tau(3) = f.yaw_inertia * qdd(3);
}

/// Three spheres on the flyer's body: a rod along its x axis.
inline std::vector<BodySphere> flyer_spheres() {
  return {
      {1, Eigen::Vector3d(-0.3, 0, 0), 0.1}, {1, Eigen::Vector3d(0, 0, 0), 0.1}, {1, Eigen::Vector3d(0.3, 0, 0), 0.1}};
}

/// The user's own analytic DistanceField: a ball obstacle.
struct BallField {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 0.2;
  double distance(const Eigen::Vector3d& p, Eigen::Vector3d* g) const {
    const Eigen::Vector3d d = p - center;
    const double n = d.norm();
    if (g) *g = n > 0.0 ? Eigen::Vector3d(d / n) : Eigen::Vector3d::UnitX();
    return n - radius;
  }
};

static_assert(RobotModel<FreeFlyer> && FrameModel<FreeFlyer> && DynamicsModel<FreeFlyer>);
static_assert(RobotModel<SerialChain<3>> && FrameModel<SerialChain<3>> && DynamicsModel<SerialChain<3>>);
static_assert(RobotModel<SerialChain<Eigen::Dynamic>>);

}  // namespace motif::test
