// The ten terrain classes (examples/terrain_classes.hpp): one training and one held-out module
// of each, rasterised at the seed's 1 mm, and a whole course. Writes DIR/terrains.json (the
// drawn parameters, height statistics, and the heights every 5 mm for the picture; plot
// with examples/plot_terrains.py, which draws terrain_classes.png).
//
//   motif_terrains [--out DIR]
#include <chrono>
#include <fstream>
#include <iostream>

#include "out_dir.hpp"
#include "terrain_classes.hpp"

namespace {

constexpr double resolution = 0.001;  // the seed's scan resolution
constexpr int stride = 5;             // the picture's samples: every 5 mm

void write_module(std::ostream& json, const terrains::ModuleRecord& rec, const motif::HeightMap& map, double seconds) {
  const Eigen::MatrixXd& h = map.heights();
  json << "{\"class\": \"" << terrains::name(rec.terrain) << "\", \"split\": \""
       << (rec.split == terrains::Split::Training ? "training" : "held_out") << "\", \"seed\": " << rec.seed
       << ", \"parameters\": {";
  for (std::size_t k = 0; k < rec.parameters.size(); ++k)
    json << (k ? ", " : "") << "\"" << rec.parameters[k].first << "\": " << rec.parameters[k].second;
  json << "}, \"samples\": [" << h.rows() << ", " << h.cols() << "], \"min_height\": " << h.minCoeff()
       << ", \"max_height\": " << h.maxCoeff() << ", \"raster_seconds\": " << seconds
       << ", \"stride_m\": " << stride * resolution << ",\n     \"heights\": [";
  for (motif::Index i = 0; i < h.rows(); i += stride) {
    json << (i ? ",\n       [" : "[");
    for (motif::Index j = 0; j < h.cols(); j += stride) json << (j ? ", " : "") << std::round(h(i, j) * 1e4) / 1e4;
    json << "]";
  }
  json << "]}";
}

}  // namespace

int main(int argc, char** argv) {
  const auto out = motif::examples::out_dir(argc, argv, "motif_terrains");
  if (!out) return 2;
  std::ofstream json(*out / "terrains.json");
  json << "{\"resolution\": " << resolution << ", \"module_length\": " << terrains::module_length
       << ", \"held_out_seed_base\": " << terrains::held_out_seed_base << ",\n \"modules\": [\n";
  bool first = true;
  for (terrains::TerrainClass c : terrains::rough_classes)
    for (terrains::Split split : {terrains::Split::Training, terrains::Split::HeldOut}) {
      const std::uint64_t seed = split == terrains::Split::Training ? 1 : terrains::held_out_seed_base + 1;
      motif::TerrainScene scene;
      const auto region = terrains::module_region(0);
      const terrains::ModuleRecord rec = terrains::add_module(scene, c, split, seed, region);
      const auto t0 = std::chrono::steady_clock::now();
      const motif::HeightMap map = motif::rasterise(scene, region, resolution);
      const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      json << (first ? "  " : ",\n  ");
      first = false;
      write_module(json, rec, map, secs);
      std::cout << terrains::name(c) << (split == terrains::Split::Training ? " (training)" : " (held-out)")
                << ": heights " << map.heights().minCoeff() << " .. " << map.heights().maxCoeff() << " m, "
                << map.heights().rows() << " x " << map.heights().cols() << " samples in " << secs * 1e3 << " ms\n";
    }
  // A whole course at 1 mm: what the planner of the next chapters reads.
  const terrains::Course course =
      terrains::make_course(terrains::TerrainClass::Rocks, terrains::TerrainClass::Logs, terrains::Split::Training, 7);
  const auto t0 = std::chrono::steady_clock::now();
  const motif::HeightMap map = motif::rasterise(course.scene, course.area, resolution);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  json << "\n ],\n \"course\": {\"modules\": [\"flat\", \"rocks\", \"logs\", \"flat\"], \"seed\": 7, \"samples\": ["
       << map.heights().rows() << ", " << map.heights().cols() << "], \"raster_seconds\": " << secs << "}\n}\n";
  std::cout << "course flat|rocks|logs|flat: " << map.heights().rows() << " x " << map.heights().cols()
            << " samples at 1 mm in " << secs << " s\nwrote " << (*out / "terrains.json").string() << "\n";
  return 0;
}
