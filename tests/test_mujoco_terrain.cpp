// The terrain in MuJoCo (examples/mujoco_terrain.hpp) against the scene it came from and the
// planner's 1 mm height map: for every terrain class, vertical rays cast onto the simulated
// surface at 20,000 random points of a training course. Primitives are exact, the dunes'
// heightfield within its interpolation error; the 1 mm map differs from the surface only
// within a millimetre of vertical edges. The figures are printed (issue 14 asks for them).
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cstdio>
#include <motif/core/random.hpp>
#include <motif/geometry/terrain.hpp>
#include <string>
#include <vector>

#include "mujoco_hand.hpp"
#include "mujoco_terrain.hpp"
#include "terrain_classes.hpp"

namespace {

namespace sim = motif::examples::sim;
using terrains::TerrainClass;

sim::ModelPtr load(const sim::TerrainMjcf& t) {
  const std::string file = ::testing::TempDir() + "motif_terrain_test.xml";
  std::FILE* f = std::fopen(file.c_str(), "w");
  if (!f) return nullptr;
  std::fprintf(f, "<mujoco><asset>%s</asset><worldbody>%s</worldbody></mujoco>", t.assets.c_str(), t.geoms.c_str());
  std::fclose(f);
  sim::ModelPtr m;
  try {
    m = sim::load_model(file);
  } catch (const std::exception& e) {
    ADD_FAILURE() << e.what();
  }
  std::remove(file.c_str());
  return m;
}

struct Deviation {
  std::vector<double> exact, raster;  // |MuJoCo - scene|, |MuJoCo - 1 mm map| per ray
  static double quantile(std::vector<double> v, double q) {
    std::sort(v.begin(), v.end());
    return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
  }
};

Deviation cast(TerrainClass c, int rays) {
  const terrains::Course course = terrains::make_course(c, c, terrains::Split::Training, 3);
  const sim::TerrainMjcf t = sim::terrain_mjcf(course.scene, course.area);
  auto model = load(t);
  if (!model) return {};
  sim::fill_heightfields(model.get(), t);
  const sim::DataPtr data = sim::make_data(model.get());
  mj_forward(model.get(), data.get());
  const motif::HeightMap map = motif::rasterise(course.scene, course.area, 0.001);
  motif::Xoshiro256 rng(14);
  Deviation d;
  for (int i = 0; i < rays; ++i) {
    const Eigen::Vector2d xy =
        course.area.min() + Eigen::Vector2d(rng.uniform(), rng.uniform()).cwiseProduct(course.area.sizes());
    const mjtNum from[3] = {xy.x(), xy.y(), 1.0}, down[3] = {0.0, 0.0, -1.0};
    int geom = -1;
    const double distance = mj_ray(model.get(), data.get(), from, down, nullptr, 1, -1, &geom);
    if (distance < 0.0) {
      ADD_FAILURE() << "no surface under " << xy.transpose();
      continue;
    }
    const double z = 1.0 - distance;
    d.exact.push_back(std::abs(z - motif::terrain_height(course.scene, xy.x(), xy.y())));
    d.raster.push_back(std::abs(z - map.height(xy)));
  }
  return d;
}

TEST(MujocoTerrain, TheSimulatedSurfaceIsTheScenesAndTheMapsWithinTheirResolution) {
  std::vector<TerrainClass> classes = {TerrainClass::Flat};
  classes.insert(classes.end(), terrains::rough_classes.begin(), terrains::rough_classes.end());
  std::printf("%-13s %12s %12s %14s %14s %14s\n", "class", "scene max", "scene p99", "1mm-map mean", "1mm-map p99",
              "1mm-map max");
  for (TerrainClass c : classes) {
    const Deviation d = cast(c, 20000);
    ASSERT_EQ(d.exact.size(), 20000u) << terrains::name(c);
    const double exact_max = Deviation::quantile(d.exact, 1.0), exact_p99 = Deviation::quantile(d.exact, 0.99);
    double raster_mean = 0.0;
    for (double v : d.raster) raster_mean += v / static_cast<double>(d.raster.size());
    const double raster_p99 = Deviation::quantile(d.raster, 0.99), raster_max = Deviation::quantile(d.raster, 1.0);
    std::printf("%-13s %9.2e m %9.2e m %11.2e m %11.2e m %11.2e m\n", terrains::name(c).c_str(), exact_max, exact_p99,
                raster_mean, raster_p99, raster_max);
    if (c == TerrainClass::WavyDunes) {
      // A 4 mm heightfield over the dunes' waves: linear interpolation between samples.
      EXPECT_LT(exact_max, 1e-3) << terrains::name(c);
    } else {
      EXPECT_LT(exact_max, 1e-6) << terrains::name(c);  // boxes, cylinders, spheres: exact
    }
    // The 1 mm map interpolates across vertical edges: large only within a millimetre of one.
    EXPECT_LT(raster_mean, 1e-3) << terrains::name(c);
    EXPECT_LT(raster_p99, 5e-3) << terrains::name(c);
  }
}

TEST(MujocoTerrain, BadParametersAreNamed) {
  const motif::TerrainScene scene;
  const Eigen::AlignedBox2d area(Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1));
  sim::TerrainMjcfParameters p;
  p.field_spacing = 0.0;
  EXPECT_THROW(sim::terrain_mjcf(scene, area, p), std::invalid_argument);
  p = {};
  p.friction = std::nan("");
  EXPECT_THROW(sim::terrain_mjcf(scene, area, p), std::invalid_argument);
  EXPECT_THROW(sim::terrain_mjcf(scene, Eigen::AlignedBox2d(), {}), std::invalid_argument);
}

}  // namespace
