// A compliant floating hand in MuJoCo (seed sec 3.5.2, Fig 3.13), shared by the door and pen
// tasks of motif_pi2_tasks.
//
// The seed's WAM ran inverse dynamics + low-gain joint PD (compliant pose tracking) + a
// task-space force PI loop. A floating hand under Cartesian impedance is the same controller
// seen from the end effector: gravity compensation (the inverse-dynamics part), a low-gain
// spring-damper to the demonstrated pose, and the force loop on top,
//   F = Kp (p_d - p) - Kd v + m g + F_d + kp_f (F_d - F_s) + ki_f int (F_d - F_s) dt,
// with F_s the wrench the hand exerts on the world as a wrist force/torque sensor reads it.
// The wrench is applied to the wrist body through xfrc_applied. Example code, not library:
// MuJoCo is an optional dependency of the examples only.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <memory>
#include <motif/core/random.hpp>
#include <stdexcept>
#include <string>

namespace motif::examples::sim {

using Vec3 = Eigen::Vector3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Quat = Eigen::Quaterniond;

struct ModelDeleter {
  void operator()(mjModel* m) const noexcept { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const noexcept { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

inline ModelPtr load_model(const std::string& path) {
  char error[1000] = "";
  ModelPtr m(mj_loadXML(path.c_str(), nullptr, error, sizeof error));
  if (!m) throw std::runtime_error("cannot load MuJoCo model " + path + ": " + error);
  return m;
}

inline DataPtr make_data(const mjModel* m) {
  DataPtr d(mj_makeData(m));
  if (!d) throw std::runtime_error("mj_makeData failed");
  return d;
}

inline int id_of(const mjModel* m, mjtObj type, const char* name) {
  const int id = mj_name2id(m, type, name);
  if (id < 0) throw std::runtime_error(std::string("MuJoCo model has no object named ") + name);
  return id;
}

// MuJoCo stores quaternions as (w, x, y, z).
inline Quat quat_at(const mjtNum* q) {
  return Quat(q[0], q[1], q[2], q[3]);
}
inline Vec3 vec_at(const mjtNum* v) {
  return Vec3(v[0], v[1], v[2]);
}

/// Rotation vector of a (the axis-angle of a, angle in [0, pi]).
inline Vec3 rotation_vector(const Quat& a) {
  Eigen::AngleAxisd aa(a.normalized());
  return aa.angle() * aa.axis();
}

/// Quintic smooth step from 0 (s <= 0) to 1 (s >= 1) with zero velocity and acceleration at
/// both ends: the shape of the demonstrations.
inline double smooth_step(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
}

/// Uniform in [-half_width, half_width].
inline double uniform(motif::Xoshiro256& rng, double half_width) {
  return half_width * (2.0 * rng.uniform() - 1.0);
}

/// Row `row` of a policy theta (rows: dimensions, columns: `theta.cols()` equal steps over
/// `duration`) at time t: piecewise linear through the steps' centres, constant beyond.
inline double profile_at(const Eigen::MatrixXd& theta, Eigen::Index row, double t, double duration) {
  const auto steps = static_cast<double>(theta.cols());
  const double x = std::clamp(t / duration * steps - 0.5, 0.0, steps - 1.0);
  const auto i = std::min(static_cast<Eigen::Index>(x), theta.cols() - 2);
  const double a = x - static_cast<double>(i);
  return (1.0 - a) * theta(row, i) + a * theta(row, i + 1);
}

struct HandGains {
  double kp = 150.0, kd = 30.0;    ///< translational stiffness N/m and damping N s/m
  double kr = 3.0, dr = 0.3;       ///< rotational stiffness N m/rad and damping N m s/rad
  double kp_force = 1.0;           ///< proportional gain of the force loop (seed: 1)
  double ki_force = 0.0;           ///< integral gain of the force loop, 1/s (seed: 0 door, 0.1 pen)
  Vec6 force_axes = Vec6::Ones();  ///< 1 where the force loop acts, 0 where its gains are zero
  double sensor_filter = 0.02;     ///< s, time constant of the sensor's low-pass filter
};

/// The state of the force loop over an episode: the filtered sensor and the integral.
struct ForceLoopState {
  Vec6 filtered = Vec6::Zero();
  Vec6 integral = Vec6::Zero();
};

/// The compliant hand: a free-floating "wrist" body with a welded "hand" child carrying the
/// force/torque sensor site "ft" (sensors "ft_force", "ft_torque").
class CompliantHand {
 public:
  explicit CompliantHand(const mjModel* m)
      : wrist_(id_of(m, mjOBJ_BODY, "wrist")),
        hand_(id_of(m, mjOBJ_BODY, "hand")),
        site_(id_of(m, mjOBJ_SITE, "ft")),
        joint_(id_of(m, mjOBJ_JOINT, "wrist")),
        force_(m->sensor_adr[id_of(m, mjOBJ_SENSOR, "ft_force")]),
        torque_(m->sensor_adr[id_of(m, mjOBJ_SENSOR, "ft_torque")]),
        mass_(m->body_subtreemass[wrist_]),
        hand_mass_(m->body_subtreemass[hand_]) {}

  Vec3 position(const mjData* d) const { return vec_at(d->xpos + 3 * wrist_); }
  Quat orientation(const mjData* d) const { return quat_at(d->xquat + 4 * wrist_); }

  /// The wrench the hand exerts on the world (force, then torque about the sensor site), in
  /// world coordinates: the sensor's reading with the hand's own weight removed.
  Vec6 measured_wrench(const mjData* d) const {
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> r(d->site_xmat + 9 * site_);
    const Vec3 g(0.0, 0.0, -9.81);
    const Vec3 site = vec_at(d->site_xpos + 3 * site_);
    const Vec3 com = vec_at(d->subtree_com + 3 * hand_);
    Vec6 w;
    w.head<3>() = r * vec_at(d->sensordata + force_) + hand_mass_ * g;
    w.tail<3>() = r * vec_at(d->sensordata + torque_) + (com - site).cross(hand_mass_ * g);
    return w;
  }

  /// One control tick: pose target (p_d, q_d), wrench target w_d (world frame, about the
  /// hand origin) and the raw sensed wrench, filtered here (the loop's state is updated).
  /// Writes xfrc_applied.
  void control(const mjModel* m, mjData* d, const Vec3& p_d, const Quat& q_d, const Vec6& w_d, const Vec6& sensed,
               const HandGains& g, ForceLoopState& loop) const {
    const Vec3 p = position(d);
    const Quat q = orientation(d);
    const mjtNum* qv = d->qvel + m->jnt_dofadr[joint_];
    const Vec3 v = vec_at(qv);
    const Vec3 omega = q * vec_at(qv + 3);  // free joints: angular velocity in the body frame
    // With a rigid contact the loop's gain is kp_force per tick: the filter (as on a real
    // force/torque sensor) keeps the loop stable at the seed's kp_force = 1.
    const double a = m->opt.timestep / (m->opt.timestep + g.sensor_filter);
    loop.filtered += a * (sensed - loop.filtered);
    const Vec6 error = g.force_axes.cwiseProduct(w_d - loop.filtered);
    loop.integral += m->opt.timestep * g.ki_force * error;
    const Vec6 force_loop = w_d + g.kp_force * error + loop.integral;
    Vec3 f = g.kp * (p_d - p) - g.kd * v + Vec3(0.0, 0.0, 9.81 * mass_) + force_loop.head<3>();
    Vec3 tau = g.kr * rotation_vector(q_d * q.conjugate()) - g.dr * omega + force_loop.tail<3>();
    // xfrc_applied acts at the wrist's centre of mass: move the torque there, and cancel the
    // gravity torque of the subtree about it.
    const Vec3 com = vec_at(d->xipos + 3 * wrist_), sub = vec_at(d->subtree_com + 3 * wrist_);
    tau += (p - com).cross(f - Vec3(0.0, 0.0, 9.81 * mass_)) + (sub - com).cross(Vec3(0.0, 0.0, 9.81 * mass_));
    mjtNum* x = d->xfrc_applied + 6 * wrist_;
    for (int i = 0; i < 3; ++i) {
      x[i] = f(i);
      x[3 + i] = tau(i);
    }
  }

  /// Sets the wrist's free joint to a pose at rest.
  void place(const mjModel* m, mjData* d, const Vec3& p, const Quat& q) const {
    mjtNum* x = d->qpos + m->jnt_qposadr[joint_];
    x[0] = p.x(), x[1] = p.y(), x[2] = p.z();
    x[3] = q.w(), x[4] = q.x(), x[5] = q.y(), x[6] = q.z();
    for (int i = 0; i < 6; ++i) d->qvel[m->jnt_dofadr[joint_] + i] = 0.0;
  }

 private:
  int wrist_, hand_, site_, joint_, force_, torque_;
  double mass_, hand_mass_;
};

}  // namespace motif::examples::sim
