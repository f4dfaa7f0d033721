// The body path (locomotion/body_path.hpp): cell rewards by brute force, a detour around a
// bad region, the value function along the path, the hand-tuned scorer on planes, bad input.
#include <gtest/gtest.h>

#include <motif/geometry/terrain.hpp>
#include <motif/locomotion/body_path.hpp>

#include "message_of.hpp"

namespace {

using motif::Index;
using motif::Leg;

// A scorer that ignores the map: 0 everywhere but -5 in a block (x in [0.4, 0.6], y < 0.05).
struct BlockScorer {
  double terrain_reward(const motif::HeightMap&, Leg, const Eigen::Vector2d& xy, double) const {
    return (xy.x() > 0.4 && xy.x() < 0.6 && xy.y() < 0.05) ? -5.0 : 0.0;
  }
};
static_assert(motif::TerrainFootholdScorer<BlockScorer>);
static_assert(motif::TerrainFootholdScorer<motif::LinearFootholdScorer>);

motif::HeightMap flat_map(const Eigen::AlignedBox2d& area) {
  motif::TerrainScene flat;
  flat.floor = 0.0;
  return motif::rasterise(flat, area, 0.005);
}

const Eigen::AlignedBox2d area(Eigen::Vector2d(0.0, -0.4), Eigen::Vector2d(1.0, 0.4));

TEST(BodyPath, CellRewardsByBruteForce) {
  const motif::LittleDog dog = motif::robots::littledog();
  const auto map = flat_map(area);
  const auto rewards = motif::foothold_reward_map(BlockScorer{}, map, area, 0.01);
  const auto path = motif::plan_body_path(dog, rewards, {0.1, 0.0}, {0.9, 0.0});
  ASSERT_EQ(path.status, motif::Status::Converged);
  motif::BodyPathParameters p;
  for (const Eigen::Vector2d& centre :
       {Eigen::Vector2d(0.5, 0.0), Eigen::Vector2d(0.3, 0.2), Eigen::Vector2d(0.55, -0.1)}) {
    double expected = 0.0;
    for (Leg l : motif::robots::all_legs) {
      const Eigen::Vector2d f = centre + dog.foot_position(l, dog.stance(l)).head<2>();
      std::vector<double> near;
      for (Index i = 0; i < rewards.rows(); ++i)
        for (Index j = 0; j < rewards.cols(); ++j) {
          const Eigen::Vector2d q = rewards.origin + 0.01 * Eigen::Vector2d(double(i), double(j));
          // The library snaps the stance position's neighbours to the nearest sample.
          const Eigen::Vector2d g = (f - rewards.origin) / 0.01;
          const Eigen::Vector2d snapped = rewards.origin + 0.01 * Eigen::Vector2d(std::round(g.x()), std::round(g.y()));
          if ((q - snapped).norm() <= p.radius + 1e-9) near.push_back(rewards.reward[std::size_t(l)](i, j));
        }
      std::sort(near.rbegin(), near.rend());
      for (int k = 0; k < p.best; ++k) expected += near[std::size_t(k)];
    }
    const Eigen::Vector2d g = (centre - path.origin) / path.cell;
    EXPECT_NEAR(path.cell_reward(std::lround(g.x()), std::lround(g.y())), expected, 1e-12) << centre.transpose();
  }
}

TEST(BodyPath, DetoursAroundABadRegionAndDescendsTheValueFunction) {
  const motif::LittleDog dog = motif::robots::littledog();
  const auto map = flat_map(area);
  const auto rewards = motif::foothold_reward_map(BlockScorer{}, map, area, 0.01);
  motif::BodyPathParameters p;
  p.reward_scale = 0.1;
  const auto path = motif::plan_body_path(dog, rewards, {0.1, 0.0}, {0.9, 0.0}, p);
  ASSERT_EQ(path.status, motif::Status::Converged);
  ASSERT_GE(path.path.size(), 80u);
  EXPECT_LE((path.path.front() - Eigen::Vector2d(0.1, 0.0)).norm(), 1e-9);
  EXPECT_LE((path.path.back() - Eigen::Vector2d(0.9, 0.0)).norm(), 1e-9);
  // Over the block, every leg's stance neighbourhood avoids it: the path runs at y > 0.05 +
  // the hind feet's offset and the radius.
  const double top = path.cell_reward.maxCoeff();
  for (const auto& c : path.path) {
    if (c.x() > 0.45 && c.x() < 0.55) {
      EXPECT_GT(c.y(), 0.1);
    }
    EXPECT_GE(path.value(c), 0.0);
  }
  EXPECT_DOUBLE_EQ(top, 0.0);
  for (std::size_t k = 1; k < path.path.size(); ++k) EXPECT_LT(path.value(path.path[k]), path.value(path.path[k - 1]));
  EXPECT_DOUBLE_EQ(path.value(path.path.back()), 0.0);
  // Without the reward term the path is straight.
  p.reward_scale = 0.0;
  const auto straight = motif::plan_body_path(dog, rewards, {0.1, 0.0}, {0.9, 0.0}, p);
  for (const auto& c : straight.path) EXPECT_NEAR(c.y(), 0.0, 1e-9);
}

TEST(BodyPath, HandTunedScorerOnPlanes) {
  const auto scorer = motif::LinearFootholdScorer::hand_tuned();
  const auto map = flat_map(area);
  EXPECT_NEAR(scorer.terrain_reward(map, Leg::LeftFront, {0.5, 0.0}, 0.0), 0.0, 1e-9);
  // A 20% slope: -10 per unit tangent on the downhill-or-uphill half at each scale.
  Eigen::MatrixXd h(201, 161);
  for (Index i = 0; i < h.rows(); ++i) h.row(i).setConstant(0.2 * 0.005 * double(i));
  const motif::HeightMap slope(area.min(), 0.005, h);
  const double r = scorer.terrain_reward(slope, Leg::RightHind, {0.5, 0.0}, 0.0);
  EXPECT_NEAR(r, -3 * 10.0 * 0.2, 1e-6);
  // Off the map: not scorable.
  EXPECT_FALSE(std::isfinite(scorer.terrain_reward(map, Leg::LeftFront, {0.0, 0.0}, 0.0)));
  const auto rewards = motif::foothold_reward_map(scorer, map, area, 0.05);
  EXPECT_FALSE(std::isfinite(rewards.reward[0](0, 0)));
  EXPECT_NEAR(rewards.reward[0](10, 8), 0.0, 1e-9);
}

TEST(BodyPath, UnreachableAndBadInput) {
  const motif::LittleDog dog = motif::robots::littledog();
  const auto map = flat_map(area);
  const auto message = [](auto&& f) { return motif::test::message_of(f); };
  const auto rewards = motif::foothold_reward_map(BlockScorer{}, map, area, 0.01);
  EXPECT_NE(message([&] {
              motif::plan_body_path(dog, rewards, {-1.0, 0.0}, {0.9, 0.0});
            }).find("'start'"),
            std::string::npos);
  EXPECT_NE(message([&] {
              motif::plan_body_path(dog, rewards, {0.1, 0.0}, {0.9, 3.0});
            }).find("'goal'"),
            std::string::npos);
  EXPECT_NE(message([&] {
              motif::plan_body_path(dog, rewards, {0.1, std::nan("")}, {0.9, 0.0});
            }).find("'start'"),
            std::string::npos);
  motif::BodyPathParameters p;
  p.best = 0;
  EXPECT_NE(message([&] {
              motif::plan_body_path(dog, rewards, {0.1, 0.0}, {0.9, 0.0}, p);
            }).find("params.best"),
            std::string::npos);
  EXPECT_NE(message([&] { motif::foothold_reward_map(BlockScorer{}, map, area, 0.0); }).find("'resolution'"),
            std::string::npos);
  // A wall of unscorable footholds across the course: the goal is out of reach.
  struct Wall {
    double terrain_reward(const motif::HeightMap&, Leg, const Eigen::Vector2d& xy, double) const {
      return std::abs(xy.x() - 0.5) < 0.1 ? std::nan("") : 0.0;
    }
  };
  const auto walled = motif::foothold_reward_map(Wall{}, map, area, 0.01);
  EXPECT_EQ(motif::plan_body_path(dog, walled, {0.1, 0.0}, {0.9, 0.0}).status, motif::Status::Infeasible);
}

}  // namespace
