#include <gtest/gtest.h>

#include <motif/core/random.hpp>
#include <motif/robots/littledog.hpp>

using motif::robots::Leg;

TEST(LittleDog, NominalStanceStandsAtTheNominalHeight) {
  const auto dog = motif::robots::littledog();
  for (Leg l : motif::robots::all_legs) {
    const Eigen::Vector3d p = dog.foot_position(l, dog.stance(l));
    // Feet about 0.146 m below the body centre (foot centre plus foot radius on the ground),
    // on the correct side and end of the body.
    EXPECT_NEAR(-p.z() + motif::robots::LittleDog::foot_radius, motif::robots::LittleDog::nominal_height, 0.02)
        << static_cast<int>(l);
    EXPECT_GT(p.y() * motif::robots::LittleDog::left(l), 0.0);
    EXPECT_GT(p.x() * motif::robots::LittleDog::front(l), 0.0);
  }
  // Mass of the whole robot and a centre of mass near the body centre at the stance.
  Eigen::Matrix<double, 12, 1> q;
  for (Leg l : motif::robots::all_legs) q.segment<3>(3 * static_cast<int>(l)) = dog.stance(l);
  const Eigen::Vector3d com = motif::robots::littledog_center_of_mass(dog, Eigen::Isometry3d::Identity(), q);
  EXPECT_NEAR(com.y(), 0.0, 1e-12);  // left-right symmetric
  EXPECT_LT(com.z(), 0.0);           // legs hang below the body
  EXPECT_GT(com.z(), -0.03);
}

// FK(IK(p)) = p for reachable points, every solution within limits; unreachable points give
// no solution (and no NaN).
TEST(LittleDog, LegInverseKinematicsRoundTrips) {
  const auto dog = motif::robots::littledog();
  motif::Xoshiro256 g(11);
  int reachable = 0, solutions = 0;
  for (Leg l : motif::robots::all_legs) {
    const auto& c = dog.chain(l);
    for (int n = 0; n < 2000; ++n) {
      Eigen::Vector3d q;
      for (int i = 0; i < 3; ++i) q(i) = c.lower(i) + g.uniform() * (c.upper(i) - c.lower(i));
      const Eigen::Vector3d p = dog.foot_position(l, q);
      const auto sols = motif::robots::leg_inverse_kinematics(dog, l, p);
      ASSERT_FALSE(sols.empty()) << "a point reached by q=" << q.transpose() << " was reported unreachable";
      ++reachable;
      bool found_original = false;
      for (const auto& s : sols) {
        ++solutions;
        EXPECT_LT((dog.foot_position(l, s) - p).norm(), 1e-9);
        EXPECT_TRUE((s.array() >= c.lower.array() - 1e-12).all() && (s.array() <= c.upper.array() + 1e-12).all());
        found_original = found_original || (s - q).norm() < 1e-7;
      }
      EXPECT_TRUE(found_original) << "the generating configuration is one of the solutions";
    }
    // Far away, too close to the hip axis, NaN.
    EXPECT_TRUE(motif::robots::leg_inverse_kinematics(dog, l, Eigen::Vector3d(0.5, 0.5, -0.5), false).empty());
    EXPECT_TRUE(motif::robots::leg_inverse_kinematics(dog, l, c.joints[0].before.translation, false).empty());
    EXPECT_THROW(motif::robots::leg_inverse_kinematics(dog, l, Eigen::Vector3d(std::nan(""), 0, 0)),
                 std::invalid_argument);
  }
  EXPECT_EQ(reachable, 8000);
  EXPECT_GT(solutions, reachable);  // most points have more than one solution
}

// The nearest solution is the nearest of all solutions within limits (brute force), and
// none exists exactly when there are none.
TEST(LittleDog, NearestLegSolutionIsTheNearestOfAll) {
  const auto dog = motif::robots::littledog();
  motif::Xoshiro256 g(12);
  int found = 0;
  for (Leg l : motif::robots::all_legs) {
    for (int n = 0; n < 500; ++n) {
      const Eigen::Vector3d p =
          dog.foot_position(l, dog.stance(l)) +
          Eigen::Vector3d(0.2 * g.uniform() - 0.1, 0.2 * g.uniform() - 0.1, 0.2 * g.uniform() - 0.1);
      const auto all = motif::robots::leg_inverse_kinematics(dog, l, p);
      Eigen::Vector3d q;
      const bool ok = motif::robots::nearest_leg_solution(dog, l, p, dog.stance(l), q);
      ASSERT_EQ(ok, !all.empty());
      if (!ok) continue;
      ++found;
      double best = 1e300;
      for (const auto& s : all) best = std::min(best, (s - dog.stance(l)).squaredNorm());
      EXPECT_NEAR((q - dog.stance(l)).squaredNorm(), best, 1e-12);
      EXPECT_LT((dog.foot_position(l, q) - p).norm(), 1e-9);
    }
  }
  EXPECT_GT(found, 500);  // 720 of the 2,000 points are reachable
  Eigen::Vector3d q;
  EXPECT_FALSE(motif::robots::nearest_leg_solution(dog, Leg::LeftFront, Eigen::Vector3d(std::nan(""), 0, 0),
                                                   Eigen::Vector3d::Zero(), q));
}
