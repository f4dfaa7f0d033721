// The scene files that viewer/ animates (format motif-scene/1, docs/viewer.md): fixed shapes,
// bodies made of shapes with one pose per frame, and overlays (lines, loops, points) that are
// either fixed (one frame) or given per frame. The examples fill a Scene from their own
// robots and worlds (the arm's FK, a MuJoCo model) and write it next to their JSON results.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace viewer {

using Rgba = std::array<double, 4>;

/// One primitive. Poses are in the owning body's frame (the world's for fixed shapes).
/// box: `size` is the full extent; sphere: `radius`; capsule and cylinder: `radius` and
/// `length` (of the axis, along local z, centred on `position`); ellipsoid: `size` are the
/// radii; heightfield (fixed only): `heights` row-major, `rows` along y from `origin` in
/// steps of `cell`, `cols` along x.
struct Shape {
  std::string type = "box";
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  double radius = 0.0, length = 0.0;
  Rgba color{0.6, 0.6, 0.6, 1.0};
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  Eigen::Vector2d cell = Eigen::Vector2d::Zero();
  int rows = 0, cols = 0;
  std::vector<double> heights;

  static Shape box(const Eigen::Vector3d& size, const Eigen::Vector3d& centre, const Rgba& c) {
    Shape s;
    s.size = size;
    s.position = centre;
    s.color = c;
    return s;
  }
  static Shape sphere(double radius, const Eigen::Vector3d& centre, const Rgba& c) {
    Shape s;
    s.type = "sphere";
    s.radius = radius;
    s.position = centre;
    s.color = c;
    return s;
  }
  /// A capsule from a to b (a sphere where they coincide).
  static Shape capsule(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius, const Rgba& c) {
    Shape s;
    s.type = "capsule";
    s.radius = radius;
    s.length = (b - a).norm();
    s.position = 0.5 * (a + b);
    if (s.length > 0.0) s.rotation = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), b - a);
    s.color = c;
    return s;
  }
};

struct Body {
  std::string name;
  std::vector<Shape> shapes;
};

struct Pose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
};

/// kind: "line" (a polyline), "loop" (closed), "segments" (point pairs), "points" (markers of
/// `radius`). One entry in
/// `frames` draws it throughout; otherwise one entry per frame.
struct Overlay {
  std::string name, kind = "line";
  Rgba color{0.1, 0.3, 0.9, 1.0};
  double radius = 0.01;
  std::vector<std::vector<Eigen::Vector3d>> frames;
};

struct Scene {
  std::string title;
  std::string follow;            ///< the body that the camera centres on and the browser test locates
  double camera_distance = 0.0;  ///< m from the followed body at the start; 0: the viewer frames the bodies
  std::vector<Shape> fixed;
  std::vector<Body> bodies;
  std::vector<double> times;              ///< s, one per frame
  std::vector<std::vector<Pose>> frames;  ///< per frame, one pose per body
  std::vector<Overlay> overlays;

  void add_frame(double t, std::vector<Pose> poses) {
    times.push_back(t);
    frames.push_back(std::move(poses));
  }

  /// Throws std::invalid_argument naming the field unless the scene is consistent: a pose per
  /// body in every frame, overlays with one or all frames, finite numbers, known types.
  void validate() const {
    const auto fail = [](const std::string& what) {
      throw std::invalid_argument("viewer::Scene: argument '" + what + "' is invalid");
    };
    if (frames.size() != times.size()) fail("times");
    const auto finite = [](const Eigen::Vector3d& v) { return v.allFinite(); };
    const auto check_shape = [&](const Shape& s, bool is_fixed) {
      static const char* known[] = {"box", "sphere", "capsule", "cylinder", "ellipsoid", "heightfield"};
      bool ok = false;
      for (const char* k : known) ok = ok || s.type == k;
      if (!ok || (s.type == "heightfield" && !is_fixed)) fail("shape.type (" + s.type + ")");
      if (!finite(s.position) || !s.rotation.coeffs().allFinite() || !finite(s.size) || !std::isfinite(s.radius) ||
          !std::isfinite(s.length))
        fail("shape (" + s.type + ")");
      if (s.type == "heightfield" &&
          (s.rows < 2 || s.cols < 2 || s.heights.size() != std::size_t(s.rows) * std::size_t(s.cols)))
        fail("shape.heights");
      for (double h : s.heights)
        if (!std::isfinite(h)) fail("shape.heights");
    };
    for (const Shape& s : fixed) check_shape(s, true);
    bool follow_found = follow.empty();
    for (const Body& b : bodies) {
      for (const Shape& s : b.shapes) check_shape(s, false);
      follow_found = follow_found || b.name == follow;
    }
    if (!follow_found) fail("follow (" + follow + ")");
    if (!(camera_distance >= 0.0) || !std::isfinite(camera_distance)) fail("camera_distance");
    for (std::size_t k = 0; k < frames.size(); ++k) {
      if (frames[k].size() != bodies.size()) fail("frames[" + std::to_string(k) + "]");
      if (!std::isfinite(times[k]) || (k > 0 && times[k] < times[k - 1])) fail("times");
      for (const Pose& p : frames[k])
        if (!finite(p.position) || !p.rotation.coeffs().allFinite()) fail("frames[" + std::to_string(k) + "]");
    }
    for (const Overlay& o : overlays) {
      if (o.kind != "line" && o.kind != "loop" && o.kind != "points" && o.kind != "segments")
        fail("overlay.kind (" + o.kind + ")");
      if (o.frames.size() != 1 && o.frames.size() != frames.size()) fail("overlay.frames (" + o.name + ")");
      for (const auto& f : o.frames) {
        if (o.kind == "segments" && f.size() % 2 != 0) fail("overlay.frames (" + o.name + ": odd segment ends)");
        for (const Eigen::Vector3d& p : f)
          if (!finite(p)) fail("overlay (" + o.name + ")");
      }
    }
  }

  void write(std::ostream& os) const {
    validate();
    const auto prec = os.precision(6);
    const auto v3 = [&](const Eigen::Vector3d& v) { os << '[' << v.x() << ", " << v.y() << ", " << v.z() << ']'; };
    const auto q4 = [&](const Eigen::Quaterniond& q) {
      os << '[' << q.w() << ", " << q.x() << ", " << q.y() << ", " << q.z() << ']';
    };
    const auto rgba = [&](const Rgba& c) { os << '[' << c[0] << ", " << c[1] << ", " << c[2] << ", " << c[3] << ']'; };
    const auto text = [&](const std::string& s) {
      os << '"';
      for (char ch : s) {
        if (ch == '"' || ch == '\\') os << '\\';
        os << ch;
      }
      os << '"';
    };
    const auto shape = [&](const Shape& s) {
      os << "{\"type\": ";
      text(s.type);
      os << ", \"position\": ";
      v3(s.position);
      os << ", \"rotation\": ";
      q4(s.rotation);
      os << ", \"color\": ";
      rgba(s.color);
      if (s.type == "box" || s.type == "ellipsoid") {
        os << ", \"size\": ";
        v3(s.size);
      } else if (s.type == "heightfield") {
        os << ", \"origin\": [" << s.origin.x() << ", " << s.origin.y() << "], \"cell\": [" << s.cell.x() << ", "
           << s.cell.y() << "], \"rows\": " << s.rows << ", \"cols\": " << s.cols << ", \"heights\": [";
        for (std::size_t i = 0; i < s.heights.size(); ++i) os << (i ? ", " : "") << s.heights[i];
        os << ']';
      } else {
        os << ", \"radius\": " << s.radius << ", \"length\": " << s.length;
      }
      os << '}';
    };
    os << "{\"format\": \"motif-scene/1\", \"title\": ";
    text(title);
    os << ", \"follow\": ";
    text(follow);
    os << ", \"camera\": {\"distance\": " << camera_distance << "}";
    os << ",\n \"fixed\": [";
    for (std::size_t i = 0; i < fixed.size(); ++i) {
      os << (i ? ",\n  " : "\n  ");
      shape(fixed[i]);
    }
    os << "],\n \"bodies\": [";
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      os << (i ? ",\n  " : "\n  ") << "{\"name\": ";
      text(bodies[i].name);
      os << ", \"shapes\": [";
      for (std::size_t k = 0; k < bodies[i].shapes.size(); ++k) {
        os << (k ? ", " : "");
        shape(bodies[i].shapes[k]);
      }
      os << "]}";
    }
    os << "],\n \"times\": [";
    for (std::size_t k = 0; k < times.size(); ++k) os << (k ? ", " : "") << times[k];
    // A frame is one flat list: x y z qw qx qy qz per body.
    os << "],\n \"frames\": [";
    for (std::size_t k = 0; k < frames.size(); ++k) {
      os << (k ? ",\n  [" : "\n  [");
      for (std::size_t b = 0; b < frames[k].size(); ++b) {
        const Pose& p = frames[k][b];
        os << (b ? ", " : "") << p.position.x() << ", " << p.position.y() << ", " << p.position.z() << ", "
           << p.rotation.w() << ", " << p.rotation.x() << ", " << p.rotation.y() << ", " << p.rotation.z();
      }
      os << ']';
    }
    os << "],\n \"overlays\": [";
    for (std::size_t i = 0; i < overlays.size(); ++i) {
      const Overlay& o = overlays[i];
      os << (i ? ",\n  " : "\n  ") << "{\"name\": ";
      text(o.name);
      os << ", \"kind\": ";
      text(o.kind);
      os << ", \"color\": ";
      rgba(o.color);
      os << ", \"radius\": " << o.radius << ", \"frames\": [";
      for (std::size_t k = 0; k < o.frames.size(); ++k) {
        os << (k ? ", [" : "[");
        for (std::size_t j = 0; j < o.frames[k].size(); ++j) {
          os << (j ? ", " : "");
          v3(o.frames[k][j]);
        }
        os << ']';
      }
      os << "]}";
    }
    os << "]}\n";
    os.precision(prec);
  }
};

}  // namespace viewer
