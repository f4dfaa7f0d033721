// URDF robots (motif::urdf, the target that links Debian's urdfdom): a chain between a
// named base and tip link of a URDF file becomes a SerialChain with its body spheres (for the
// obstacle cost) and capsules (for the exact FCL checks of collision/).
//
// Joints: revolute and continuous (unlimited) become revolute, prismatic prismatic; fixed
// joints are folded: those between the base and the first moving joint into its `before`,
// those after a moving joint into its `after`, so that chain link i is the frame of the last
// URDF link before moving joint i + 1 (a URDF written from a DH table, with a fixed joint per
// DH transform, loads back as exactly that DH chain). Inertias of folded links are combined
// (parallel axes) in that frame. A floating or planar joint on the path is an error.
//
// Collision geometry (per link, in the chain link's frame), a documented covering:
// - sphere r: one sphere r; capsule: the same centre, zero length;
// - cylinder (radius r, length L along its z): n = ceil(L / r) + 1 spheres evenly from -L/2
//   to L/2, each of radius sqrt(r^2 + (s/2)^2) with s = L / (n - 1) their spacing, which
//   contains the slab of the cylinder between neighbours; capsule: the axis, radius r;
// - box (sides a <= b <= c after sorting): cells of side at most a, each covered by the
//   sphere through its corners (radius half its diagonal); capsule: along the longest side,
//   radius half the diagonal of the cross-section (it contains the box);
// - a mesh is an error (give primitives for collision).
// Every malformed input (missing file, bad XML, unknown link, a closed loop, bad joint types,
// NaN or negative inertias or limits) is a std::invalid_argument naming the file and the
// link or joint.
#pragma once

#include <urdf_parser/urdf_parser.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "motif/core/check.hpp"
#include "motif/robot/body.hpp"
#include "motif/robot/chain.hpp"

namespace motif::urdf {

template <int Dof>
struct Robot {
  SerialChain<Dof> chain;
  std::vector<BodySphere> spheres;       ///< covering of the links' collision geometry
  std::vector<LinkCapsule> capsules;     ///< containing it, for exact checks
  std::vector<std::string> joint_names;  ///< the moving joints, base to tip
  std::vector<std::string> link_names;   ///< the chain's link frames: [0] the base, [i] link i
};

namespace detail {

inline RigidTransform to_transform(const ::urdf::Pose& p) {
  RigidTransform t;
  double x, y, z, w;
  p.rotation.getQuaternion(x, y, z, w);
  t.rotation = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  t.translation = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return t;
}
inline RigidTransform compose(const RigidTransform& a, const RigidTransform& b) {
  return {a.rotation * b.rotation, a.rotation * b.translation + a.translation};
}
inline RigidTransform inverse(const RigidTransform& a) {
  return {a.rotation.transpose(), -(a.rotation.transpose() * a.translation)};
}

[[noreturn]] inline void fail(const std::string& file, const std::string& what) {
  throw std::invalid_argument("motif::urdf::load: " + file + ": " + what);
}

// The joints' parent and child links straight from the XML, to name a closed loop (urdfdom
// only says that it could not build the tree).
inline void check_tree(const std::string& file, const std::string& xml) {
  static const std::regex joint_re(R"(<joint\b[^>]*\bname\s*=\s*["']([^"']*)["'][^>]*>([\s\S]*?)</joint>)");
  static const std::regex parent_re(R"(<parent\b[^>]*\blink\s*=\s*["']([^"']*)["'])");
  static const std::regex child_re(R"(<child\b[^>]*\blink\s*=\s*["']([^"']*)["'])");
  std::map<std::string, std::string> parent_of, joint_of;
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), joint_re); it != std::sregex_iterator(); ++it) {
    const std::string name = (*it)[1], body = (*it)[2];
    std::smatch p, c;
    if (!std::regex_search(body, p, parent_re) || !std::regex_search(body, c, child_re)) continue;
    const std::string child = c[1];
    if (auto found = joint_of.find(child); found != joint_of.end())
      fail(file, "link '" + child + "' is the child of joints '" + found->second + "' and '" + name +
                     "' (a closed loop; URDF describes trees)");
    parent_of[child] = p[1];
    joint_of[child] = name;
  }
  // urdfdom rejects a NaN or infinite number without saying where: name the element here.
  static const std::regex element_re(R"(<(link|joint)\b([^>]*?)(/>|>([\s\S]*?)</\1>))");
  static const std::regex name_re(R"(\bname\s*=\s*["']([^"']*)["'])");
  static const std::regex attribute_re(R"((\w+)\s*=\s*["']([^"']*)["'])");
  static const std::regex non_finite_re(R"((^|[\s+-])(nan|inf|infinity)\b)", std::regex::icase);
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), element_re); it != std::sregex_iterator(); ++it) {
    const std::string head = (*it)[2], body = (*it)[4];
    std::smatch name;
    std::regex_search(head, name, name_re);
    for (auto a = std::sregex_iterator(body.begin(), body.end(), attribute_re); a != std::sregex_iterator(); ++a)
      if (std::regex_search(std::string((*a)[2]), non_finite_re))
        fail(file, std::string((*it)[1]) + " '" + std::string(name[1]) + "': attribute " + std::string((*a)[1]) +
                       " is '" + std::string((*a)[2]) + "' (numbers must be finite)");
  }
  for (const auto& [start, ignored] : parent_of) {
    std::set<std::string> seen{start};
    for (auto at = parent_of.find(start); at != parent_of.end(); at = parent_of.find(at->second))
      if (!seen.insert(at->second).second)
        fail(file, "joints form a closed loop through link '" + at->second + "' (URDF describes trees)");
  }
}

inline bool finite(double v) {
  return std::isfinite(v);
}

// Inertia of one URDF link in the frame `to_chain` maps it into.
inline void add_inertia(const std::string& file, const ::urdf::Link& link, const RigidTransform& to_chain, double& mass,
                        Eigen::Vector3d& first_moment, Eigen::Matrix3d& second_moment) {
  if (!link.inertial) return;
  const ::urdf::Inertial& in = *link.inertial;
  const std::string at = "link '" + link.name + "' inertial ";
  if (!finite(in.mass) || in.mass < 0.0)
    fail(file, at + "mass must be finite and non-negative, got " + std::to_string(in.mass));
  Eigen::Matrix3d i;
  i << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  if (!i.allFinite()) fail(file, at + "inertia must be finite");
  if (in.ixx < 0.0 || in.iyy < 0.0 || in.izz < 0.0) fail(file, at + "inertia has a negative diagonal entry");
  const RigidTransform com = compose(to_chain, to_transform(in.origin));
  // Accumulate mass, m c and the inertia about the chain frame's origin (parallel axes).
  mass += in.mass;
  first_moment += in.mass * com.translation;
  const Eigen::Vector3d& c = com.translation;
  second_moment += com.rotation * i * com.rotation.transpose() +
                   in.mass * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
}

inline void add_geometry(const std::string& file, const ::urdf::Link& link, const RigidTransform& to_chain,
                         Index chain_link, std::vector<BodySphere>& spheres, std::vector<LinkCapsule>& capsules) {
  for (const auto& col : link.collision_array) {
    if (!col || !col->geometry) continue;
    const RigidTransform pose = compose(to_chain, to_transform(col->origin));
    auto place = [&](const Eigen::Vector3d& p) { return Eigen::Vector3d(pose.rotation * p + pose.translation); };
    const std::string at = "link '" + link.name + "' collision ";
    switch (col->geometry->type) {
      case ::urdf::Geometry::SPHERE: {
        const double r = static_cast<const ::urdf::Sphere&>(*col->geometry).radius;
        if (!finite(r) || r <= 0.0) fail(file, at + "sphere radius must be finite and positive");
        spheres.push_back({chain_link, place(Eigen::Vector3d::Zero()), r});
        capsules.push_back({chain_link, place(Eigen::Vector3d::Zero()), place(Eigen::Vector3d::Zero()), r});
        break;
      }
      case ::urdf::Geometry::CYLINDER: {
        const auto& c = static_cast<const ::urdf::Cylinder&>(*col->geometry);
        if (!finite(c.radius) || c.radius <= 0.0 || !finite(c.length) || c.length < 0.0)
          fail(file, at + "cylinder radius and length must be finite and positive");
        const int n = static_cast<int>(std::ceil(c.length / c.radius)) + 1;
        const double s = n > 1 ? c.length / (n - 1) : 0.0, r = std::sqrt(c.radius * c.radius + 0.25 * s * s);
        for (int k = 0; k < n; ++k)
          spheres.push_back({chain_link, place(Eigen::Vector3d(0, 0, -0.5 * c.length + s * k)), r});
        capsules.push_back({chain_link, place(Eigen::Vector3d(0, 0, -0.5 * c.length)),
                            place(Eigen::Vector3d(0, 0, 0.5 * c.length)), c.radius});
        break;
      }
      case ::urdf::Geometry::BOX: {
        const auto& b = static_cast<const ::urdf::Box&>(*col->geometry);
        const Eigen::Vector3d dim(b.dim.x, b.dim.y, b.dim.z);
        if (!dim.allFinite() || (dim.array() <= 0.0).any()) fail(file, at + "box sides must be finite and positive");
        const double cell = dim.minCoeff();
        Eigen::Vector3i cells;
        Eigen::Vector3d step;
        for (int a = 0; a < 3; ++a) {
          cells(a) = std::max(1, static_cast<int>(std::ceil(dim(a) / cell - 1e-9)));
          step(a) = dim(a) / cells(a);
        }
        const double r = 0.5 * step.norm();
        for (int i = 0; i < cells.x(); ++i)
          for (int j = 0; j < cells.y(); ++j)
            for (int k = 0; k < cells.z(); ++k) {
              const Eigen::Vector3d p = -0.5 * dim + step.cwiseProduct(Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5));
              spheres.push_back({chain_link, place(p), r});
            }
        int longest = 0;
        dim.maxCoeff(&longest);
        Eigen::Vector3d half = 0.5 * dim, axis = Eigen::Vector3d::Zero();
        axis(longest) = half(longest);
        half(longest) = 0.0;
        capsules.push_back({chain_link, place(-axis), place(axis), half.norm()});
        break;
      }
      default:
        fail(file, at + "is a mesh: give spheres, cylinders or boxes for collision");
    }
  }
}

}  // namespace detail

/// Loads the chain from link `base` to link `tip` of the URDF file at `path`. With a fixed
/// Dof the chain must have exactly Dof moving joints (else std::invalid_argument).
template <int Dof = Eigen::Dynamic>
Robot<Dof> load(const std::string& path, const std::string& base, const std::string& tip) {
  using detail::fail;
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("motif::urdf::load: argument 'path' names no readable file: '" + path + "'");
  std::stringstream text;
  text << in.rdbuf();
  const std::string xml = text.str();
  detail::check_tree(path, xml);
  const ::urdf::ModelInterfaceSharedPtr model = ::urdf::parseURDF(xml);
  if (!model) fail(path, "is not a valid URDF (urdfdom's message above says why)");
  const auto base_link = model->getLink(base);
  if (!base_link) fail(path, "argument 'base' names no link: '" + base + "'");
  const auto tip_link = model->getLink(tip);
  if (!tip_link) fail(path, "argument 'tip' names no link: '" + tip + "'");

  // The joints from base to tip.
  std::vector<::urdf::JointConstSharedPtr> joints;
  for (auto link = tip_link; link->name != base;) {
    const auto joint = link->parent_joint;
    if (!joint) fail(path, "link '" + tip + "' is not below link '" + base + "'");
    joints.insert(joints.begin(), joint);
    link = model->getLink(joint->parent_link_name);
    if (!link) fail(path, "joint '" + joint->name + "' has an unknown parent link");
  }
  Index moving = 0;
  for (const auto& j : joints) {
    if (j->type == ::urdf::Joint::FLOATING || j->type == ::urdf::Joint::PLANAR)
      fail(path, "joint '" + j->name + "' is " + (j->type == ::urdf::Joint::FLOATING ? "floating" : "planar") +
                     ": a chain has revolute, continuous, prismatic and fixed joints only");
    if (j->type == ::urdf::Joint::UNKNOWN) fail(path, "joint '" + j->name + "' has an unknown type");
    if (j->type != ::urdf::Joint::FIXED) ++moving;
  }
  if (moving == 0) fail(path, "no moving joint between '" + base + "' and '" + tip + "'");
  if (Dof != Eigen::Dynamic && moving != Dof)
    fail(path, "the chain from '" + base + "' to '" + tip + "' has " + std::to_string(moving) +
                   " moving joints, expected " + std::to_string(Dof));

  Robot<Dof> robot;
  SerialChain<Dof>& c = robot.chain;
  if constexpr (Dof == Eigen::Dynamic) {
    c.joints.resize(static_cast<std::size_t>(moving));
    c.links.resize(static_cast<std::size_t>(moving));
  }
  c.lower.resize(moving);
  c.upper.resize(moving);
  robot.link_names.assign(static_cast<std::size_t>(moving) + 1, base);

  // Segments: URDF links that make up chain link k (k = 0: the base), each with its
  // transform into that link's frame. The frame of chain link k is that of the last URDF link
  // before moving joint k + 1.
  struct Piece {
    ::urdf::LinkConstSharedPtr link;
    RigidTransform to_chain;  // filled once the segment's frame is known
    RigidTransform from_segment_start;
  };
  std::vector<std::vector<Piece>> segments(static_cast<std::size_t>(moving) + 1);
  segments[0].push_back({base_link, {}, {}});
  RigidTransform before;  // fixed joints before the first moving joint
  Index k = 0;
  for (const auto& j : joints) {
    const RigidTransform origin = detail::to_transform(j->parent_to_joint_origin_transform);
    const auto child = model->getLink(j->child_link_name);
    if (j->type == ::urdf::Joint::FIXED) {
      auto& seg = segments[static_cast<std::size_t>(k)];
      seg.push_back({child, {}, detail::compose(seg.back().from_segment_start, origin)});
      if (k == 0)
        before = detail::compose(before, origin);
      else
        c.joints[static_cast<std::size_t>(k - 1)].after =
            detail::compose(c.joints[static_cast<std::size_t>(k - 1)].after, origin);
      robot.link_names[static_cast<std::size_t>(k)] = child->name;
      continue;
    }
    Joint& joint = c.joints[static_cast<std::size_t>(k)];
    joint.before = k == 0 ? detail::compose(before, origin) : origin;
    Eigen::Vector3d axis(j->axis.x, j->axis.y, j->axis.z);
    if (!axis.allFinite() || axis.norm() < 1e-12) fail(path, "joint '" + j->name + "' has a zero or non-finite axis");
    joint.axis = axis.normalized();
    joint.type = j->type == ::urdf::Joint::PRISMATIC ? JointType::Prismatic : JointType::Revolute;
    double lo = -std::numeric_limits<double>::infinity(), hi = -lo;
    if (j->type != ::urdf::Joint::CONTINUOUS) {
      if (!j->limits) fail(path, "joint '" + j->name + "' has no <limit> (only continuous joints may omit it)");
      lo = j->limits->lower;
      hi = j->limits->upper;
      if (std::isnan(lo) || std::isnan(hi) || lo > hi)
        fail(path, "joint '" + j->name + "' limits must not be NaN and lower <= upper, got [" + std::to_string(lo) +
                       ", " + std::to_string(hi) + "]");
    }
    c.lower(k) = lo;
    c.upper(k) = hi;
    robot.joint_names.push_back(j->name);
    ++k;
    segments[static_cast<std::size_t>(k)].push_back({child, {}, {}});
    robot.link_names[static_cast<std::size_t>(k)] = child->name;
  }
  for (std::size_t s = 0; s < segments.size(); ++s) {
    auto& seg = segments[s];
    // Base segment: the base link's frame is link 0; later pieces sit at from_segment_start.
    // Moving segments: the last piece's frame is the link frame.
    const RigidTransform end_inverse = s == 0 ? RigidTransform{} : detail::inverse(seg.back().from_segment_start);
    double mass = 0.0;
    Eigen::Vector3d first = Eigen::Vector3d::Zero();
    Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
    for (Piece& p : seg) {
      p.to_chain = detail::compose(end_inverse, p.from_segment_start);
      detail::add_inertia(path, *p.link, p.to_chain, mass, first, second);
      detail::add_geometry(path, *p.link, p.to_chain, static_cast<Index>(s), robot.spheres, robot.capsules);
    }
    if (s == 0) continue;  // the base does not move: its inertia plays no part
    LinkInertia& L = c.links[s - 1];
    L.mass = mass;
    L.com = mass > 0.0 ? Eigen::Vector3d(first / mass) : Eigen::Vector3d::Zero();
    // Back from the frame origin to the centre of mass.
    L.inertia = second - mass * (L.com.squaredNorm() * Eigen::Matrix3d::Identity() - L.com * L.com.transpose());
  }
  c.validate("motif::urdf::load(" + path + ")");
  return robot;
}

}  // namespace motif::urdf
