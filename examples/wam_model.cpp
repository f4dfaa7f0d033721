// Draws the shipped WAM model: writes the link origins and collision spheres for a few
// configurations to DIR/wam_model.json, which examples/plot_wam_model.py turns into a PNG.
//
//   motif_wam_model [--out DIR]
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <motif/robots/barrett_wam.hpp>
#include <string>

#include "out_dir.hpp"

int main(int argc, char** argv) {
  const auto dir = motif::examples::out_dir(argc, argv, "motif_wam_model");
  if (!dir) return 2;
  const std::filesystem::path& out = *dir;
  const auto wam = motif::robots::barrett_wam();
  struct Pose {
    const char* name;
    Eigen::Matrix<double, 7, 1> q;
  };
  Pose poses[4];
  poses[0] = {"zero", Eigen::Matrix<double, 7, 1>::Zero()};
  poses[1] = {"home", wam.home};
  poses[2].name = "reach";
  poses[2].q << 0.3, 0.9, 0.0, 1.2, 0.0, 0.8, 0.0;
  poses[3].name = "side";
  poses[3].q << -1.2, 0.5, 0.8, 1.9, -0.5, -0.7, 1.0;

  std::ofstream json(out / "wam_model.json");
  json << std::setprecision(6) << "{\"poses\": [\n";
  motif::ChainData<7> data;
  Eigen::Matrix3Xd centers;
  for (int p = 0; p < 4; ++p) {
    motif::forward_kinematics(wam.chain, poses[p].q, data);
    motif::sphere_centers(wam.chain, data, wam.spheres, centers);
    json << (p ? ",\n" : "") << "  {\"name\": \"" << poses[p].name << "\", \"origins\": [[0,0,0]";
    for (std::size_t i = 0; i < 7; ++i)
      json << ",[" << data.origin[i].x() << "," << data.origin[i].y() << "," << data.origin[i].z() << "]";
    const Eigen::Vector3d tool = data.rotation[6] * wam.tool.translation + data.origin[6];
    json << "], \"tool\": [" << tool.x() << "," << tool.y() << "," << tool.z() << "], \"spheres\": [";
    for (Eigen::Index s = 0; s < centers.cols(); ++s)
      json << (s ? "," : "") << "[" << centers(0, s) << "," << centers(1, s) << "," << centers(2, s) << ","
           << wam.spheres[static_cast<std::size_t>(s)].radius << "]";
    json << "]}";
  }
  json << "\n]}\n";
  std::cout << "wrote " << (out / "wam_model.json").string() << "\n";
}
