// Draws the shipped LittleDog model: the body, legs at the nominal stance and at two other
// poses, with shin capsules and feet, to DIR/littledog_model.json for
// examples/plot_littledog_model.py.
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <motif/robots/littledog.hpp>
#include <string>

#include "out_dir.hpp"

int main(int argc, char** argv) {
  const auto dir = motif::examples::out_dir(argc, argv, "motif_littledog_model");
  if (!dir) return 2;
  const std::filesystem::path& out = *dir;
  using motif::robots::Leg;
  const auto dog = motif::robots::littledog();
  const char* names[] = {"stance", "left front raised", "crouch"};
  std::ofstream json(out / "littledog_model.json");
  json << std::setprecision(6) << "{\"body\": [0.3, 0.18, 0.05], \"foot_radius\": " << dog.foot_radius
       << ", \"shin_radius\": " << dog.shin_radius << ", \"poses\": [\n";
  motif::ChainData<3> d;
  for (int p = 0; p < 3; ++p) {
    json << (p ? ",\n" : "") << "  {\"name\": \"" << names[p] << "\", \"legs\": [";
    Eigen::Matrix<double, 12, 1> all;
    for (Leg l : motif::robots::all_legs) {
      Eigen::Vector3d q = dog.stance(l);
      if (p == 1 && l == Leg::LeftFront) q = Eigen::Vector3d(0.1, 0.2, -2.3);
      if (p == 2) q = Eigen::Vector3d(0.0, 1.4 * dog.front(l), -2.3 * dog.front(l));
      all.segment<3>(3 * static_cast<int>(l)) = q;
      motif::forward_kinematics(dog.chain(l), q, d);
      const Eigen::Vector3d hip = dog.chain(l).joints[0].before.translation;
      const Eigen::Vector3d foot = dog.foot_position(l, q);
      json << (l == Leg::LeftFront ? "" : ",") << "[[" << hip.x() << "," << hip.y() << "," << hip.z() << "]";
      for (int k = 0; k < 3; ++k)
        json << ",[" << d.origin[k].x() << "," << d.origin[k].y() << "," << d.origin[k].z() << "]";
      json << ",[" << foot.x() << "," << foot.y() << "," << foot.z() << "]]";
    }
    const Eigen::Vector3d com = motif::robots::littledog_center_of_mass(dog, Eigen::Isometry3d::Identity(), all);
    json << "], \"com\": [" << com.x() << "," << com.y() << "," << com.z() << "]}";
  }
  json << "\n]}\n";
  std::cout << "wrote " << (out / "littledog_model.json").string() << "\n";
}
