// The candidate set of one step (locomotion/foothold_features.hpp): its rows are the pose,
// terrain and template features computed one by one; grid points whose windows leave the
// map and footholds out of reach are excluded and counted; the layout's names.
#include <gtest/gtest.h>

#include <motif/core/random.hpp>
#include <motif/locomotion/foothold_features.hpp>

using motif::Index;
using motif::Leg;

namespace {

TEST(FootholdFeatures, RowsAreTheFeaturesOneByOne) {
  const motif::LittleDog dog = motif::robots::littledog();
  Eigen::MatrixXd h(401, 301);
  for (Index i = 0; i < h.rows(); ++i)
    for (Index j = 0; j < h.cols(); ++j) h(i, j) = 0.01 * std::sin(0.05 * i) * std::cos(0.07 * j);
  const motif::HeightMap map(Eigen::Vector2d(-0.2, -0.15), 0.001, h);
  motif::FootSet feet;
  for (Leg l : motif::robots::all_legs) {
    const Eigen::Vector3d p = dog.foot_position(l, dog.stance(l));
    feet[static_cast<std::size_t>(l)] = Eigen::Vector3d(p.x(), p.y(), map.height(p.head<2>()));
  }
  const motif::FootholdScales scales;
  motif::Xoshiro256 rng(2);
  motif::TemplateSet<64>::Centres cs(3, 64);
  motif::TemplateSet<81>::Centres cm(2, 81);
  motif::TemplateSet<96>::Centres cl(4, 96);
  for (Index k = 0; k < cs.size(); ++k) cs.data()[k] = 0.005 * motif::standard_normal(rng);
  for (Index k = 0; k < cm.size(); ++k) cm.data()[k] = 0.005 * motif::standard_normal(rng);
  for (Index k = 0; k < cl.size(); ++k) cl.data()[k] = 0.005 * motif::standard_normal(rng);
  const motif::TemplateLibrary lib{{cs, 2000.0}, {cm, 800.0}, {cl, 300.0}};
  const motif::FootholdLayout layout = motif::layout_of(lib);
  ASSERT_EQ(layout.size(), 26 + 27 + 9);
  ASSERT_EQ(layout.names().size(), 62u);
  EXPECT_EQ(layout.names()[26], "small.slope_x+");
  EXPECT_EQ(layout.names()[61], "template.large.3");
  // The right front foot, near the map's +x edge: part of the grid leaves the map.
  const motif::CandidateGrid grid{0.0, 0.14, 0.04, 0.02};
  const motif::CandidateSet set = motif::foothold_candidates(dog, map, feet, Leg::RightFront, 0.0, scales, lib, grid);
  EXPECT_EQ(static_cast<int>(set.positions.size()) + set.off_map + set.unreachable, 8 * 5);
  EXPECT_GT(set.off_map, 0);
  ASSERT_GT(set.positions.size(), 5u);
  for (std::size_t c = 0; c < set.positions.size(); ++c) {
    const Eigen::Vector3d& f = set.positions[c];
    EXPECT_DOUBLE_EQ(f.z(), map.height(f.head<2>()));
    Eigen::Matrix<double, 26, 1> pose;
    ASSERT_TRUE(motif::pose_features(dog, map, feet, Leg::RightFront, f, 0.0, pose));
    EXPECT_EQ(set.features.row(static_cast<Index>(c)).head<26>(), pose.transpose());
    motif::FootholdPatches p;
    ASSERT_TRUE(motif::sample_patches(scales, map, f.head<2>(), 0.0, true, p));  // right leg: mirrored
    Eigen::Matrix<double, 9, 1> t;
    scales.medium.terrain_features(p.medium, t);
    EXPECT_EQ(set.features.row(static_cast<Index>(c)).segment<9>(26 + 9), t.transpose());
    Eigen::VectorXd tl(4);
    lib.large.features(p.large, tl);
    EXPECT_EQ(set.features.row(static_cast<Index>(c)).tail<4>(), tl.transpose());
  }
  // Out of reach: a grid 20-24 cm ahead of the hind foot, on a large flat map.
  const motif::HeightMap wide(Eigen::Vector2d(-0.4, -0.3), 0.002, Eigen::MatrixXd::Zero(401, 301));
  const motif::CandidateSet far = motif::foothold_candidates(dog, wide, feet, Leg::LeftHind, 0.0, scales, lib,
                                                             motif::CandidateGrid{0.2, 0.24, 0.0, 0.02});
  EXPECT_EQ(far.off_map, 0);
  EXPECT_EQ(far.positions.size(), 0u);
  EXPECT_EQ(far.unreachable, 3);
  EXPECT_THROW(motif::foothold_candidates(dog, map, feet, Leg::LeftHind, 0.0, scales, lib,
                                          motif::CandidateGrid{0.0, 0.1, 0.0, 0.0}),
               std::invalid_argument);
}

}  // namespace
