// Features of one joint configuration for redundancy resolution (seed sec 4.3.3), and the
// linear cost C(q) = w . phi(q) that null_space_ik descends and inverse RL learns.
//
// A feature set is a robot model plus blocks; forward kinematics runs once per call and every
// block reads the same robot data. The blocks of the seed's IK experiment:
//   JointLimitRamps      per joint and side, 0 at `width` from the limit, 1 at it (2 dof)
//   Manipulability       sqrt(det(J J')) of a frame's 6 x dof Jacobian (1)
//   LineDistance         distance of a link point to the line from a fixed point (the head)
//                        to another link point (the end effector): occlusion (1 each)
//   PointSigmoids        sigmoids of one world coordinate of a link point (the elbow) (n)
//   JointGaussians       Gaussians on a subset of joints around given centres (n)
// Every block writes its Jacobian analytically (tests compare with central differences).
// A block is any type with
//   Index count() const;
//   std::vector<std::string> names() const;
//   void evaluate(const Robot&, const Robot::Data&, const JointVector<Dof>& q,
//                 Eigen::Ref<Eigen::VectorXd> phi, Eigen::Ref<Eigen::MatrixXd>* jacobian) const;
// with the data filled by forward kinematics at q.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>
#include <vector>

#include "motif/concepts/configuration_cost.hpp"
#include "motif/concepts/robot_model.hpp"
#include "motif/core/check.hpp"
#include "motif/core/types.hpp"

namespace motif {

namespace detail {
template <class Robot>
using RobotJacobian = Eigen::Matrix<double, 6, Robot::compile_time_dof>;
template <class Robot>
using PointJacobian = Eigen::Matrix<double, 3, Robot::compile_time_dof>;
}  // namespace detail

/// Per joint i, features 2i (lower side) and 2i + 1 (upper side): 0 while the joint is more
/// than `width` from that limit, rising linearly to 1 at the limit (and held at 1 beyond).
/// An infinite limit gives a feature that is always 0.
class JointLimitRamps {
 public:
  explicit JointLimitRamps(double width = 0.3) : width_(width) {
    detail::require_positive("motif::JointLimitRamps", "width", width);
  }
  double width() const noexcept { return width_; }

  template <class Robot>
  Index count(const Robot& robot) const {
    return 2 * robot.dof();
  }
  template <class Robot>
  std::vector<std::string> names(const Robot& robot) const {
    std::vector<std::string> n;
    for (Index i = 0; i < robot.dof(); ++i) {
      n.push_back("joint_limit_lower[" + std::to_string(i) + "]");
      n.push_back("joint_limit_upper[" + std::to_string(i) + "]");
    }
    return n;
  }
  template <class Robot, class Q>
  void evaluate(const Robot& robot, const typename Robot::Data&, const Q& q, Eigen::Ref<Eigen::VectorXd> phi,
                Eigen::Ref<Eigen::MatrixXd>* jac) const {
    const auto lower = robot.lower_limits(), upper = robot.upper_limits();
    for (Index i = 0; i < robot.dof(); ++i) {
      ramp((lower(i) + width_ - q(i)) / width_, -1.0 / width_, phi(2 * i), jac, 2 * i, i);
      ramp((q(i) - upper(i) + width_) / width_, 1.0 / width_, phi(2 * i + 1), jac, 2 * i + 1, i);
    }
  }

 private:
  static void ramp(double s, double slope, double& out, Eigen::Ref<Eigen::MatrixXd>* jac, Index row, Index col) {
    if (!std::isfinite(s)) s = 0.0;  // an infinite limit is never near
    out = std::clamp(s, 0.0, 1.0);
    if (jac) (*jac)(row, col) = (s > 0.0 && s < 1.0) ? slope : 0.0;
  }
  double width_;
};

/// sqrt(det(J J')) for the 6 x dof geometric Jacobian of a point on `link` (Yoshikawa's
/// manipulability; 0 at a singularity). The gradient uses the Jacobian's derivative along a
/// serial chain (joint k before i: d J_i / d q_k = [w_k x v_i; w_k x w_i]; k at or after i:
/// [w_i x v_k; 0], with v, w a column's linear and angular rows): exact for chains whose
/// joints come in Jacobian column order, which is what FrameModel's jacobian() promises.
class Manipulability {
 public:
  Manipulability(Index link, const Eigen::Vector3d& point = Eigen::Vector3d::Zero()) : link_(link), point_(point) {
    detail::require_finite("motif::Manipulability", "point", point);
  }
  template <class Robot>
  Index count(const Robot&) const {
    return 1;
  }
  template <class Robot>
  std::vector<std::string> names(const Robot&) const {
    return {"manipulability"};
  }
  template <class Robot>
  void check(const Robot& robot) const {
    detail::require_in_range("motif::Manipulability", "link", static_cast<double>(link_), 1.0,
                             static_cast<double>(robot.link_count()));
  }
  template <class Robot, class Q>
  void evaluate(const Robot& robot, const typename Robot::Data& data, const Q&, Eigen::Ref<Eigen::VectorXd> phi,
                Eigen::Ref<Eigen::MatrixXd>* jac) const {
    const Index n = robot.dof();
    detail::RobotJacobian<Robot> j(6, n);
    jacobian(robot, data, link_, point_, j);
    const Eigen::Matrix<double, 6, 6> a = j * j.transpose();
    const Eigen::PartialPivLU<Eigen::Matrix<double, 6, 6>> lu(a);
    const double det = lu.determinant();
    const double m = det > 0.0 ? std::sqrt(det) : 0.0;
    phi(0) = m;
    if (!jac) return;
    jac->row(0).setZero();
    if (m == 0.0) return;
    // d m / d q_k = m tr(A^-1 J dJ_k') = m sum((A^-1 J) .* dJ_k).
    const Eigen::Matrix<double, 6, Robot::compile_time_dof> b = lu.solve(j);
    for (Index k = 0; k < n; ++k) {
      double s = 0.0;
      const Eigen::Vector3d vk = j.template block<3, 1>(0, k), wk = j.template block<3, 1>(3, k);
      for (Index i = 0; i < n; ++i) {
        const Eigen::Vector3d vi = j.template block<3, 1>(0, i), wi = j.template block<3, 1>(3, i);
        if (k < i) {
          s += b.template block<3, 1>(0, i).dot(wk.cross(vi)) + b.template block<3, 1>(3, i).dot(wk.cross(wi));
        } else {
          s += b.template block<3, 1>(0, i).dot(wi.cross(vk));
        }
      }
      (*jac)(0, k) = m * s;
    }
  }

 private:
  Index link_;
  Eigen::Vector3d point_;
};

/// A point fixed on a robot link (0: the base).
struct LinkPoint {
  Index link = 0;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
};

/// Distance of `body` to the line through the fixed world point `from` and the link point
/// `to`: for occlusion, the wrist or elbow (body) against the line from the head (from) to
/// the end effector (to). Gradient J_b' n - ((b - h).u / L) J_t' n, with u the line's unit
/// direction, L its length and n the unit perpendicular from the line to the body.
class LineDistance {
 public:
  LineDistance(std::string name, LinkPoint body, Eigen::Vector3d from, LinkPoint to)
      : name_(std::move(name)), body_(body), from_(from), to_(to) {
    detail::require_finite("motif::LineDistance", "body.point", body.point);
    detail::require_finite("motif::LineDistance", "from", from);
    detail::require_finite("motif::LineDistance", "to.point", to.point);
  }
  template <class Robot>
  Index count(const Robot&) const {
    return 1;
  }
  template <class Robot>
  std::vector<std::string> names(const Robot&) const {
    return {name_};
  }
  template <class Robot>
  void check(const Robot& robot) const {
    for (Index l : {body_.link, to_.link})
      detail::require_in_range("motif::LineDistance", "link", static_cast<double>(l), 0.0,
                               static_cast<double>(robot.link_count()));
  }
  template <class Robot, class Q>
  void evaluate(const Robot& robot, const typename Robot::Data& data, const Q&, Eigen::Ref<Eigen::VectorXd> phi,
                Eigen::Ref<Eigen::MatrixXd>* jac) const {
    const Eigen::Vector3d b = link_point(robot, data, body_.link, body_.point);
    const Eigen::Vector3d t = link_point(robot, data, to_.link, to_.point);
    const Eigen::Vector3d line = t - from_, r = b - from_;
    const double length = line.norm();
    const Eigen::Vector3d u = length > 0.0 ? Eigen::Vector3d(line / length) : Eigen::Vector3d::Zero();
    const double along = r.dot(u);
    const Eigen::Vector3d v = r - along * u;
    const double d = v.norm();
    phi(0) = d;
    if (!jac) return;
    jac->row(0).setZero();
    if (d == 0.0 || length == 0.0) return;  // on the line: not differentiable
    const Eigen::Vector3d n = v / d;
    detail::PointJacobian<Robot> jb(3, robot.dof()), jt(3, robot.dof());
    point_jacobian(robot, data, body_.link, b, jb);
    point_jacobian(robot, data, to_.link, t, jt);
    jac->row(0) = (jb.transpose() * n - (along / length) * (jt.transpose() * n)).transpose();
  }

 private:
  std::string name_;
  LinkPoint body_;
  Eigen::Vector3d from_;
  LinkPoint to_;
};

/// Sigmoids 1 / (1 + exp(-slope (x - c_j))) of world coordinate `axis` (0 x, 1 y, 2 z) of a
/// link point, one per centre c_j.
class PointSigmoids {
 public:
  PointSigmoids(std::string name, LinkPoint point, int axis, std::vector<double> centres, double slope)
      : name_(std::move(name)), point_(point), axis_(axis), centres_(std::move(centres)), slope_(slope) {
    constexpr std::string_view where = "motif::PointSigmoids";
    detail::require_finite(where, "point.point", point.point);
    detail::require_in_range(where, "axis", axis, 0, 2);
    if (centres_.empty()) detail::fail_argument(where, "centres", "is empty");
    for (double c : centres_)
      if (!std::isfinite(c)) detail::fail_argument(where, "centres", "must be finite");
    detail::require_positive(where, "slope", slope);
  }
  const std::vector<double>& centres() const noexcept { return centres_; }
  double slope() const noexcept { return slope_; }
  template <class Robot>
  Index count(const Robot&) const {
    return static_cast<Index>(centres_.size());
  }
  template <class Robot>
  std::vector<std::string> names(const Robot&) const {
    std::vector<std::string> n;
    for (std::size_t j = 0; j < centres_.size(); ++j) n.push_back(name_ + "[" + std::to_string(j) + "]");
    return n;
  }
  template <class Robot>
  void check(const Robot& robot) const {
    detail::require_in_range("motif::PointSigmoids", "point.link", static_cast<double>(point_.link), 0.0,
                             static_cast<double>(robot.link_count()));
  }
  template <class Robot, class Q>
  void evaluate(const Robot& robot, const typename Robot::Data& data, const Q&, Eigen::Ref<Eigen::VectorXd> phi,
                Eigen::Ref<Eigen::MatrixXd>* jac) const {
    const Eigen::Vector3d p = link_point(robot, data, point_.link, point_.point);
    detail::PointJacobian<Robot> jp(3, robot.dof());
    if (jac) point_jacobian(robot, data, point_.link, p, jp);
    for (std::size_t j = 0; j < centres_.size(); ++j) {
      const auto row = static_cast<Index>(j);
      const double s = 1.0 / (1.0 + std::exp(-slope_ * (p(axis_) - centres_[j])));
      phi(row) = s;
      if (jac) jac->row(row) = (slope_ * s * (1.0 - s)) * jp.row(axis_);
    }
  }

 private:
  std::string name_;
  LinkPoint point_;
  int axis_;
  std::vector<double> centres_;
  double slope_;
};

/// Gaussians exp(-|q_S - mu_j|^2 / (2 sigma^2)) on the joint subset S = {first, ..., first +
/// size - 1}, one per centre mu_j (a column of `centres`, size rows): the seed's stylistic
/// basis functions on the first four joints of every demonstration.
class JointGaussians {
 public:
  JointGaussians(Eigen::MatrixXd centres, double sigma, Index first = 0)
      : centres_(std::move(centres)), sigma_(sigma), first_(first) {
    constexpr std::string_view where = "motif::JointGaussians";
    if (centres_.size() == 0) detail::fail_argument(where, "centres", "is empty");
    detail::require_finite(where, "centres", centres_);
    detail::require_positive(where, "sigma", sigma);
    detail::require_at_least(where, "first", first, 0);
  }
  const Eigen::MatrixXd& centres() const noexcept { return centres_; }
  double sigma() const noexcept { return sigma_; }
  template <class Robot>
  Index count(const Robot&) const {
    return centres_.cols();
  }
  template <class Robot>
  std::vector<std::string> names(const Robot&) const {
    std::vector<std::string> n;
    for (Index j = 0; j < centres_.cols(); ++j) n.push_back("joint_gaussian[" + std::to_string(j) + "]");
    return n;
  }
  template <class Robot>
  void check(const Robot& robot) const {
    if (first_ + centres_.rows() > robot.dof())
      detail::fail_argument("motif::JointGaussians", "centres",
                            "has " + std::to_string(centres_.rows()) + " rows from joint " + std::to_string(first_) +
                                ", beyond the robot's " + std::to_string(robot.dof()) + " joints");
  }
  template <class Robot, class Q>
  void evaluate(const Robot&, const typename Robot::Data&, const Q& q, Eigen::Ref<Eigen::VectorXd> phi,
                Eigen::Ref<Eigen::MatrixXd>* jac) const {
    const Index m = centres_.rows();
    const double inv = 1.0 / (sigma_ * sigma_);
    for (Index j = 0; j < centres_.cols(); ++j) {
      const Eigen::VectorXd d = q.segment(first_, m) - centres_.col(j);
      const double g = std::exp(-0.5 * inv * d.squaredNorm());
      phi(j) = g;
      if (jac) {
        jac->row(j).setZero();
        jac->row(j).segment(first_, m) = (-g * inv) * d.transpose();
      }
    }
  }

 private:
  Eigen::MatrixXd centres_;
  double sigma_;
  Index first_;
};

/// A robot model and feature blocks: models DifferentiableConfigurationFeatures. Forward
/// kinematics runs once per call. The robot is copied; blocks are held by value.
template <RobotModel Robot, class... Blocks>
class ConfigurationFeatureSet {
 public:
  static constexpr int compile_time_dof = Robot::compile_time_dof;
  static constexpr std::string_view where = "motif::ConfigurationFeatureSet";

  ConfigurationFeatureSet(const Robot& robot, Blocks... blocks) : robot_(robot), blocks_(std::move(blocks)...) {
    validate_model(robot_, where);
    std::apply(
        [&](const auto&... b) {
          (
              [&] {
                if constexpr (requires { b.check(robot_); }) b.check(robot_);
              }(),
              ...);
        },
        blocks_);
  }

  const Robot& robot() const noexcept { return robot_; }
  template <std::size_t I>
  const auto& block() const noexcept {
    return std::get<I>(blocks_);
  }
  Index feature_count() const {
    return std::apply([&](const auto&... b) { return (Index{0} + ... + b.count(robot_)); }, blocks_);
  }
  std::vector<std::string> feature_names() const {
    std::vector<std::string> all;
    std::apply(
        [&](const auto&... b) {
          (
              [&] {
                for (auto& n : b.names(robot_)) all.push_back(std::move(n));
              }(),
              ...);
        },
        blocks_);
    return all;
  }

  void features(const JointVector<compile_time_dof>& q, Eigen::Ref<Eigen::VectorXd> phi) const { run(q, phi, nullptr); }
  void features(const JointVector<compile_time_dof>& q, Eigen::Ref<Eigen::VectorXd> phi,
                Eigen::Ref<Eigen::MatrixXd> jacobian) const {
    detail::require_size(where, "jacobian", jacobian.rows(), feature_count(), "rows");
    detail::require_size(where, "jacobian", jacobian.cols(), robot_.dof(), "columns");
    jacobian.setZero();  // blocks write only their non-zero entries
    run(q, phi, &jacobian);
  }

 private:
  void run(const JointVector<compile_time_dof>& q, Eigen::Ref<Eigen::VectorXd> phi,
           Eigen::Ref<Eigen::MatrixXd>* jac) const {
    detail::require_size(where, "q", q.size(), robot_.dof());
    detail::require_finite(where, "q", q);
    detail::require_size(where, "phi", phi.size(), feature_count());
    typename Robot::Data data = robot_.make_data();
    forward_kinematics(robot_, q, data);
    Index row = 0;
    std::apply(
        [&](const auto&... b) {
          (
              [&] {
                const Index n = b.count(robot_);
                if (jac) {
                  Eigen::Ref<Eigen::MatrixXd> rows = jac->middleRows(row, n);
                  b.evaluate(robot_, data, q, phi.segment(row, n), &rows);
                } else {
                  b.evaluate(robot_, data, q, phi.segment(row, n), nullptr);
                }
                row += n;
              }(),
              ...);
        },
        blocks_);
  }

  Robot robot_;
  std::tuple<Blocks...> blocks_;
};

/// C(q) = w . phi(q) over a feature set, with gradient J' w: the cost that null_space_ik
/// minimises and inverse RL fits (its weights are exactly the fit's).
template <ConfigurationFeatures Features>
class LinearConfigurationCost {
 public:
  static constexpr int compile_time_dof = Features::compile_time_dof;
  static constexpr std::string_view where = "motif::LinearConfigurationCost";

  LinearConfigurationCost(Features features, Eigen::VectorXd weights)
      : features_(std::move(features)), weights_(std::move(weights)) {
    check_weights(weights_);
  }
  const Features& features() const noexcept { return features_; }
  const Eigen::VectorXd& weights() const noexcept { return weights_; }
  void set_weights(const Eigen::VectorXd& w) {
    check_weights(w);
    weights_ = w;
  }

  double value(const JointVector<compile_time_dof>& q) const {
    Eigen::VectorXd phi(features_.feature_count());
    features_.features(q, phi);
    return weights_.dot(phi);
  }
  /// Returns C(q) and writes grad C (dof entries).
  double gradient(const JointVector<compile_time_dof>& q,
                  JointVector<compile_time_dof>& grad) const requires DifferentiableConfigurationFeatures<Features> {
    const Index f = features_.feature_count();
    Eigen::VectorXd phi(f);
    Eigen::MatrixXd jac(f, q.size());
    features_.features(q, phi, jac);
    grad = jac.transpose() * weights_;
    return weights_.dot(phi);
  }

 private:
  void check_weights(const Eigen::VectorXd& w) const {
    detail::require_size(where, "weights", w.size(), features_.feature_count());
    detail::require_finite(where, "weights", w);
  }
  Features features_;
  Eigen::VectorXd weights_;
};

}  // namespace motif
