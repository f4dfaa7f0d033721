// The foothold model on disk (locomotion/foothold_model.hpp): a saved and loaded model scores
// every foothold as the original (only the kept templates travel), and bad files are named.
#include <gtest/gtest.h>

#include <motif/core/random.hpp>
#include <motif/geometry/terrain.hpp>
#include <motif/locomotion/foothold_model.hpp>
#include <sstream>

namespace {

using motif::Index;
using motif::Leg;

template <class Set>
Set random_set(motif::Xoshiro256& rng, Index n, double h) {
  typename Set::Centres c(n, Set::Centres::ColsAtCompileTime);
  for (Index i = 0; i < c.size(); ++i) c.data()[i] = 0.01 * motif::standard_normal(rng);
  return Set(c, h);
}

TEST(FootholdModel, RoundTripScoresAlike) {
  motif::Xoshiro256 rng(31);
  const motif::FootholdScales scales;
  motif::TemplateLibrary lib;
  lib.small = random_set<decltype(lib.small)>(rng, 20, 300.0);
  lib.medium = random_set<decltype(lib.medium)>(rng, 15, 100.0);
  lib.large = random_set<decltype(lib.large)>(rng, 12, 40.0);
  const Index n = motif::layout_of(lib).size();
  Eigen::VectorXd front = Eigen::VectorXd::Zero(n), hind = Eigen::VectorXd::Zero(n);
  for (Index j = 0; j < n; ++j) {
    if (rng.uniform() < 0.3) front(j) = motif::standard_normal(rng);
    if (rng.uniform() < 0.3) hind(j) = motif::standard_normal(rng);
  }
  const motif::LinearFootholdScorer original(scales, lib, front, hind);
  std::stringstream file;
  motif::save_foothold_model(file, scales, lib, front, hind);
  const motif::LinearFootholdScorer loaded = motif::load_foothold_model(file);
  // Only templates with a weight travel.
  Index kept = 0;
  for (Index j = motif::FootholdLayout::templates; j < n; ++j) kept += front(j) != 0.0 || hind(j) != 0.0;
  EXPECT_EQ(loaded.library().size(), kept);
  EXPECT_LT(kept, lib.size());
  motif::TerrainScene s;
  motif::Xoshiro256 terrain_rng(5);
  const Eigen::AlignedBox2d region(Eigen::Vector2d(0.0, -0.3), Eigen::Vector2d(0.6, 0.3));
  motif::add_rock_field(s, region, {}, terrain_rng);
  const motif::HeightMap map = motif::rasterise(s, region, 0.001);
  for (int k = 0; k < 50; ++k) {
    const Eigen::Vector2d xy(0.1 + 0.4 * rng.uniform(), -0.2 + 0.4 * rng.uniform());
    for (Leg l : motif::robots::all_legs) {
      const double a = original.terrain_reward(map, l, xy, 0.3), b = loaded.terrain_reward(map, l, xy, 0.3);
      EXPECT_NEAR(a, b, 1e-12 * (1.0 + std::abs(a)));
    }
  }
}

TEST(FootholdModel, BadFilesAreNamed) {
  const auto message = [](const std::string& text) -> std::string {
    std::istringstream in(text);
    try {
      motif::load_foothold_model(in);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message("").find("'in'"), std::string::npos);
  EXPECT_NE(message("something else").find("motif-foothold-model"), std::string::npos);
  EXPECT_NE(message("motif-foothold-model 2").find("version"), std::string::npos);
  EXPECT_NE(message("motif-foothold-model 1\nscales 0.003 0 0 0.006 0 0 0.009 0 0\ntemplates 1 0 0\nh 1 1 1\n0.1")
                .find("'in'"),
            std::string::npos);
  std::ostringstream out;
  EXPECT_THROW(motif::save_foothold_model(out, {}, {}, Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(3)),
               std::invalid_argument);
}

}  // namespace
