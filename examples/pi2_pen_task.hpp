// Grasping a thin pen lying on a table (seed sec 3.5.2, Figs 3.11b, 3.15b, 3.16, 3.17) as a
// PI2 episode: the hand is held over the pen while the fingers close (6 s), then lifted (6 s);
// the policy is the desired downward force at the wrist (1 dimension x 100 steps).
#pragma once

#include <algorithm>
#include <atomic>
#include <cmath>
#include <motif/core/check.hpp>
#include <motif/core/random.hpp>
#include <numbers>
#include <vector>

#include "mujoco_hand.hpp"
#include "mujoco_scene.hpp"

namespace motif::examples {

/// Seed weights of the pen cost r_t (sec 3.5.2).
struct PenWeights {
  double pen = 100.0, force_tracking = 1.0, finger_tracking = 0.5, force_magnitude = 0.1;
};

/// Where the pen lies and how it grips, per episode.
struct PenSetup {
  double offset = 0.0;    ///< m, along the fingers' closing direction (y)
  double yaw = 0.0;       ///< rad, about the vertical
  double friction = 0.6;  ///< pen's sliding friction coefficient
};

struct PenSample {
  double time, desired_force, sensed_force, finger, finger_demo, pen_height, hand_height, pen_offset;
};

struct PenOutcome {
  bool success = false;
  double pen_height = 0.0, cost = 0.0;
};

class PenTask {
 public:
  static constexpr int steps = 100;          ///< policy and cost discretisation (seed: 100)
  static constexpr double grasp_time = 6.0;  ///< s (seed: 6 s grasp + 6 s lift)
  static constexpr double duration = 12.0;
  static constexpr double lift = 0.12;                               ///< m
  static constexpr double slip_travel = 0.0385;                      ///< pads closed past the pen: it slipped out, m
  static constexpr double finger_open = 0.0, finger_closed = 0.042;  ///< pad travel, m

  PenWeights weights;
  sim::HandGains gains;
  double finger_kp = 300.0, finger_kd = 5.0;                    ///< low-gain pad PD, N/m and N s/m
  double sensor_noise_force = 0.2, sensor_noise_torque = 0.01;  ///< N, N m
  double start_offset = 0.001;                                  ///< m, uniform start error of the hand per episode
  /// The stochastic version of the task: each episode draws the pen's offset and friction
  /// uniformly from these half-widths around `nominal`.
  double random_offset = 0.0, random_friction = 0.0;
  PenSetup nominal;

  explicit PenTask(const std::string& model_path) : model_(sim::load_model(model_path)), hand_(model_.get()) {
    const mjModel* m = model_.get();
    pen_body_ = sim::id_of(m, mjOBJ_BODY, "pen");
    pen_geom_ = sim::id_of(m, mjOBJ_GEOM, "pen");
    pen_q_ = m->jnt_qposadr[sim::id_of(m, mjOBJ_JOINT, "pen")];
    for (const char* f : {"finger_a", "finger_b"}) {
      const int j = sim::id_of(m, mjOBJ_JOINT, f);
      finger_q_.push_back(m->jnt_qposadr[j]);
      finger_v_.push_back(m->jnt_dofadr[j]);
    }
    home_ = sim::vec_at(m->body_pos + 3 * sim::id_of(m, mjOBJ_BODY, "wrist"));
    sim_steps_ = static_cast<int>(std::lround(duration / m->opt.timestep));
    gains.kp = 300.0;
    gains.kd = 40.0;
    gains.kp_force = 1.0;
    gains.ki_force = 2.0;
    gains.force_axes << 0, 0, 1, 1, 1, 0;  // z force, x and y torques (seed: other gains zero)
  }

  /// The demonstration: the hand held over the pen while the fingers close, then lifted.
  static double finger_demo(double t) {
    return finger_open + (finger_closed - finger_open) * sim::smooth_step((t - 0.5) / 4.0);
  }
  double hand_height_demo(double t) const { return home_.z() + lift * sim::smooth_step((t - grasp_time - 0.5) / 3.0); }

  /// The pen of one episode: `nominal`, with the random offset and friction of the
  /// stochastic version drawn from the episode's generator.
  PenSetup draw_setup(motif::Xoshiro256& rng) const {
    PenSetup setup = nominal;
    setup.offset += sim::uniform(rng, random_offset);
    setup.friction += sim::uniform(rng, random_friction);
    return setup;
  }

  void run(const Eigen::MatrixXd& theta, motif::Xoshiro256& rng, Eigen::Ref<Eigen::VectorXd> costs) const {
    if (simulate(theta, draw_setup(rng), rng, costs, nullptr).success) ++successes;
  }

  /// Episodes run by run() that succeeded (read by the program to stop learning).
  mutable std::atomic<long> successes{0};

  /// One episode with the pen as given. costs: steps + 1 (terminal zero); trace every 10th step;
  /// scene (built on model()): the bodies' poses every scene_every-th step.
  PenOutcome simulate(const Eigen::MatrixXd& theta, const PenSetup& setup, motif::Xoshiro256& rng,
                      Eigen::Ref<Eigen::VectorXd> costs, std::vector<PenSample>* trace,
                      sim::MujocoScene* scene = nullptr) const {
    check_arguments(theta, costs);
    if (!std::isfinite(setup.offset) || !std::isfinite(setup.yaw) || !(setup.friction > 0.0))
      motif::detail::fail_argument(where, "setup", "needs a finite offset and yaw and a positive friction");
    // Friction is a model parameter: each episode that changes it gets its own copy.
    sim::ModelPtr copy;
    const mjModel* m = model_.get();
    if (setup.friction != m->geom_friction[3 * pen_geom_]) {
      copy.reset(mj_copyModel(nullptr, m));
      copy->geom_friction[3 * pen_geom_] = setup.friction;
      m = copy.get();
    }
    sim::DataPtr data = sim::make_data(m);
    mjData* d = data.get();
    const sim::Vec3 start = home_ + sim::Vec3(sim::uniform(rng, start_offset), sim::uniform(rng, start_offset), 0.0);
    hand_.place(m, d, start, sim::Quat::Identity());
    d->qpos[pen_q_ + 1] = setup.offset;
    d->qpos[pen_q_ + 3] = std::cos(0.5 * setup.yaw);
    d->qpos[pen_q_ + 6] = std::sin(0.5 * setup.yaw);
    for (int q : finger_q_) d->qpos[q] = finger_open;
    mj_forward(m, d);
    sim::ForceLoopState loop;
    costs.setZero();
    PenOutcome out;
    const int per_bin = sim_steps_ / steps;
    bool slipped = false;
    for (int k = 0; k < sim_steps_; ++k) {
      const double t = k * m->opt.timestep;
      sim::Vec6 w_d = sim::Vec6::Zero();
      w_d(2) = sim::profile_at(theta, 0, t, duration);
      sim::Vec6 sensed = hand_.measured_wrench(d);
      for (int i = 0; i < 3; ++i) sensed(i) += sensor_noise_force * motif::standard_normal(rng);
      for (int i = 3; i < 6; ++i) sensed(i) += sensor_noise_torque * motif::standard_normal(rng);
      const sim::Vec3 p_d(home_.x(), home_.y(), hand_height_demo(t));
      hand_.control(m, d, p_d, sim::Quat::Identity(), w_d, sensed, gains, loop);
      const double f_demo = finger_demo(t);
      double finger_error = 0.0, finger_mean = 0.0;
      for (std::size_t i = 0; i < finger_q_.size(); ++i) {
        const double q = d->qpos[finger_q_[i]];
        d->qfrc_applied[finger_v_[i]] = finger_kp * (f_demo - q) - finger_kd * d->qvel[finger_v_[i]];
        finger_error += (f_demo - q) * (f_demo - q);
        finger_mean += q / static_cast<double>(finger_q_.size());
      }
      // The grasp is lost once the pads close past the pen (seed: a threshold on the finger
      // joint angles); once lost it stays lost.
      slipped = slipped || finger_mean > slip_travel;
      const double e_f = w_d(2) - sensed(2);
      const double r = weights.pen * (slipped ? 1.0 : 0.0) + weights.force_tracking * e_f * e_f +
                       weights.finger_tracking * finger_error + weights.force_magnitude * w_d(2) * w_d(2);
      costs(std::min(k / per_bin, steps - 1)) += r / per_bin;
      if (trace && k % 10 == 0)
        trace->push_back({t, w_d(2), sensed(2), finger_mean, f_demo, d->xpos[3 * pen_body_ + 2], hand_.position(d).z(),
                          d->xpos[3 * pen_body_ + 1]});
      if (scene && k % scene_every == 0) scene->add_frame(d, t);
      mj_step(m, d);
    }
    out.pen_height = d->xpos[3 * pen_body_ + 2];
    // An episode MuJoCo had to reset (unstable accelerations) fails whatever its end state.
    out.success = !slipped && out.pen_height > 0.5 * lift && d->warning[mjWARN_BADQACC].number == 0;
    out.cost = costs.sum();
    return out;
  }

  static constexpr std::string_view where = "motif::examples::PenTask";
  static constexpr int scene_every = 20;  ///< sim steps between viewer frames
  const mjModel* model() const { return model_.get(); }

 private:
  static void check_arguments(const Eigen::MatrixXd& theta, const Eigen::Ref<Eigen::VectorXd>& costs) {
    motif::detail::require_size(where, "theta", theta.rows(), 1, "rows");
    motif::detail::require_size(where, "theta", theta.cols(), steps, "columns");
    motif::detail::require_finite(where, "theta", theta);
    motif::detail::require_size(where, "costs", costs.size(), steps + 1);
  }

  sim::ModelPtr model_;
  sim::CompliantHand hand_;
  int pen_body_, pen_geom_, pen_q_, sim_steps_;
  std::vector<int> finger_q_, finger_v_;
  sim::Vec3 home_;
};

}  // namespace motif::examples
