// URDF robots (motif::urdf): the shipped WAM URDF loads as exactly barrett_wam.hpp (FK,
// Jacobian, RNEA, spheres at 1,000 configurations), the LittleDog URDF as littledog.hpp's
// legs, prismatic and continuous joints and the geometry covering behave as documented, and
// every kind of bad file is a std::invalid_argument naming the file and the part.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <motif/core/random.hpp>
#include <motif/robots/barrett_wam.hpp>
#include <motif/robots/littledog.hpp>
#include <motif/urdf/urdf.hpp>
#include <string>

using motif::Index;

namespace {

const std::string dir = MOTIF_URDF_DIR;

// Writes `xml` to a temporary file and returns its path.
std::string write_temp(const std::string& name, const std::string& xml) {
  const std::string path = ::testing::TempDir() + "/" + name + ".urdf";
  std::ofstream(path) << xml;
  return path;
}
std::string message_of_load(const std::string& path, const std::string& base, const std::string& tip) {
  try {
    motif::urdf::load(path, base, tip);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}
bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

std::string two_link(const std::string& joint_type, const std::string& extra_joint = "",
                     const std::string& inertia = "0.01",
                     const std::string& limit = "<limit lower=\"-1\" upper=\"1\" velocity=\"1\" effort=\"1\"/>") {
  return "<robot name=\"t\"><link name=\"a\"/><link name=\"b\"><inertial><mass value=\"1\"/><inertia ixx=\"" + inertia +
         "\" iyy=\"0.01\" izz=\"0.01\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>"
         "<joint name=\"j\" type=\"" +
         joint_type +
         "\"><parent link=\"a\"/><child link=\"b\"/><origin xyz=\"0 0 0.1\"/>"
         "<axis xyz=\"0 0 1\"/>" +
         limit + "</joint>" + extra_joint + "</robot>";
}

}  // namespace

TEST(Urdf, WamEqualsTheCppModel) {
  const auto wam = motif::robots::barrett_wam();
  const auto loaded = motif::urdf::load<7>(dir + "/barrett_wam.urdf", "wam_base", "wam_link7");
  EXPECT_EQ(loaded.joint_names.front(), "wam_j1");
  EXPECT_EQ(loaded.link_names.back(), "wam_link7");
  ASSERT_EQ(loaded.spheres.size(), wam.spheres.size());
  motif::ChainData<7> a, b;
  motif::Xoshiro256 g(5);
  double worst_fk = 0.0, worst_jac = 0.0, worst_tau = 0.0, worst_sphere = 0.0;
  for (int n = 0; n < 1000; ++n) {
    Eigen::Matrix<double, 7, 1> q, qd, qdd;
    for (Index i = 0; i < 7; ++i) {
      q(i) = wam.chain.lower(i) + g.uniform() * (wam.chain.upper(i) - wam.chain.lower(i));
      qd(i) = -1.0 + 2.0 * g.uniform();
      qdd(i) = -2.0 + 4.0 * g.uniform();
    }
    motif::forward_kinematics(wam.chain, q, a);
    motif::forward_kinematics(loaded.chain, q, b);
    for (Index l = 1; l <= 7; ++l)
      worst_fk = std::max(worst_fk,
                          (motif::link_pose(wam.chain, a, l).matrix() - motif::link_pose(loaded.chain, b, l).matrix())
                              .cwiseAbs()
                              .maxCoeff());
    Eigen::Matrix<double, 6, 7> ja, jb;
    motif::jacobian(wam.chain, a, 7, wam.tool.translation, ja);
    motif::jacobian(loaded.chain, b, 7, wam.tool.translation, jb);
    worst_jac = std::max(worst_jac, (ja - jb).cwiseAbs().maxCoeff());
    Eigen::Matrix<double, 7, 1> ta, tb;
    motif::inverse_dynamics(wam.chain, q, qd, qdd, Eigen::Vector3d(0, 0, -9.81), a, ta);
    motif::inverse_dynamics(loaded.chain, q, qd, qdd, Eigen::Vector3d(0, 0, -9.81), b, tb);
    worst_tau = std::max(worst_tau, (ta - tb).cwiseAbs().maxCoeff());
    Eigen::Matrix3Xd ca, cb;
    motif::sphere_centers(wam.chain, a, wam.spheres, ca);
    motif::sphere_centers(loaded.chain, b, loaded.spheres, cb);
    worst_sphere = std::max(worst_sphere, (ca - cb).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst_fk, 1e-12);
  EXPECT_LT(worst_jac, 1e-12);
  EXPECT_LT(worst_tau, 1e-12);
  EXPECT_LT(worst_sphere, 1e-12);
  for (std::size_t s = 0; s < wam.spheres.size(); ++s) EXPECT_EQ(loaded.spheres[s].radius, wam.spheres[s].radius);
  EXPECT_EQ(loaded.chain.lower, wam.chain.lower);
  EXPECT_EQ(loaded.chain.upper, wam.chain.upper);
}

TEST(Urdf, DynamicLoadAndCheckedFixedLoad) {
  const auto dyn = motif::urdf::load<Eigen::Dynamic>(dir + "/barrett_wam.urdf", "wam_base", "wam_link7");
  EXPECT_EQ(dyn.chain.dof(), 7);
  const std::string m = [&] {
    try {
      motif::urdf::load<6>(dir + "/barrett_wam.urdf", "wam_base", "wam_link7");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  }();
  EXPECT_TRUE(contains(m, "7 moving joints, expected 6")) << m;
  // A shorter chain: base to link 3.
  EXPECT_EQ(motif::urdf::load(dir + "/barrett_wam.urdf", "wam_base", "wam_link3").chain.dof(), 3);
}

TEST(Urdf, LittleDogLegsEqualTheCppModel) {
  const auto dog = motif::robots::littledog();
  const char* names[4] = {"lf", "rf", "lh", "rh"};
  for (motif::robots::Leg l : motif::robots::all_legs) {
    const std::string n = names[static_cast<int>(l)];
    const auto leg = motif::urdf::load<3>(dir + "/littledog.urdf", "body", n + "_lower_leg");
    const auto to_foot = motif::urdf::load<3>(dir + "/littledog.urdf", "body", n + "_foot");
    const auto& c = dog.chain(l);
    motif::ChainData<3> a, b, f;
    double worst = 0.0, worst_tau = 0.0;
    for (double s : {0.0, 0.4, 1.3}) {
      const Eigen::Vector3d q = dog.stance(l) + Eigen::Vector3d(0.1 * s, -0.2 * s, 0.3 * s);
      motif::forward_kinematics(c, q, a);
      motif::forward_kinematics(leg.chain, q, b);
      motif::forward_kinematics(to_foot.chain, q, f);
      for (Index k = 1; k <= 3; ++k)
        worst = std::max(
            worst,
            (motif::link_pose(c, a, k).matrix() - motif::link_pose(leg.chain, b, k).matrix()).cwiseAbs().maxCoeff());
      // The foot link's frame (the folded fixed joint) is the foot centre.
      worst = std::max(
          worst, (motif::link_pose(to_foot.chain, f, 3).translation() - dog.foot_position(l, q)).cwiseAbs().maxCoeff());
      Eigen::Vector3d ta, tb;
      motif::inverse_dynamics(c, q, q, q, Eigen::Vector3d(0, 0, -9.81), a, ta);
      motif::inverse_dynamics(to_foot.chain, q, q, q, Eigen::Vector3d(0, 0, -9.81), f, tb);
      worst_tau = std::max(worst_tau, (ta - tb).cwiseAbs().maxCoeff());
    }
    EXPECT_LT(worst, 1e-12) << n;
    EXPECT_LT(worst_tau, 1e-12) << n;
    // The foot sphere sits at the foot centre; the shin cylinder is covered by spheres.
    ASSERT_FALSE(to_foot.spheres.empty());
    EXPECT_EQ(to_foot.spheres.back().radius, 0.0103);
    EXPECT_LT(to_foot.spheres.back().center.norm(), 1e-15);
  }
}

TEST(Urdf, CoveringContainsTheGeometry) {
  // A box 0.3 x 0.1 x 0.05 and a cylinder r 0.02, length 0.15 on one link: every point of each
  // solid (on a grid) lies in some covering sphere, and inside the capsule.
  const std::string xml =
      "<robot name=\"t\"><link name=\"a\"/><link name=\"b\">"
      "<collision><origin xyz=\"0.1 0 0\" rpy=\"0.3 0.2 0.1\"/><geometry><box size=\"0.3 0.1 "
      "0.05\"/></geometry></collision>"
      "<collision><origin xyz=\"0 0.2 0\" rpy=\"1.0 0 0\"/><geometry><cylinder radius=\"0.02\" "
      "length=\"0.15\"/></geometry></collision>"
      "</link><joint name=\"j\" type=\"continuous\"><parent link=\"a\"/><child link=\"b\"/><axis xyz=\"0 0 "
      "1\"/></joint></robot>";
  const auto r = motif::urdf::load(write_temp("cover", xml), "a", "b");
  EXPECT_TRUE(std::isinf(r.chain.lower(0)) && std::isinf(r.chain.upper(0)));  // continuous
  ASSERT_EQ(r.capsules.size(), 2u);
  auto covered = [&](const Eigen::Vector3d& p) {
    for (const auto& s : r.spheres)
      if ((p - s.center).norm() <= s.radius + 1e-12) return true;
    return false;
  };
  auto in_capsule = [](const motif::LinkCapsule& c, const Eigen::Vector3d& p) {
    const Eigen::Vector3d d = c.p1 - c.p0;
    const double t = d.squaredNorm() > 0 ? std::clamp((p - c.p0).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
    return (p - (c.p0 + t * d)).norm() <= c.radius + 1e-12;
  };
  const Eigen::Matrix3d box_r =
      (Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  const Eigen::Matrix3d cyl_r = Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitX()).toRotationMatrix();
  int box_points = 0, cyl_points = 0;
  for (int i = 0; i <= 10; ++i)
    for (int j = 0; j <= 10; ++j)
      for (int k = 0; k <= 10; ++k) {
        const Eigen::Vector3d u(i / 10.0 - 0.5, j / 10.0 - 0.5, k / 10.0 - 0.5);
        const Eigen::Vector3d pb = box_r * u.cwiseProduct(Eigen::Vector3d(0.3, 0.1, 0.05)) + Eigen::Vector3d(0.1, 0, 0);
        EXPECT_TRUE(covered(pb));
        EXPECT_TRUE(in_capsule(r.capsules[0], pb));
        ++box_points;
        const double angle = 2 * M_PI * i / 10.0, rad = 0.02 * j / 10.0;
        const Eigen::Vector3d pc =
            cyl_r * Eigen::Vector3d(rad * std::cos(angle), rad * std::sin(angle), 0.15 * (k / 10.0 - 0.5)) +
            Eigen::Vector3d(0, 0.2, 0);
        EXPECT_TRUE(covered(pc));
        EXPECT_TRUE(in_capsule(r.capsules[1], pc));
        ++cyl_points;
      }
  EXPECT_EQ(box_points, 1331);
  EXPECT_EQ(cyl_points, 1331);
}

TEST(Urdf, PrismaticJoint) {
  const auto r = motif::urdf::load(write_temp("prismatic", two_link("prismatic")), "a", "b");
  EXPECT_EQ(r.chain.joints[0].type, motif::JointType::Prismatic);
  motif::ChainData<Eigen::Dynamic> d;
  motif::forward_kinematics(r.chain, Eigen::VectorXd::Constant(1, 0.25), d);
  EXPECT_NEAR(motif::link_pose(r.chain, d, 1).translation().z(), 0.35, 1e-15);
}

TEST(Urdf, BadFilesNameTheFileAndThePart) {
  const std::string missing = message_of_load("/nonexistent/robot.urdf", "a", "b");
  EXPECT_TRUE(contains(missing, "'path'") && contains(missing, "/nonexistent/robot.urdf")) << missing;
  const std::string bad_xml = write_temp("malformed", "<robot name=\"t\"><link name=\"a\"></robot");
  EXPECT_TRUE(contains(message_of_load(bad_xml, "a", "b"), bad_xml));
  const std::string ok = write_temp("ok", two_link("revolute"));
  EXPECT_TRUE(contains(message_of_load(ok, "nope", "b"), "'base' names no link: 'nope'"));
  EXPECT_TRUE(contains(message_of_load(ok, "a", "nope"), "'tip' names no link: 'nope'"));
  EXPECT_TRUE(contains(message_of_load(ok, "b", "a"), "not below link 'b'"));
  const std::string loop = write_temp(
      "loop",
      two_link("revolute", "<joint name=\"back\" type=\"fixed\"><parent link=\"b\"/><child link=\"a\"/></joint>"));
  EXPECT_TRUE(contains(message_of_load(loop, "a", "b"), "closed loop")) << message_of_load(loop, "a", "b");
  const std::string two_parents =
      write_temp("two_parents",
                 "<robot name=\"t\"><link name=\"a\"/><link name=\"b\"/><link name=\"c\"/>"
                 "<joint name=\"j1\" type=\"fixed\"><parent link=\"a\"/><child link=\"c\"/></joint>"
                 "<joint name=\"j2\" type=\"fixed\"><parent link=\"b\"/><child link=\"c\"/></joint></robot>");
  const std::string tp = message_of_load(two_parents, "a", "c");
  EXPECT_TRUE(contains(tp, "link 'c'") && contains(tp, "'j1'") && contains(tp, "'j2'")) << tp;
  for (const char* type : {"floating", "planar"}) {
    const std::string m = message_of_load(write_temp(type, two_link(type)), "a", "b");
    EXPECT_TRUE(contains(m, "joint 'j'") && contains(m, type)) << m;
  }
  const std::string negative = message_of_load(write_temp("negative", two_link("revolute", "", "-0.5")), "a", "b");
  EXPECT_TRUE(contains(negative, "link 'b'") && contains(negative, "negative")) << negative;
  const std::string nan_inertia = message_of_load(write_temp("nan_inertia", two_link("revolute", "", "nan")), "a", "b");
  EXPECT_TRUE(contains(nan_inertia, "link 'b'")) << nan_inertia;
  const std::string bad_limit = message_of_load(
      write_temp("bad_limit",
                 two_link("revolute", "", "0.01", "<limit lower=\"1\" upper=\"-1\" velocity=\"1\" effort=\"1\"/>")),
      "a", "b");
  EXPECT_TRUE(contains(bad_limit, "joint 'j'") && contains(bad_limit, "limits")) << bad_limit;
  const std::string nan_limit = message_of_load(
      write_temp("nan_limit",
                 two_link("revolute", "", "0.01", "<limit lower=\"nan\" upper=\"1\" velocity=\"1\" effort=\"1\"/>")),
      "a", "b");
  EXPECT_TRUE(contains(nan_limit, "joint 'j'")) << nan_limit;
}
