// The MuJoCo contact tasks of motif_pi2_tasks (seed sec 3.5.2): the compliant hand's
// controller and force sensing, and the properties the learning relies on (the zero-force
// replay fails, a sensible force profile succeeds, episodes are reproducible).
#include <gtest/gtest.h>

#include <motif/core/executor.hpp>
#include <motif/policy/pi2.hpp>

#include "pi2_door_task.hpp"
#include "pi2_pen_task.hpp"

using motif::examples::DoorTask;
using motif::examples::PenSetup;
using motif::examples::PenTask;
namespace sim = motif::examples::sim;

namespace {

const std::string models = MOTIF_MUJOCO_MODELS;

// A force profile that is f during [t0, t1) of a `duration` s episode (100 bins).
Eigen::MatrixXd pulse(Eigen::MatrixXd theta, int row, double f, double t0, double t1, double duration) {
  for (int i = 0; i < theta.cols(); ++i) {
    const double t = (i + 0.5) * duration / static_cast<double>(theta.cols());
    if (t >= t0 && t < t1) theta(row, i) = f;
  }
  return theta;
}

}  // namespace

// Gravity compensation and the sensor model: a free hand holds its pose, and pressed on the
// table with a desired force it exerts (as measured) that force.
TEST(CompliantHand, HoldsPoseAndRealisesDesiredForceOnTable) {
  sim::ModelPtr m = sim::load_model(models + "/pen.xml");
  sim::DataPtr d = sim::make_data(m.get());
  const sim::CompliantHand hand(m.get());
  mj_forward(m.get(), d.get());
  const sim::Vec3 start = hand.position(d.get());
  sim::HandGains g;
  g.force_axes << 0, 0, 1, 0, 0, 0;
  g.ki_force = 2.0;
  sim::ForceLoopState loop;
  for (int k = 0; k < 500; ++k) {
    hand.control(m.get(), d.get(), start, sim::Quat::Identity(), sim::Vec6::Zero(), hand.measured_wrench(d.get()), g,
                 loop);
    mj_step(m.get(), d.get());
  }
  EXPECT_LT((hand.position(d.get()) - start).norm(), 1e-3);
  EXPECT_LT(hand.measured_wrench(d.get()).head<3>().norm(), 0.2);  // nothing touched

  // Press down with 4 N: the hand moves down onto the pen and table and the sensor reads it.
  sim::Vec6 press = sim::Vec6::Zero();
  press(2) = -4.0;
  for (int k = 0; k < 2000; ++k) {
    hand.control(m.get(), d.get(), start, sim::Quat::Identity(), press, hand.measured_wrench(d.get()), g, loop);
    mj_step(m.get(), d.get());
  }
  EXPECT_LT(hand.position(d.get()).z(), start.z() - 0.01);
  EXPECT_NEAR(hand.measured_wrench(d.get())(2), -4.0, 0.3);
}

TEST(DoorTask, ZeroForceReplayFailsAndPushingTheHandleDownOpensTheDoor) {
  const DoorTask task(models + "/door.xml");
  Eigen::VectorXd costs(DoorTask::steps + 1);
  motif::Xoshiro256 rng(3);
  const auto zero = task.simulate(Eigen::MatrixXd::Zero(6, DoorTask::steps), rng, costs, nullptr);
  EXPECT_FALSE(zero.success);
  EXPECT_LT(zero.handle_max, DoorTask::latch_release);  // the compliant hand cannot turn the handle
  EXPECT_LT(zero.door_final, 0.05);
  EXPECT_NEAR(costs.sum(), zero.cost, 1e-9 * zero.cost);
  EXPECT_EQ(costs(DoorTask::steps), 0.0);

  // Down on the lever (z), a twist with it (x torque) while turning; then pull (-x).
  Eigen::MatrixXd theta = pulse(Eigen::MatrixXd::Zero(6, DoorTask::steps), 2, -15.0, 0.5, 4.5, DoorTask::duration);
  theta = pulse(theta, 3, -20.0, 0.5, 4.5, DoorTask::duration);
  theta = pulse(theta, 0, -10.0, 3.0, 9.5, DoorTask::duration);
  motif::Xoshiro256 rng2(3);
  const auto open = task.simulate(theta, rng2, costs, nullptr);
  EXPECT_TRUE(open.success);
  EXPECT_GT(open.handle_max, DoorTask::latch_release);
  EXPECT_LT(open.cost, 0.5 * zero.cost);
}

TEST(DoorTask, EpisodesAreReproducibleAndDependOnTheirGenerator) {
  const DoorTask task(models + "/door.xml");
  const Eigen::MatrixXd theta =
      pulse(Eigen::MatrixXd::Zero(6, DoorTask::steps), 2, -10.0, 0.5, 4.0, DoorTask::duration);
  Eigen::VectorXd a(DoorTask::steps + 1), b(DoorTask::steps + 1), c(DoorTask::steps + 1);
  motif::Xoshiro256 r1(11), r2(11), r3(12);
  task.run(theta, r1, a);
  task.run(theta, r2, b);
  task.run(theta, r3, c);
  EXPECT_EQ(a, b);  // bit-identical for the same stream
  EXPECT_NE(a, c);  // sensor noise and start error come from the stream
}

TEST(PenTask, ZeroForceReplayFailsAndADownwardForceGraspsThePen) {
  const PenTask task(models + "/pen.xml");
  Eigen::VectorXd costs(PenTask::steps + 1);
  motif::Xoshiro256 rng(5);
  const auto zero = task.simulate(Eigen::MatrixXd::Zero(1, PenTask::steps), task.nominal, rng, costs, nullptr);
  EXPECT_FALSE(zero.success);
  EXPECT_LT(zero.pen_height, 0.01);  // the pads closed over the pen

  const Eigen::MatrixXd press = pulse(Eigen::MatrixXd::Zero(1, PenTask::steps), 0, -3.0, 0.3, 6.0, PenTask::duration);
  motif::Xoshiro256 rng2(5);
  const auto grasp = task.simulate(press, task.nominal, rng2, costs, nullptr);
  EXPECT_TRUE(grasp.success);
  EXPECT_GT(grasp.pen_height, 0.1);
  EXPECT_LT(grasp.cost, 0.1 * zero.cost);

  // The same force far from the pen: the pads close on nothing.
  PenSetup away = task.nominal;
  away.offset = 0.06;
  motif::Xoshiro256 rng3(5);
  EXPECT_FALSE(task.simulate(press, away, rng3, costs, nullptr).success);
}

TEST(PenTask, StochasticVersionDrawsThePenFromTheEpisodeStream) {
  PenTask task(models + "/pen.xml");
  task.random_offset = 0.008;
  task.random_friction = 0.25;
  motif::Xoshiro256 a(1), b(1), c(2);
  const PenSetup sa = task.draw_setup(a), sb = task.draw_setup(b), sc = task.draw_setup(c);
  EXPECT_EQ(sa.offset, sb.offset);
  EXPECT_EQ(sa.friction, sb.friction);
  EXPECT_NE(sa.offset, sc.offset);
  for (int i = 0; i < 1000; ++i) {
    const PenSetup s = task.draw_setup(a);
    EXPECT_LE(std::abs(s.offset - task.nominal.offset), 0.008);
    EXPECT_LE(std::abs(s.friction - task.nominal.friction), 0.25);
  }
}

TEST(ContactTasks, RejectBadInput) {
  const DoorTask door(models + "/door.xml");
  const PenTask pen(models + "/pen.xml");
  Eigen::VectorXd costs(101), short_costs(50);
  motif::Xoshiro256 rng(1);
  EXPECT_THROW(door.run(Eigen::MatrixXd::Zero(5, 100), rng, costs), std::invalid_argument);
  EXPECT_THROW(door.run(Eigen::MatrixXd::Zero(6, 99), rng, costs), std::invalid_argument);
  EXPECT_THROW(door.run(Eigen::MatrixXd::Zero(6, 100), rng, short_costs), std::invalid_argument);
  Eigen::MatrixXd nan = Eigen::MatrixXd::Zero(1, 100);
  nan(0, 7) = std::nan("");
  EXPECT_THROW(pen.run(nan, rng, costs), std::invalid_argument);
  PenSetup bad = pen.nominal;
  bad.friction = 0.0;
  EXPECT_THROW(pen.simulate(Eigen::MatrixXd::Zero(1, 100), bad, rng, costs, nullptr), std::invalid_argument);
  EXPECT_THROW(DoorTask("/nonexistent/door.xml"), std::runtime_error);
}

// PI2 on the door is bit-identical on one thread and on two: episodes draw only from their
// own streams and the success counter is a sum.
TEST(DoorTask, Pi2IsIndependentOfTheThreadCount) {
  const int n = DoorTask::steps;
  motif::Pi2Parameters p;
  p.rollouts = 4;
  p.reused_rollouts = 2;
  p.sigma0 = 5.0;
  p.noise = motif::Pi2Noise::Shaped;
  Eigen::MatrixXd theta[2];
  long successes[2];
  for (int threads = 1; threads <= 2; ++threads) {
    const DoorTask task(models + "/door.xml");
    motif::Pi2<DoorTask> pi2(Eigen::MatrixXd::Identity(n, n), Eigen::MatrixXd::Identity(n, n), task, p);
    pi2.reset(Eigen::MatrixXd::Zero(6, n), 9);
    motif::ThreadPool pool(static_cast<std::size_t>(threads));
    for (int i = 0; i < 2; ++i) ASSERT_TRUE(pi2.step(pool));
    theta[threads - 1] = pi2.theta();
    successes[threads - 1] = task.successes.load();
  }
  EXPECT_EQ(theta[0], theta[1]);
  EXPECT_EQ(successes[0], successes[1]);
  EXPECT_GT(theta[0].cwiseAbs().maxCoeff(), 0.0);
}
