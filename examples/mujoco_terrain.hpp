// A TerrainScene (geometry/terrain.hpp) for MuJoCo: its boxes, lying cylinders and spheres as
// geoms of the same shapes (exact), its wave patches (dunes) as heightfields at a few
// millimetres, its floor as a plane, so that what the planner's height map samples and what
// the simulated feet touch agree up to the heightfield's interpolation. MuJoCo's contact on a
// very dense heightfield sinks feet (its per-geom contact cap), hence the coarse default.
// Example code: MuJoCo is an optional dependency of the examples (issue 14).
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <motif/geometry/terrain.hpp>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace motif::examples::sim {

struct TerrainMjcfParameters {
  double field_spacing = 0.004;  ///< m: the heightfields' largest sample spacing
  double friction = 0.8;         ///< sliding friction of every terrain geom (as the robot's)
  double contact_time = 0.005;   ///< s: MuJoCo's solref time constant (as the robot's; 10 steps)
};

/// MJCF fragments and the heightfields' samples, which MuJoCo takes after loading
/// (`fill_heightfields`): the elevations are not in the XML.
struct TerrainMjcf {
  std::string assets;  ///< <hfield> elements, for <asset>
  std::string geoms;   ///< terrain geoms, for <worldbody>
  struct Field {
    std::string name;
    int nrow = 0, ncol = 0;
    std::vector<float> data;  ///< row-major, rows along y (from its minimum), in [0, 1]
  };
  std::vector<Field> fields;
};

namespace detail_terrain {

inline std::string quat_attribute(const Eigen::Matrix3d& r) {
  const Eigen::Quaterniond q(r);
  std::ostringstream s;
  s.precision(17);
  s << "quat=\"" << q.w() << " " << q.x() << " " << q.y() << " " << q.z() << "\"";
  return s.str();
}

}  // namespace detail_terrain

/// The scene over `area`: terrain geoms have contype 0 and conaffinity 1 (the robot's geoms
/// the reverse), so they touch the robot and not each other.
inline TerrainMjcf terrain_mjcf(const TerrainScene& scene, const Eigen::AlignedBox2d& area,
                                const TerrainMjcfParameters& params = {}) {
  if (!(params.field_spacing > 0.0) || !std::isfinite(params.field_spacing))
    throw std::invalid_argument("terrain_mjcf: argument 'params.field_spacing' must be finite and positive");
  if (!(params.friction > 0.0) || !std::isfinite(params.friction))
    throw std::invalid_argument("terrain_mjcf: argument 'params.friction' must be finite and positive");
  if (!(params.contact_time > 0.0) || !std::isfinite(params.contact_time))
    throw std::invalid_argument("terrain_mjcf: argument 'params.contact_time' must be finite and positive");
  if (area.isEmpty() || !area.min().allFinite() || !area.max().allFinite())
    throw std::invalid_argument("terrain_mjcf: argument 'area' must be a finite, non-empty rectangle");
  TerrainMjcf out;
  std::ostringstream g;
  g.precision(17);
  const std::string common = " contype=\"0\" conaffinity=\"1\" condim=\"3\" friction=\"" +
                             std::to_string(params.friction) + " 0.005 0.0001\" solref=\"" +
                             std::to_string(params.contact_time) + " 1\"";
  const Eigen::Vector2d c = area.center(), h = 0.5 * area.sizes();
  g << "<geom name=\"terrain_floor\" type=\"plane\" pos=\"" << c.x() << " " << c.y() << " " << scene.floor
    << "\" size=\"" << h.x() + 0.5 << " " << h.y() + 0.5 << " 0.05\"" << common << "/>\n";
  int n = 0;
  for (const TerrainBox& b : scene.boxes)
    g << "<geom name=\"terrain_box" << n++ << "\" type=\"box\" pos=\"" << b.centre.x() << " " << b.centre.y() << " "
      << b.centre.z() << "\" size=\"" << b.half_extents.x() << " " << b.half_extents.y() << " " << b.half_extents.z()
      << "\" " << detail_terrain::quat_attribute(b.rotation) << common << "/>\n";
  n = 0;
  for (const TerrainCylinder& y : scene.cylinders) {
    // MuJoCo's cylinder runs along its local z: turn z onto x, then yaw about the vertical.
    const Eigen::Matrix3d r = (Eigen::AngleAxisd(y.yaw, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(0.5 * std::numbers::pi, Eigen::Vector3d::UnitY()))
                                  .toRotationMatrix();
    g << "<geom name=\"terrain_cylinder" << n++ << "\" type=\"cylinder\" pos=\"" << y.centre.x() << " " << y.centre.y()
      << " " << y.centre.z() << "\" size=\"" << y.radius << " " << y.half_length << "\" "
      << detail_terrain::quat_attribute(r) << common << "/>\n";
  }
  n = 0;
  for (const TerrainSphere& s : scene.spheres)
    g << "<geom name=\"terrain_sphere" << n++ << "\" type=\"sphere\" pos=\"" << s.centre.x() << " " << s.centre.y()
      << " " << s.centre.z() << "\" size=\"" << s.radius << "\"" << common << "/>\n";
  std::ostringstream a;
  a.precision(17);
  n = 0;
  for (const TerrainWaves& w : scene.waves) {
    TerrainMjcf::Field f;
    f.name = "terrain_waves" + std::to_string(n++);
    const Eigen::Vector2d lo = w.region.min(), size = w.region.sizes();
    f.ncol = static_cast<int>(std::ceil(size.x() / params.field_spacing)) + 1;
    f.nrow = static_cast<int>(std::ceil(size.y() / params.field_spacing)) + 1;
    std::vector<double> z(static_cast<std::size_t>(f.nrow) * static_cast<std::size_t>(f.ncol));
    double zmin = std::numeric_limits<double>::infinity(), zmax = -zmin;
    for (int r = 0; r < f.nrow; ++r)
      for (int col = 0; col < f.ncol; ++col) {
        // Samples on the region's closed boundary, nudged inside so that top_of sees them.
        const double x = std::clamp(lo.x() + size.x() * col / (f.ncol - 1), lo.x(), w.region.max().x());
        const double y = std::clamp(lo.y() + size.y() * r / (f.nrow - 1), lo.y(), w.region.max().y());
        const double v = motif::detail::top_of(w, x, y);
        z[static_cast<std::size_t>(r * f.ncol + col)] = v;
        zmin = std::min(zmin, v);
        zmax = std::max(zmax, v);
      }
    // The elevation range a little above the true maximum, so no sample is clipped at 1.
    const double range = (zmax - zmin) * (1.0 + 1e-6) + 1e-6;
    f.data.resize(z.size());
    for (std::size_t i = 0; i < z.size(); ++i) f.data[i] = static_cast<float>((z[i] - zmin) / range);
    const double base = std::max(0.005, zmin - scene.floor);
    a << "<hfield name=\"" << f.name << "\" nrow=\"" << f.nrow << "\" ncol=\"" << f.ncol << "\" size=\""
      << 0.5 * size.x() << " " << 0.5 * size.y() << " " << range << " " << base << "\"/>\n";
    g << "<geom name=\"" << f.name << "\" type=\"hfield\" hfield=\"" << f.name << "\" pos=\"" << w.region.center().x()
      << " " << w.region.center().y() << " " << zmin << "\"" << common << "/>\n";
    out.fields.push_back(std::move(f));
  }
  out.assets = a.str();
  out.geoms = g.str();
  return out;
}

/// Copies the heightfields' samples into a model loaded from an MJCF holding `terrain`.
inline void fill_heightfields(mjModel* model, const TerrainMjcf& terrain) {
  for (const auto& f : terrain.fields) {
    const int id = mj_name2id(model, mjOBJ_HFIELD, f.name.c_str());
    if (id < 0 || model->hfield_nrow[id] != f.nrow || model->hfield_ncol[id] != f.ncol)
      throw std::invalid_argument("fill_heightfields: the model has no heightfield '" + f.name + "' of its size");
    std::copy(f.data.begin(), f.data.end(), model->hfield_data + model->hfield_adr[id]);
  }
}

}  // namespace motif::examples::sim
