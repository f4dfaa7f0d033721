// Opening a door with a lever handle (seed sec 3.5.2, Figs 3.11a, 3.14, 3.15a) as a PI2
// episode: the compliant hand replays the demonstrated grasp-point trajectory while the
// policy adds a desired force/torque profile (6 dimensions x 100 steps).
#pragma once

#include <algorithm>
#include <atomic>
#include <cmath>
#include <motif/core/check.hpp>
#include <motif/core/random.hpp>
#include <vector>

#include "mujoco_hand.hpp"
#include "mujoco_scene.hpp"

namespace motif::examples {

/// Seed weights of the door cost r_t (sec 3.5.2).
struct DoorWeights {
  double door = 300.0, handle = 100.0, position = 100.0, orientation = 10.0;
  double force_magnitude = 0.1, torque_magnitude = 0.02, torque_tracking = 0.02, force_tracking = 0.01;
};

/// One step of the recorded execution (for the figures).
struct DoorSample {
  double time, door, handle, door_demo, handle_demo;
  sim::Vec6 desired, sensed;
};

struct DoorOutcome {
  bool success = false;
  double door_final = 0.0, handle_max = 0.0, cost = 0.0;
};

class DoorTask {
 public:
  static constexpr int steps = 100;              ///< policy and cost discretisation (seed: 100)
  static constexpr double duration = 10.0;       ///< s (seed: 10)
  static constexpr double latch_release = 0.55;  ///< handle angle that frees the door, rad
  static constexpr double success_angle = 0.45;  ///< door angle at the end that counts as open, rad
  static constexpr int dims = 6;

  DoorWeights weights;
  sim::HandGains gains;
  double sensor_noise_force = 0.2, sensor_noise_torque = 0.02;  ///< N, N m (per sample)
  double start_offset = 0.003;                                  ///< m, uniform start error of the hand per episode
  /// The policy's torque rows are in units of torque_unit N m, so that one noise level
  /// explores forces (N) and torques alike.
  double torque_unit = 0.1;

  explicit DoorTask(const std::string& model_path) : model_(sim::load_model(model_path)), hand_(model_.get()) {
    const mjModel* m = model_.get();
    door_ = m->jnt_dofadr[sim::id_of(m, mjOBJ_JOINT, "door")];
    handle_ = m->jnt_dofadr[sim::id_of(m, mjOBJ_JOINT, "handle")];
    door_q_ = m->jnt_qposadr[sim::id_of(m, mjOBJ_JOINT, "door")];
    handle_q_ = m->jnt_qposadr[sim::id_of(m, mjOBJ_JOINT, "handle")];
    grip_ = sim::id_of(m, mjOBJ_SITE, "grip");
    sim_steps_ = static_cast<int>(std::lround(duration / m->opt.timestep));
    record_demonstration();
  }

  /// The demonstration: handle turned down past the latch, then the door pulled open while
  /// the handle is let go back; the hand's pose is the grip's along the way (a kinesthetic
  /// demonstration of a rigid grasp).
  static double handle_demo(double t) {
    return 0.8 * (sim::smooth_step((t - 0.5) / 2.0) - 0.6 * sim::smooth_step((t - 5.0) / 1.5));
  }
  static double door_demo(double t) { return 0.7 * sim::smooth_step((t - 3.0) / 6.0); }

  void run(const Eigen::MatrixXd& theta, motif::Xoshiro256& rng, Eigen::Ref<Eigen::VectorXd> costs) const {
    if (simulate(theta, rng, costs, nullptr).success) ++successes;
  }

  /// Episodes run by run() that succeeded (PI2 treats the task as a black box; the program
  /// reads this to stop when every rollout of an iteration succeeds, as the seed did).
  mutable std::atomic<long> successes{0};

  /// One episode. costs: steps + 1 (the last, terminal, is zero). trace: every 10th sim step;
  /// scene (built on model()): the bodies' poses every scene_every-th step.
  DoorOutcome simulate(const Eigen::MatrixXd& theta, motif::Xoshiro256& rng, Eigen::Ref<Eigen::VectorXd> costs,
                       std::vector<DoorSample>* trace, sim::MujocoScene* scene = nullptr) const {
    check_arguments(theta, costs);
    const mjModel* m = model_.get();
    sim::DataPtr data = sim::make_data(m);
    mjData* d = data.get();
    const sim::Vec3 offset(sim::uniform(rng, start_offset), sim::uniform(rng, start_offset),
                           sim::uniform(rng, start_offset));
    hand_.place(m, d, demo_p_[0] + offset, demo_q_[0]);
    mj_forward(m, d);
    sim::ForceLoopState loop;
    costs.setZero();
    DoorOutcome out;
    const int per_bin = sim_steps_ / steps;
    for (int k = 0; k < sim_steps_; ++k) {
      const double t = k * m->opt.timestep;
      sim::Vec6 w_d = wrench_at(theta, t);
      sim::Vec6 sensed = hand_.measured_wrench(d);
      for (int i = 0; i < 3; ++i) sensed(i) += sensor_noise_force * motif::standard_normal(rng);
      for (int i = 3; i < 6; ++i) sensed(i) += sensor_noise_torque * motif::standard_normal(rng);
      hand_.control(m, d, demo_p_[static_cast<std::size_t>(k)], demo_q_[static_cast<std::size_t>(k)], w_d, sensed,
                    gains, loop);
      // The latch holds the door shut until the handle is turned past its release angle.
      const double door = d->qpos[door_q_], handle = d->qpos[handle_q_];
      const bool latched = handle < latch_release && door < 0.03;
      d->qfrc_applied[door_] = latched ? -2000.0 * door - 40.0 * d->qvel[door_] : 0.0;

      const double e_door = door - door_demo(t), e_handle = handle - handle_demo(t);
      const sim::Vec3 e_p = hand_.position(d) - demo_p_[static_cast<std::size_t>(k)];
      const sim::Vec3 e_r =
          sim::rotation_vector(demo_q_[static_cast<std::size_t>(k)] * hand_.orientation(d).conjugate());
      const sim::Vec6 e_w = w_d - sensed;
      const double r =
          weights.door * e_door * e_door + weights.handle * e_handle * e_handle + weights.position * e_p.squaredNorm() +
          weights.orientation * e_r.squaredNorm() + weights.force_magnitude * w_d.head<3>().squaredNorm() +
          weights.torque_magnitude * w_d.tail<3>().squaredNorm() +
          weights.force_tracking * e_w.head<3>().squaredNorm() + weights.torque_tracking * e_w.tail<3>().squaredNorm();
      costs(std::min(k / per_bin, steps - 1)) += r / per_bin;
      out.handle_max = std::max(out.handle_max, handle);
      if (trace && k % 10 == 0) trace->push_back({t, door, handle, door_demo(t), handle_demo(t), w_d, sensed});
      if (scene && k % scene_every == 0) scene->add_frame(d, t);
      mj_step(m, d);
    }
    out.door_final = d->qpos[door_q_];
    // An episode MuJoCo had to reset (unstable accelerations) fails whatever its end state.
    out.success = out.door_final >= success_angle && d->warning[mjWARN_BADQACC].number == 0;
    out.cost = costs.sum();
    return out;
  }

  /// The policy's desired wrench at time t (torque rows scaled by torque_unit).
  sim::Vec6 wrench_at(const Eigen::MatrixXd& theta, double t) const {
    sim::Vec6 w;
    for (int j = 0; j < dims; ++j) w(j) = sim::profile_at(theta, j, t, duration);
    w.tail<3>() *= torque_unit;
    return w;
  }

  static constexpr std::string_view where = "motif::examples::DoorTask";
  static constexpr int scene_every = 20;  ///< sim steps between viewer frames
  const mjModel* model() const { return model_.get(); }

 private:
  static void check_arguments(const Eigen::MatrixXd& theta, const Eigen::Ref<Eigen::VectorXd>& costs) {
    motif::detail::require_size(where, "theta", theta.rows(), dims, "rows");
    motif::detail::require_size(where, "theta", theta.cols(), steps, "columns");
    motif::detail::require_finite(where, "theta", theta);
    motif::detail::require_size(where, "costs", costs.size(), steps + 1);
  }

  void record_demonstration() {
    const mjModel* m = model_.get();
    sim::DataPtr data = sim::make_data(m);
    for (int k = 0; k <= sim_steps_; ++k) {
      const double t = k * m->opt.timestep;
      data->qpos[door_q_] = door_demo(t);
      data->qpos[handle_q_] = handle_demo(t);
      mj_kinematics(m, data.get());
      demo_p_.push_back(sim::vec_at(data->site_xpos + 3 * grip_));
      Eigen::Matrix3d r = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(data->site_xmat + 9 * grip_);
      demo_q_.emplace_back(r);
    }
  }

  sim::ModelPtr model_;
  sim::CompliantHand hand_;
  int door_, handle_, door_q_, handle_q_, grip_, sim_steps_;
  std::vector<sim::Vec3> demo_p_;
  std::vector<sim::Quat> demo_q_;
};

}  // namespace motif::examples
