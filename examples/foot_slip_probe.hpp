// A MuJoCo probe of how far a loaded LittleDog foot slips on a candidate foothold (for
// calibrating the synthetic expert's slip rule, examples/foothold_expert.hpp): the terrain
// within 2 cm of the foothold as a height field at the map's 1 mm, the foot as a sphere of
// the robot's foot radius on three slide joints (a foot on a leg does not roll), carrying the
// stance load (a third of the robot's weight, as the foot's own mass: an external force on a
// light body sinks it through MuJoCo's soft contact) until it settles, then pushed
// sideways with a fraction of that load; the slip is how far it ends, horizontally, from
// where it was placed. Example code: MuJoCo is an optional dependency of the examples.
#pragma once

#include <mujoco/mujoco.h>
#include <unistd.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <motif/geometry/height_map.hpp>
#include <motif/robots/littledog.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace foot_slip_probe {

struct Settings {
  double friction = 0.8;              ///< foot-terrain sliding friction (rubber on wood; the seed does not say)
  double load = 8.2;                  ///< N: a third of LittleDog's ~2.5 kg weight
  double side_fraction = 0.3;         ///< the sideways push as a fraction of the load
  double settle = 0.15, push = 0.25;  ///< s
};

class Probe {
 public:
  static constexpr int half = 20;  // 41 x 41 samples at 1 mm: 4 cm square
  static constexpr double elevation = 0.15, base = 0.01;

  explicit Probe(const Settings& s = {}) : s_(s) {
    const std::filesystem::path file =
        std::filesystem::temp_directory_path() / ("motif_foot_probe_" + std::to_string(::getpid()) + ".xml");
    {
      std::ofstream xml(file);
      xml << "<mujoco><option timestep=\"0.0005\" gravity=\"0 0 -9.81\"/>"
          << "<asset><hfield name=\"t\" nrow=\"" << 2 * half + 1 << "\" ncol=\"" << 2 * half + 1 << "\" size=\""
          << 0.001 * half << " " << 0.001 * half << " " << elevation << " " << base << "\"/></asset>"
          << "<worldbody><geom type=\"hfield\" hfield=\"t\" friction=\"" << s_.friction << " 0.005 0.0001\"/>"
          << "<body name=\"foot\" pos=\"0 0 0\">"
          << "<joint name=\"x\" type=\"slide\" axis=\"1 0 0\" damping=\"0.5\"/>"
          << "<joint name=\"y\" type=\"slide\" axis=\"0 1 0\" damping=\"0.5\"/>"
          << "<joint name=\"z\" type=\"slide\" axis=\"0 0 1\" damping=\"0.5\"/>"
          << "<geom type=\"sphere\" size=\"" << motif::robots::LittleDog::foot_radius << "\" mass=\"" << s_.load / 9.81
          << "\" friction=\"" << s_.friction << " 0.005 0.0001\"/></body></worldbody></mujoco>";
    }
    char error[1000] = "";
    model_.reset(mj_loadXML(file.c_str(), nullptr, error, sizeof error));
    std::filesystem::remove(file);
    if (!model_) throw std::runtime_error(std::string("foot_slip_probe: cannot load the probe model: ") + error);
    data_.reset(mj_makeData(model_.get()));
    foot_ = mj_name2id(model_.get(), mjOBJ_BODY, "foot");
  }

  /// Horizontal slip (m) of the foot pressed onto `map` at `foothold` and pushed along `heading`.
  double slip(const motif::HeightMap& map, const Eigen::Vector2d& foothold, double heading) {
    mjModel* m = model_.get();
    mjData* d = data_.get();
    // Heights around the foothold, relative to the lowest, as MuJoCo's [0, 1] elevations
    // (row r along y, column c along x).
    const int n = 2 * half + 1;
    double lo = std::numeric_limits<double>::infinity();
    std::vector<double> h(static_cast<std::size_t>(n * n));
    for (int r = 0; r < n; ++r)
      for (int c = 0; c < n; ++c) {
        const double z = map.height(foothold + 0.001 * Eigen::Vector2d(c - half, r - half));
        h[static_cast<std::size_t>(r * n + c)] = z;
        lo = std::min(lo, z);
      }
    for (int k = 0; k < n * n; ++k)
      m->hfield_data[k] = static_cast<float>(std::clamp((h[static_cast<std::size_t>(k)] - lo) / elevation, 0.0, 1.0));
    mj_resetData(m, d);
    // Start the foot 1 mm above where it would touch when lowered (its centre over the
    // foothold): the highest of the nodes under it, each lifted by the sphere's profile.
    const double r = motif::robots::LittleDog::foot_radius;
    double touch = -std::numeric_limits<double>::infinity();
    for (int rr = half - 11; rr <= half + 11; ++rr)
      for (int c = half - 11; c <= half + 11; ++c) {
        const double dx = 0.001 * (c - half), dy = 0.001 * (rr - half), d2 = dx * dx + dy * dy;
        if (d2 <= r * r) touch = std::max(touch, h[static_cast<std::size_t>(rr * n + c)] + std::sqrt(r * r - d2));
      }
    d->qpos[2] = touch - lo + 0.001;
    auto run = [&](double seconds, double fx, double fy) {
      const int steps = static_cast<int>(seconds / m->opt.timestep);
      for (int k = 0; k < steps; ++k) {
        d->xfrc_applied[6 * foot_ + 0] = fx;
        d->xfrc_applied[6 * foot_ + 1] = fy;
        mj_step(m, d);
      }
    };
    // The slip counts from where the foot was placed: a foot that slides off an edge or down
    // a rock face while it takes the load has slipped as much as one pushed off.
    run(s_.settle, 0.0, 0.0);
    const double side = s_.side_fraction * s_.load;
    run(s_.push, side * std::cos(heading), side * std::sin(heading));
    const Eigen::Vector2d after(d->qpos[0], d->qpos[1]);
    if (!std::isfinite(after.x()) || !std::isfinite(after.y())) throw std::runtime_error("foot_slip_probe: diverged");
    return after.norm();
  }

  const Settings& settings() const noexcept { return s_; }

 private:
  struct ModelDeleter {
    void operator()(mjModel* m) const noexcept { mj_deleteModel(m); }
  };
  struct DataDeleter {
    void operator()(mjData* d) const noexcept { mj_deleteData(d); }
  };
  Settings s_;
  std::unique_ptr<mjModel, ModelDeleter> model_;
  std::unique_ptr<mjData, DataDeleter> data_;
  int foot_ = -1;
};

}  // namespace foot_slip_probe
