// A serial chain of revolute and prismatic joints on a fixed base, with a compile-time number
// of joints (or Eigen::Dynamic) and any scalar type (double by default; float; autodiff types
// to differentiate through it): forward kinematics of every link frame, geometric Jacobians,
// inverse dynamics by the recursive Newton-Euler algorithm and the joint-space mass matrix
// (seed sec 3.4: the WAM's obstacle and torque costs stand on these). SerialChain models
// motif::RobotModel (concepts/robot_model.hpp).
//
// Joint i moves link i relative to link i-1 (link 0 is the base, placed by `base` in the world)
// by
//   T(i-1 -> i) = before_i * Rot(axis_i, q_i) * after_i      (revolute)
//   T(i-1 -> i) = before_i * Trans(axis_i q_i) * after_i     (prismatic),
// which holds both conventions: standard DH (before = I, axis = z, after = Tz(d) Tx(a) Rx(alpha))
// and URDF (before = the joint origin, after = I). Link i's inertia is given in frame i.
//
// Argument order of every robot function: the model; then what the call reads (q, qd, qdd,
// gravity; or the data that forward_kinematics filled, then a link and a point); then the
// data object it fills or uses as scratch; then its outputs.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "motif/core/check.hpp"
#include "motif/core/config.hpp"
#include "motif/core/types.hpp"

namespace motif {

/// std::array for a fixed count, std::vector for Eigen::Dynamic.
template <class T, int N>
using FixedOrDynamicArray = std::conditional_t<N == Eigen::Dynamic, std::vector<T>, std::array<T, N>>;

template <class Scalar>
using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
template <class Scalar>
using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;

/// A rotation and a translation. The `Basic...` types take the scalar (double by default;
/// float, or an automatic-differentiation type to differentiate through the kinematics).
template <class Scalar = double>
struct BasicRigidTransform {
  Matrix3<Scalar> rotation = Matrix3<Scalar>::Identity();
  Vector3<Scalar> translation = Vector3<Scalar>::Zero();

  static BasicRigidTransform dh(Scalar a, Scalar alpha, Scalar d) {
    // Tz(d) Tx(a) Rx(alpha): the fixed part of a standard DH link.
    using std::cos;
    using std::sin;
    BasicRigidTransform t;
    const Scalar ca = cos(alpha), sa = sin(alpha);
    t.rotation << Scalar(1), Scalar(0), Scalar(0), Scalar(0), ca, -sa, Scalar(0), sa, ca;
    t.translation = Vector3<Scalar>(a, Scalar(0), d);
    return t;
  }
  template <class T>
  BasicRigidTransform<T> cast() const {
    return {rotation.template cast<T>(), translation.template cast<T>()};
  }
};
using RigidTransform = BasicRigidTransform<double>;

enum class JointType { Revolute, Prismatic };

template <class Scalar = double>
struct BasicJoint {
  BasicRigidTransform<Scalar> before;               ///< parent link frame -> joint frame
  Vector3<Scalar> axis = Vector3<Scalar>::UnitZ();  ///< unit axis in the joint frame
  BasicRigidTransform<Scalar> after;                ///< moved joint frame -> link frame
  JointType type = JointType::Revolute;
  template <class T>
  BasicJoint<T> cast() const {
    return {before.template cast<T>(), axis.template cast<T>(), after.template cast<T>(), type};
  }
};
using Joint = BasicJoint<double>;

/// Mass, centre of mass and rotational inertia about the centre of mass, in the link frame.
template <class Scalar = double>
struct BasicLinkInertia {
  Scalar mass = Scalar(0);
  Vector3<Scalar> com = Vector3<Scalar>::Zero();
  Matrix3<Scalar> inertia = Matrix3<Scalar>::Zero();

  static BasicLinkInertia from(Scalar m, const Vector3<Scalar>& c, Scalar ixx, Scalar iyy, Scalar izz, Scalar ixy,
                               Scalar ixz, Scalar iyz) {
    BasicLinkInertia l;
    l.mass = m;
    l.com = c;
    l.inertia << ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz;
    return l;
  }
  template <class T>
  BasicLinkInertia<T> cast() const {
    return {T(mass), com.template cast<T>(), inertia.template cast<T>()};
  }
};
using LinkInertia = BasicLinkInertia<double>;

template <int Dof, class Scalar>
struct ChainData;

namespace detail {
template <class Scalar>
double value_of(const Scalar& s) {
  if constexpr (std::is_arithmetic_v<Scalar>)
    return static_cast<double>(s);
  else
    return static_cast<double>(s.value());
}
template <int Dof, class Scalar>
JointVector<Dof, Scalar> unlimited(Scalar sign) {
  if constexpr (Dof == Eigen::Dynamic)
    return {};
  else
    return JointVector<Dof, Scalar>::Constant(sign * Scalar(std::numeric_limits<double>::infinity()));
}
}  // namespace detail

/// A serial chain: Dof joints (or Eigen::Dynamic), numbers of type Scalar. An aggregate that
/// algorithms check once at their entry with validate(); the kernels (forward_kinematics,
/// jacobian, inverse_dynamics) then trust it.
template <int Dof, class ScalarType = double>
struct SerialChain {
  using Scalar = ScalarType;
  using scalar_type = Scalar;
  using Data = ChainData<Dof, Scalar>;
  static constexpr int compile_time_dof = Dof;
  FixedOrDynamicArray<BasicJoint<Scalar>, Dof> joints{};
  FixedOrDynamicArray<BasicLinkInertia<Scalar>, Dof> links{};
  /// Joint position limits (rad or m); unlimited by default for a fixed Dof, empty (and so
  /// rejected by validate) for a dynamic one.
  JointVector<Dof, Scalar> lower = detail::unlimited<Dof, Scalar>(Scalar(-1));
  JointVector<Dof, Scalar> upper = detail::unlimited<Dof, Scalar>(Scalar(1));
  BasicRigidTransform<Scalar> base;  ///< the base (link 0) frame in the world

  Index dof() const noexcept { return static_cast<Index>(joints.size()); }
  Index link_count() const noexcept { return dof(); }
  const JointVector<Dof, Scalar>& lower_limits() const noexcept { return lower; }
  const JointVector<Dof, Scalar>& upper_limits() const noexcept { return upper; }
  Data make_data() const { return Data(dof()); }

  /// Throws std::invalid_argument (naming `where` and the part) unless the chain is
  /// consistent: one inertia per joint, limits of the right size with lower <= upper (NaN
  /// rejected, infinite allowed), unit joint axes, rotations orthonormal, finite transforms,
  /// non-negative masses, finite inertias.
  void validate(std::string_view where) const {
    using detail::value_of;
    if (joints.empty()) detail::fail_argument(where, "chain.joints", "is empty");
    detail::require_size(where, "chain.links", static_cast<Index>(links.size()), dof());
    detail::require_size(where, "chain.lower", lower.size(), dof());
    detail::require_size(where, "chain.upper", upper.size(), dof());
    auto frame_ok = [](const BasicRigidTransform<Scalar>& t) {
      Eigen::Matrix3d r;
      Eigen::Vector3d p;
      for (int i = 0; i < 3; ++i) {
        p(i) = value_of(t.translation(i));
        for (int j = 0; j < 3; ++j) r(i, j) = value_of(t.rotation(i, j));
      }
      return p.allFinite() && r.allFinite() && (r.transpose() * r - Eigen::Matrix3d::Identity()).norm() < 1e-6 &&
             r.determinant() > 0.0;
    };
    if (!frame_ok(base)) detail::fail_argument(where, "chain.base", "must be a finite rigid transform");
    for (Index i = 0; i < dof(); ++i) {
      const auto k = static_cast<std::size_t>(i);
      const std::string at = "[" + detail::describe(i) + "]";
      const BasicJoint<Scalar>& j = joints[k];
      const Eigen::Vector3d axis(value_of(j.axis.x()), value_of(j.axis.y()), value_of(j.axis.z()));
      if (!axis.allFinite() || std::abs(axis.norm() - 1.0) > 1e-9)
        detail::fail_argument(where, "chain.joints" + at + ".axis",
                              "must be a finite unit vector, got norm " + detail::describe(axis.norm()));
      if (!frame_ok(j.before))
        detail::fail_argument(where, "chain.joints" + at + ".before", "must be a finite rigid transform");
      if (!frame_ok(j.after))
        detail::fail_argument(where, "chain.joints" + at + ".after", "must be a finite rigid transform");
      const BasicLinkInertia<Scalar>& l = links[k];
      detail::require_non_negative(where, "chain.links" + at + ".mass", value_of(l.mass));
      for (int a = 0; a < 3; ++a) {
        if (!std::isfinite(value_of(l.com(a))))
          detail::fail_argument(where, "chain.links" + at + ".com", "must be finite");
        for (int b = 0; b < 3; ++b)
          if (!std::isfinite(value_of(l.inertia(a, b))))
            detail::fail_argument(where, "chain.links" + at + ".inertia", "must be finite");
      }
      const double lo = value_of(lower(i)), hi = value_of(upper(i));
      if (std::isnan(lo) || std::isnan(hi) || lo > hi)
        detail::fail_argument(where, "chain.lower" + at,
                              "must not be NaN nor above chain.upper" + at + ", got [" + detail::describe(lo) + ", " +
                                  detail::describe(hi) + "]");
    }
  }

  /// The same chain in another scalar type (e.g. an autodiff type).
  template <class T>
  SerialChain<Dof, T> cast() const {
    SerialChain<Dof, T> c;
    if constexpr (Dof == Eigen::Dynamic) {
      c.joints.resize(joints.size());
      c.links.resize(links.size());
    }
    for (std::size_t i = 0; i < joints.size(); ++i) {
      c.joints[i] = joints[i].template cast<T>();
      c.links[i] = links[i].template cast<T>();
    }
    c.lower = lower.template cast<T>();
    c.upper = upper.template cast<T>();
    c.base = base.template cast<T>();
    return c;
  }
};

/// The same chain with a runtime number of joints (for code that is not templated on Dof).
template <int Dof, class Scalar>
SerialChain<Eigen::Dynamic, Scalar> dynamic_chain(const SerialChain<Dof, Scalar>& chain) {
  SerialChain<Eigen::Dynamic, Scalar> d;
  d.joints.assign(chain.joints.begin(), chain.joints.end());
  d.links.assign(chain.links.begin(), chain.links.end());
  d.lower = chain.lower;
  d.upper = chain.upper;
  d.base = chain.base;
  return d;
}

/// Caller-owned results of forward kinematics: for every link i (1-based as in DH, stored at
/// i - 1) its world rotation and origin, and the world axis and a point on the axis of joint i.
template <int Dof, class Scalar = double>
struct ChainData {
  BasicRigidTransform<Scalar> base;  ///< the chain's base frame, copied by forward kinematics
  FixedOrDynamicArray<Matrix3<Scalar>, Dof> rotation{};
  FixedOrDynamicArray<Vector3<Scalar>, Dof> origin{};
  /// Per joint, its unit twist in world coordinates: angular part w (rows 0-2; the axis, zero
  /// for a prismatic joint) and the velocity v it gives the world origin (rows 3-5; joint
  /// point x axis, or the axis). A point p moves at w x p + v per unit joint rate, so every
  /// Jacobian is read from here with no branch on the joint type.
  Eigen::Matrix<Scalar, 6, Dof> twist = Eigen::Matrix<Scalar, 6, Dof>::Zero(6, Dof == Eigen::Dynamic ? 0 : Dof);
  // Link-frame quantities of the last inverse-dynamics call (workspace).
  FixedOrDynamicArray<Matrix3<Scalar>, Dof> relative_rotation{};
  FixedOrDynamicArray<Vector3<Scalar>, Dof> force{}, moment{};             ///< per link, about its origin
  FixedOrDynamicArray<Vector3<Scalar>, Dof> local_axis{}, local_offset{};  ///< axis, joint -> origin in link i

  ChainData() = default;
  explicit ChainData(Index dof) { resize(dof); }
  void resize(Index dof) {
    if constexpr (Dof == Eigen::Dynamic) {
      const auto n = static_cast<std::size_t>(dof);
      for (auto* v : {&origin, &force, &moment, &local_axis, &local_offset}) v->resize(n);
      rotation.resize(n);
      relative_rotation.resize(n);
      twist.setZero(6, dof);
    } else {
      (void)dof;
    }
  }
};

namespace detail {

template <class Scalar>
Matrix3<Scalar> axis_rotation(const Vector3<Scalar>& u, const Scalar& q) {
  // Rodrigues: I cos q + sin q [u]x + (1 - cos q) u u'.
  using std::cos;
  using std::sin;
  const Scalar c = cos(q), s = sin(q), v = Scalar(1) - c;
  Matrix3<Scalar> r;
  r << c + u.x() * u.x() * v, u.x() * u.y() * v - u.z() * s, u.x() * u.z() * v + u.y() * s,
      u.y() * u.x() * v + u.z() * s, c + u.y() * u.y() * v, u.y() * u.z() * v - u.x() * s,
      u.z() * u.x() * v - u.y() * s, u.z() * u.y() * v + u.x() * s, c + u.z() * u.z() * v;
  return r;
}

// sin and cos together, inline: reduction by multiples of pi/2 (three-part Cody-Waite,
// exact for |q| < 1e5) and the minimax kernels of fdlibm on [-pi/4, pi/4] (error below one
// ulp). Independent of libm, so that the joints' evaluations overlap in the pipeline.
// The part shared by a double and by lanes of doubles (robot/lane_kinematics.hpp): t =
// q 2/pi + 1.5 2^52, whose low mantissa bits hold the quadrant k, and the sine and cosine
// of the reduced argument q - k pi/2.
inline constexpr double sin_cos_round = 6755399441055744.0;  // 1.5 * 2^52: round to nearest, SSE2 only
inline constexpr double sin_cos_range = 1e5;                 // beyond it, libm
template <class T>
MOTIF_ALWAYS_INLINE void sin_cos_reduced(const T& q, T& t, T& sr, T& cr) noexcept {
  constexpr double two_over_pi = 0.63661977236758134308;
  constexpr double p1 = 1.5707963267341256e+00, p2 = 6.0771005065061922e-11, p3 = 2.0222662487959506e-21;
  t = q * two_over_pi + sin_cos_round;
  const T k = t - sin_cos_round;
  const T r = ((q - k * p1) - k * p2) - k * p3;
  const T z = r * r, z2 = z * z;
  // Even and odd halves of each polynomial in z^2 (Estrin) shorten the dependency chain.
  const T sp = (-1.66666666666666324348e-01 + z * 8.33333333332248946124e-03) +
               z2 * ((-1.98412698298579493134e-04 + z * 2.75573137070700676789e-06) +
                     z2 * (-2.50507602534068634195e-08 + z * 1.58969099521155010221e-10));
  const T cp = (4.16666666666666019037e-02 + z * -1.38888888888741095749e-03) +
               z2 * ((2.48015872894767294178e-05 + z * -2.75573143513906633035e-07) +
                     z2 * (2.08757232129817482790e-09 + z * -1.13596475577881948265e-11));
  sr = r + r * z * sp;
  cr = (1.0 - 0.5 * z) + z2 * cp;
}

MOTIF_ALWAYS_INLINE void sin_cos(double q, double& s, double& c) noexcept {
  if (!(std::abs(q) < sin_cos_range)) [[unlikely]] {  // rare: leave it to libm
    s = std::sin(q);
    c = std::cos(q);
    return;
  }
  double t, sr, cr;
  sin_cos_reduced(q, t, sr, cr);
  switch (static_cast<long long>(t - sin_cos_round) & 3) {
    case 0:
      s = sr;
      c = cr;
      break;
    case 1:
      s = cr;
      c = -sr;
      break;
    case 2:
      s = -sr;
      c = -cr;
      break;
    default:
      s = -cr;
      c = sr;
  }
}

template <class Scalar>
MOTIF_ALWAYS_INLINE void sin_cos(const Scalar& q, Scalar& s, Scalar& c) {
  using std::cos;
  using std::sin;
  s = sin(q);
  c = cos(q);
}

// The joint-shape tests of the kernels (is `before` the identity, is the axis z), which run
// for every joint of every call. For doubles one integer comparison of the bits instead of
// a branch per entry (10-15% of forward kinematics on the WAM); the answer differs from
// entry-wise == only for entries -0.0, which then take the general product: the same values.
template <class Scalar, int Rows, int Cols>
MOTIF_ALWAYS_INLINE bool exactly(const Eigen::Matrix<Scalar, Rows, Cols>& m,
                                 const Eigen::Matrix<Scalar, Rows, Cols>& ref) {
  if constexpr (std::is_same_v<Scalar, double>) {
    std::uint64_t differ = 0;
    for (int i = 0; i < Rows * Cols; ++i) {
      std::uint64_t a = 0, b = 0;
      std::memcpy(&a, m.data() + i, sizeof a);
      std::memcpy(&b, ref.data() + i, sizeof b);
      differ |= a ^ b;
    }
    return differ == 0;
  } else {
    return (m.array() == ref.array()).all();
  }
}
template <class Scalar>
MOTIF_ALWAYS_INLINE bool is_identity(const Matrix3<Scalar>& m) {
  return exactly<Scalar, 3, 3>(m, Matrix3<Scalar>::Identity());
}
template <class Scalar>
MOTIF_ALWAYS_INLINE bool is_unit_z(const Vector3<Scalar>& v) {
  return exactly<Scalar, 3, 1>(v, Vector3<Scalar>::UnitZ());
}

// Rotation of link i relative to link i-1: R_before Rot(axis, q) R_after. The DH case
// (no `before` rotation, axis z) is a mix of two rows of R_after.
template <class Scalar>
MOTIF_ALWAYS_INLINE void relative_rotation(const BasicJoint<Scalar>& j, const Scalar& q, Matrix3<Scalar>& rel) {
  const Matrix3<Scalar>& ra = j.after.rotation;
  if (j.type == JointType::Prismatic) {
    rel = ra;
  } else if (is_unit_z(j.axis)) {
    Scalar c, s;
    sin_cos(q, s, c);
    rel.row(0) = c * ra.row(0) - s * ra.row(1);
    rel.row(1) = s * ra.row(0) + c * ra.row(1);
    rel.row(2) = ra.row(2);
  } else {
    rel.noalias() = axis_rotation(j.axis, q) * ra;
  }
  if (!is_identity(j.before.rotation)) rel = (j.before.rotation * rel).eval();
}

// R' v written out: Eigen leaves this 3 x 3 product as an out-of-line call here.
template <class Scalar>
MOTIF_ALWAYS_INLINE Vector3<Scalar> transpose_times(const Matrix3<Scalar>& r, const Vector3<Scalar>& v) {
  return {r.col(0).dot(v), r.col(1).dot(v), r.col(2).dot(v)};
}

// R v in the order Eigen 3.4 evaluates a 3 x 3 by 3 product of doubles with SSE2: rows 0
// and 1 as one packet, (r0 v0 + r1 v1) + r2 v2, and row 2 as a reduction, r0 v0 + (r1 v1 +
// r2 v2). Written out, forward kinematics and link_point keep the bits of every result
// recorded so far whatever Eigen's vectorisation, and the lane kernel mirrors it
// (robot/lane_kinematics.hpp).
template <class Scalar>
MOTIF_ALWAYS_INLINE Vector3<Scalar> rotate(const Matrix3<Scalar>& r, const Vector3<Scalar>& v) {
  return {(r(0, 0) * v(0) + r(0, 1) * v(1)) + r(0, 2) * v(2), (r(1, 0) * v(0) + r(1, 1) * v(1)) + r(1, 2) * v(2),
          r(2, 0) * v(0) + (r(2, 1) * v(1) + r(2, 2) * v(2))};
}

// R v written out, for the same reason as transpose_times.
template <class Scalar>
MOTIF_ALWAYS_INLINE Vector3<Scalar> times(const Matrix3<Scalar>& r, const Vector3<Scalar>& v) {
  return {r(0, 0) * v(0) + r(0, 1) * v(1) + r(0, 2) * v(2), r(1, 0) * v(0) + r(1, 1) * v(1) + r(1, 2) * v(2),
          r(2, 0) * v(0) + r(2, 1) * v(1) + r(2, 2) * v(2)};
}

// Values must be finite; for scalar types that are not floating point (autodiff) the check
// runs on their values.
template <class Derived>
void require_finite_values(std::string_view where, std::string_view what, const Eigen::MatrixBase<Derived>& v) {
  using Scalar = typename Derived::Scalar;
  if constexpr (std::is_floating_point_v<Scalar>) {
    require_finite(where, what, v);
  } else {
    Eigen::Matrix<double, Derived::RowsAtCompileTime, Derived::ColsAtCompileTime> values(v.rows(), v.cols());
    for (Index c = 0; c < v.cols(); ++c)
      for (Index r = 0; r < v.rows(); ++r) values(r, c) = static_cast<double>(v(r, c).value());
    require_finite(where, what, values);
  }
}

template <int Dof, class Scalar, class Derived>
void check_configuration(std::string_view where, std::string_view what, const SerialChain<Dof, Scalar>& chain,
                         const Eigen::MatrixBase<Derived>& q) {
  static_assert(std::is_same_v<typename Derived::Scalar, Scalar>, "joint values must have the chain's scalar type");
  require_size(where, what, q.size(), chain.dof());
  require_finite_values(where, what, q);
}

}  // namespace detail

/// Forward kinematics of every link frame, axis and joint point into `data` (world = base).
template <int Dof, class Scalar, class Derived>
void forward_kinematics(const SerialChain<Dof, Scalar>& chain, const Eigen::MatrixBase<Derived>& q,
                        ChainData<Dof, Scalar>& data) {
  detail::check_configuration("motif::forward_kinematics", "q", chain, q);
  data.resize(chain.dof());
  data.base = chain.base;
  // Link i is T_before * motion(q_i) * T_after. With rb = r R_before (the joint's frame
  // before it moves) and rq = rb Rot(axis, q) (after), the world axis is rb axis (a rotation
  // leaves its own axis alone), the link rotation rq R_after and its origin pj + rq t_after.
  // Rotations are read through pointers: Eigen copies a 3 x 3 matrix out of line.
  const Matrix3<Scalar>* r = &data.base.rotation;
  Matrix3<Scalar> rb_store, rq_store;
  Vector3<Scalar> p = chain.base.translation, axis;
  auto times = [](const Matrix3<Scalar>& a, const Matrix3<Scalar>& m, Matrix3<Scalar>& out) {
    for (int c = 0; c < 3; ++c) out.col(c) = a.col(0) * m(0, c) + a.col(1) * m(1, c) + a.col(2) * m(2, c);
  };
  for (Index i = 0; i < chain.dof(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    const BasicJoint<Scalar>& j = chain.joints[k];
    const Vector3<Scalar> pj = p + detail::rotate(*r, j.before.translation);  // the joint point
    const Matrix3<Scalar>* rb = r;
    if (!detail::is_identity(j.before.rotation)) {
      times(*r, j.before.rotation, rb_store);
      rb = &rb_store;
    }
    const bool z_axis = detail::is_unit_z(j.axis);
    if (z_axis)
      axis = rb->col(2);
    else
      axis = *rb * j.axis;
    const Matrix3<Scalar>* rq = rb;
    if (j.type != JointType::Prismatic) {
      if (z_axis) {
        Scalar c, s;
        detail::sin_cos(Scalar(q(i)), s, c);
        rq_store.col(0) = c * rb->col(0) + s * rb->col(1);
        rq_store.col(1) = c * rb->col(1) - s * rb->col(0);
        rq_store.col(2) = rb->col(2);
      } else {
        times(*rb, detail::axis_rotation(j.axis, Scalar(q(i))), rq_store);
      }
      rq = &rq_store;
    }
    times(*rq, j.after.rotation, data.rotation[k]);
    p = pj + detail::rotate(*rq, j.after.translation);
    if (j.type == JointType::Prismatic) {
      p += axis * Scalar(q(i));
      data.twist.template block<3, 1>(0, i).setZero();
      data.twist.template block<3, 1>(3, i) = axis;
    } else {
      data.twist.template block<3, 1>(0, i) = axis;
      data.twist.template block<3, 1>(3, i) = pj.cross(axis);
    }
    r = &data.rotation[k];
    data.origin[k] = p;
  }
}

/// World rotation and origin of link frame `link` (0: the base). Needs forward kinematics;
/// the link is not checked (callers check their indices once, at their entry).
template <int Dof, class Scalar>
const Matrix3<Scalar>& link_rotation(const SerialChain<Dof, Scalar>&, const ChainData<Dof, Scalar>& data, Index link) {
  return link == 0 ? data.base.rotation : data.rotation[static_cast<std::size_t>(link - 1)];
}
template <int Dof, class Scalar>
const Vector3<Scalar>& link_origin(const SerialChain<Dof, Scalar>&, const ChainData<Dof, Scalar>& data, Index link) {
  return link == 0 ? data.base.translation : data.origin[static_cast<std::size_t>(link - 1)];
}

/// World position of a point fixed in link frame `link` (0: the base).
template <int Dof, class Scalar>
Vector3<Scalar> link_point(const SerialChain<Dof, Scalar>& chain, const ChainData<Dof, Scalar>& data, Index link,
                           const std::type_identity_t<Vector3<Scalar>>& point_in_link) {
  return detail::rotate(link_rotation(chain, data, link), point_in_link) + link_origin(chain, data, link);
}

/// World pose of a frame fixed on `link` (0: the base), e.g. a tool: link frame * `offset`.
/// Needs forward kinematics.
template <int Dof, class Scalar>
Eigen::Transform<Scalar, 3, Eigen::Isometry> link_pose(
    const SerialChain<Dof, Scalar>& chain, const ChainData<Dof, Scalar>& data, Index link,
    const std::type_identity_t<BasicRigidTransform<Scalar>>& offset = {}) {
  detail::require_in_range("motif::link_pose", "link", static_cast<double>(link), 0.0,
                           static_cast<double>(chain.dof()));
  const Matrix3<Scalar>& r = link_rotation(chain, data, link);
  Eigen::Transform<Scalar, 3, Eigen::Isometry> t = Eigen::Transform<Scalar, 3, Eigen::Isometry>::Identity();
  t.linear() = r * offset.rotation;
  t.translation() = r * offset.translation + link_origin(chain, data, link);
  return t;
}

/// Roll, pitch and yaw (about fixed x, y, z: R = Rz(yaw) Ry(pitch) Rx(roll)), the convention
/// of KDL's GetRPY. Pitch lies in [-pi/2, pi/2]; at pitch +-pi/2 roll is set to 0.
template <class Derived>
Vector3<typename Derived::Scalar> roll_pitch_yaw(const Eigen::MatrixBase<Derived>& r) {
  using Scalar = typename Derived::Scalar;
  using std::abs;
  using std::atan2;
  using std::sqrt;
  constexpr double gimbal = 1e-12;
  const Scalar pitch = atan2(-r(2, 0), sqrt(r(0, 0) * r(0, 0) + r(1, 0) * r(1, 0)));
  if (abs(pitch) > 0.5 * 3.14159265358979323846 - gimbal) return {Scalar(0), pitch, atan2(-r(0, 1), r(1, 1))};
  return {atan2(r(2, 1), r(2, 2)), pitch, atan2(r(1, 0), r(0, 0))};
}

namespace detail {
// Velocity of the world point p per unit rate of joint i: w x p + v.
template <int Dof, class Scalar>
Vector3<Scalar> point_velocity(const ChainData<Dof, Scalar>& data, Index i, const Vector3<Scalar>& p) {
  return data.twist.template block<3, 1>(0, i).cross(p) + data.twist.template block<3, 1>(3, i);
}
}  // namespace detail

/// Geometric Jacobian (6 x dof: linear rows 0-2, angular rows 3-5) of a point given in the
/// frame of `link` (0: the base; joints after it have zero columns). Needs forward kinematics.
template <int Dof, class Scalar>
void jacobian(const SerialChain<Dof, Scalar>& chain, const ChainData<Dof, Scalar>& data, Index link,
              const std::type_identity_t<Vector3<Scalar>>& point_in_link, Eigen::Matrix<Scalar, 6, Dof>& jac) {
  detail::require_in_range("motif::jacobian", "link", static_cast<double>(link), 0.0, static_cast<double>(chain.dof()));
  const Vector3<Scalar> p = link_point(chain, data, link, point_in_link);
  jac.setZero(6, chain.dof());
  for (Index i = 0; i < link; ++i) {
    jac.template block<3, 1>(0, i) = detail::point_velocity(data, i, p);
    jac.template block<3, 1>(3, i) = data.twist.template block<3, 1>(0, i);
  }
}

/// out += J' g for the translational Jacobian J of the world point `p` moving with `link`:
/// the chain rule of a gradient g by p, without forming J (the obstacle gradient's inner loop).
template <int Dof, class Scalar, class Out>
void add_point_jacobian_transpose(const SerialChain<Dof, Scalar>& chain, const ChainData<Dof, Scalar>& data, Index link,
                                  const std::type_identity_t<Vector3<Scalar>>& p,
                                  const std::type_identity_t<Vector3<Scalar>>& g, Out&& out) {
  (void)chain;
  // g . (w x p + v) = w . (p x g) + v . g: one 6-vector per point, one dot product per joint.
  Eigen::Matrix<Scalar, 6, 1> f;
  f << p.cross(g), g;
  for (Index i = 0; i < link; ++i) out(i) += data.twist.col(i).dot(f);
}

/// Translational Jacobian (3 x dof) of the world point `p` moving rigidly with `link`
/// (0: the base, all zero). What the obstacle cost needs of a RobotModel. Needs forward
/// kinematics.
template <int Dof, class Scalar>
void point_jacobian(const SerialChain<Dof, Scalar>& chain, const ChainData<Dof, Scalar>& data, Index link,
                    const std::type_identity_t<Vector3<Scalar>>& p, Eigen::Matrix<Scalar, 3, Dof>& jac) {
  jac.setZero(3, chain.dof());
  for (Index i = 0; i < link; ++i) jac.col(i) = detail::point_velocity(data, i, p);
}

/// Joint torques (forces for prismatic joints) tau = M(q) qdd + C(q, qd) qd + g(q) by
/// recursive Newton-Euler, in link frames. `gravity` is the gravitational acceleration in the
/// world frame. Uses the link-frame fields of `data` as its workspace; the world-frame ones
/// are left alone.
template <int Dof, class Scalar, class Q, class Qd, class Qdd, class Tau>
void inverse_dynamics(const SerialChain<Dof, Scalar>& chain, const Eigen::MatrixBase<Q>& q,
                      const Eigen::MatrixBase<Qd>& qd, const Eigen::MatrixBase<Qdd>& qdd,
                      const std::type_identity_t<Vector3<Scalar>>& gravity, ChainData<Dof, Scalar>& data,
                      Eigen::MatrixBase<Tau>& tau) {
  using V3 = Vector3<Scalar>;
  constexpr std::string_view where = "motif::inverse_dynamics";
  detail::check_configuration(where, "q", chain, q);
  detail::check_configuration(where, "qd", chain, qd);
  detail::check_configuration(where, "qdd", chain, qdd);
  detail::require_finite_values(where, "gravity", gravity);
  detail::require_size(where, "tau", tau.size(), chain.dof());
  if constexpr (Dof == Eigen::Dynamic)  // one inertia per joint (a fixed Dof has them by type)
    detail::require_size(where, "chain.links", static_cast<Index>(chain.links.size()), chain.dof());
  data.resize(chain.dof());
  const Index n = chain.dof();
  // Joint-local geometry first: it does not depend on the recursion, so the joints'
  // sin/cos and rotations overlap in the pipeline instead of waiting on each other.
  for (Index i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const BasicJoint<Scalar>& j = chain.joints[k];
    detail::relative_rotation(j, Scalar(q(i)), data.relative_rotation[k]);  // frame i-1 -> frame i
    // Axis and joint-to-origin offset in frame i (for a z axis, R_after' e_z is its last row).
    data.local_axis[k] =
        j.axis == V3::UnitZ() ? V3(j.after.rotation.row(2).transpose()) : V3(j.after.rotation.transpose() * j.axis);
    data.local_offset[k] = j.after.rotation.transpose() * j.after.translation;
    if (j.type == JointType::Prismatic) data.local_offset[k] += data.local_axis[k] * Scalar(q(i));
  }
  // Outward: velocities and accelerations of every link frame, in that frame; the base frame
  // is at rest in the world, so gravity enters as an upward acceleration of the base.
  V3 w = V3::Zero(), wd = V3::Zero(), a = -detail::transpose_times(chain.base.rotation, gravity);
  for (Index i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Matrix3<Scalar>& rel = data.relative_rotation[k];
    const V3& z = data.local_axis[k];
    const V3& s = data.local_offset[k];
    // Acceleration of the joint point (fixed in link i-1), moved into frame i. In DH chains
    // the joint point is the parent's origin.
    const V3& tb = chain.joints[k].before.translation;
    const V3 aj = tb.isZero(0.0) ? detail::transpose_times(rel, a)
                                 : detail::transpose_times(rel, V3(a + wd.cross(tb) + w.cross(w.cross(tb))));
    const V3 w_in = detail::transpose_times(rel, w);
    if (chain.joints[k].type == JointType::Prismatic) {
      w = w_in;
      wd = detail::transpose_times(rel, wd);
      a = aj + wd.cross(s) + w.cross(w.cross(s)) + Scalar(2) * w.cross(z * qd(i)) + z * qdd(i);
    } else {
      w = w_in + z * qd(i);
      wd = detail::transpose_times(rel, wd) + w_in.cross(z * qd(i)) + z * qdd(i);
      a = aj + wd.cross(s) + w.cross(w.cross(s));
    }
    const BasicLinkInertia<Scalar>& L = chain.links[k];
    const V3 ac = a + wd.cross(L.com) + w.cross(w.cross(L.com));
    data.force[k] = L.mass * ac;
    data.moment[k] = L.inertia * wd + w.cross(L.inertia * w) + L.com.cross(data.force[k]);
  }
  // Inward: forces and moments (about each frame origin), projected on the joint axes.
  V3 f = V3::Zero(), m = V3::Zero();
  for (Index i = n - 1; i >= 0; --i) {
    const auto k = static_cast<std::size_t>(i);
    if (i + 1 < n) {
      const auto c = static_cast<std::size_t>(i + 1);
      const Matrix3<Scalar>& rc = data.relative_rotation[c];
      // Origin of frame i+1 in frame i: before.t + R_before R_q after.t = before.t + rel s.
      const V3 tc = chain.joints[c].before.translation + detail::times(rc, data.local_offset[c]);
      const V3 fc = detail::times(rc, f);
      m = detail::times(rc, m) + tc.cross(fc);
      f = fc;
    }
    f += data.force[k];
    m += data.moment[k];
    tau(i) = chain.joints[k].type == JointType::Prismatic ? data.local_axis[k].dot(f)
                                                          : data.local_axis[k].dot(m + data.local_offset[k].cross(f));
  }
}

/// The joint-space mass matrix M(q) = sum_k m_k Jv_k' Jv_k + Jw_k' I_k Jw_k over the links'
/// centre-of-mass Jacobians (world frame), upper triangle then mirrored.
template <int Dof, class Scalar, class Derived>
void mass_matrix(const SerialChain<Dof, Scalar>& chain, const Eigen::MatrixBase<Derived>& q,
                 ChainData<Dof, Scalar>& data, Eigen::Matrix<Scalar, Dof, Dof>& mass) {
  forward_kinematics(chain, q, data);
  const Index n = chain.dof();
  mass.setZero(n, n);
  // Columns of the centre-of-mass Jacobians; only the first k + 1 are non-zero for link k.
  Eigen::Matrix<Scalar, 3, Dof> jv(3, n), jw(3, n), iw_jw(3, n);
  jw = data.twist.topRows(3);
  for (Index k = 0; k < n; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    const BasicLinkInertia<Scalar>& L = chain.links[kk];
    const Vector3<Scalar> c = data.rotation[kk] * L.com + data.origin[kk];
    const Matrix3<Scalar> iw = data.rotation[kk] * L.inertia * data.rotation[kk].transpose();
    const Index m = k + 1;
    for (Index a = 0; a < m; ++a) jv.col(a) = detail::point_velocity(data, a, c);
    iw_jw.leftCols(m).noalias() = iw * jw.leftCols(m);
    mass.topLeftCorner(m, m).noalias() += L.mass * (jv.leftCols(m).transpose() * jv.leftCols(m));
    mass.topLeftCorner(m, m).noalias() += jw.leftCols(m).transpose() * iw_jw.leftCols(m);
  }
  mass = (Scalar(0.5) * (mass + mass.transpose())).eval();  // the two halves agree to rounding
}

}  // namespace motif
