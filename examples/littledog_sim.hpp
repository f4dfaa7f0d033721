// LittleDog in MuJoCo (examples/mujoco/littledog.xml) on a TerrainScene, with the seed's
// low-level control as issue 14 words it: a 400 Hz joint PD on the planned joints and a
// 100 Hz feed-forward of the stance legs' torques that hold the body up, from a static force
// distribution (the least-norm foot forces that balance gravity about the measured centre of
// mass) mapped through each stance leg's transposed foot Jacobian. That feed-forward stands
// in for the seed's floating-base inverse dynamics (docs/robots.md). Deterministic: MuJoCo
// with a fixed timestep and no noise. Example code: MuJoCo is an optional dependency.
#pragma once

#include <unistd.h>

#include <Eigen/Dense>
#include <array>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <motif/optim/qp.hpp>
#include <motif/robots/littledog.hpp>
#include <mutex>
#include <stdexcept>
#include <string>

#include "mujoco_hand.hpp"
#include "mujoco_terrain.hpp"

namespace motif::examples::sim {

using Joints12 = Eigen::Matrix<double, 12, 1>;

struct LittleDogControl {
  double kp = 8.0;         ///< N m / rad (an assumption: the reference has no gains)
  double kd = 0.2;         ///< N m s / rad
  double pd_rate = 400.0;  ///< Hz (the seed's joint loop)
  double ff_rate = 100.0;  ///< Hz (the seed's planning-rate feed-forward)
  double gravity = 9.81;   ///< m / s^2, as the model's
  /// The force distribution's cost of a foot force's part along its contact (the measured
  /// contact normal; vertical without contact) relative to its part along the normal: above 0
  /// the least-norm forces lean towards each contact's normal, away from its friction cone's rim.
  /// 0 (the walk's): at 10 the training tables moved by no more than rounding does
  /// (docs/robots.md, "Walking").
  double tangential_weight = 0.0;
  /// Floating-base inverse dynamics in place of the static force distribution, the seed's
  /// controller (Buchli et al. 2009; Kalakrishnan et al. 2011): the body's desired acceleration
  /// (its reference's, plus body_kp times the pose error and body_kd times the velocity error,
  /// per kg: 1/s^2 and 1/s) and the stance feet held still give the generalised acceleration;
  /// the contact forces that best produce it on the six unactuated rows are found within a
  /// friction pyramid of coefficient `friction` with at least `min_normal` N per stance foot
  /// (regularised by the least norm, tangential_weight applying); the joint torques are the
  /// remaining rows of M qdd + h - Jc' f. The joint PD then corrects only what the model
  /// misses, at stance_kp / stance_kd on the stance legs. Off: the walks of earlier runs.
  bool inverse_dynamics = false;
  double body_kp = 100.0, body_kd = 20.0;          ///< position: 1/s^2, 1/s
  double rotation_kp = 100.0, rotation_kd = 20.0;  ///< orientation: 1/s^2, 1/s
  double friction = 0.5;                           ///< the pyramid's coefficient (below the terrain's)
  double min_normal = 1.0;                         ///< N per stance foot
  double stance_kp = 8.0, stance_kd = 0.2;         ///< the stance legs' joint PD under inverse dynamics
  double force_regularisation = 1e-3;              ///< weight of |f|^2 against the wrench residual
  /// The seed's force P control (sec 5.3.9, at the joint loop's rate): each stance foot's
  /// measured force (its sensor) is driven towards the force the feed-forward expects of it
  /// (the static distribution's or inverse dynamics'), by adding -J' force_kp (expected -
  /// measured) to that leg's torques. A foot on an unperceived bump carries more than expected
  /// and gives way; one over a dip carries less and pushes down. 0: off (the earlier walks).
  double force_kp = 0.0;
  void validate() const {
    for (const auto& [name, v] :
         {std::pair{"kp", kp}, {"kd", kd}, {"pd_rate", pd_rate}, {"ff_rate", ff_rate}, {"gravity", gravity}})
      if (!(v > 0.0) || !std::isfinite(v))
        throw std::invalid_argument(std::string("LittleDogSim: argument 'control.") + name +
                                    "' must be finite and positive");
    if (!(tangential_weight >= 0.0) || !std::isfinite(tangential_weight))
      throw std::invalid_argument("LittleDogSim: argument 'control.tangential_weight' must be finite and non-negative");
    for (const auto& [name, v] : {std::pair{"body_kp", body_kp},
                                  {"body_kd", body_kd},
                                  {"rotation_kp", rotation_kp},
                                  {"rotation_kd", rotation_kd},
                                  {"friction", friction},
                                  {"min_normal", min_normal},
                                  {"stance_kp", stance_kp},
                                  {"stance_kd", stance_kd},
                                  {"force_kp", force_kp}})
      if (!(v >= 0.0) || !std::isfinite(v))
        throw std::invalid_argument(std::string("LittleDogSim: argument 'control.") + name +
                                    "' must be finite and non-negative");
    if (!(force_regularisation > 0.0) || !std::isfinite(force_regularisation))
      throw std::invalid_argument("LittleDogSim: argument 'control.force_regularisation' must be finite and positive");
  }
};

/// Where the body should be (inverse dynamics' feedback): world position, velocity and
/// acceleration of the body frame's origin, and its rotation (held: no angular velocity).
struct BodyReference {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
};

class LittleDogSim {
 public:
  /// Loads `model_file` (littledog.xml) with `scene`'s terrain over `area` added to its world.
  /// `terrain.friction` becomes every geom's sliding friction, the robot's too (MuJoCo takes
  /// the larger of a contact's two).
  LittleDogSim(const std::string& model_file, const TerrainScene& scene, const Eigen::AlignedBox2d& area,
               const LittleDogControl& control = {}, const TerrainMjcfParameters& terrain_params = {})
      : control_(control) {
    control_.validate();
    if (!(terrain_params.friction > 0.0) || !std::isfinite(terrain_params.friction))
      throw std::invalid_argument("LittleDogSim: argument 'terrain.friction' must be finite and positive");
    std::ifstream in(model_file);
    if (!in) throw std::invalid_argument("LittleDogSim: argument 'model_file' cannot be read: " + model_file);
    std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const TerrainMjcf terrain = terrain_mjcf(scene, area, terrain_params);
    const std::size_t world = xml.find("<worldbody>");
    if (world == std::string::npos) throw std::invalid_argument("LittleDogSim: 'model_file' has no <worldbody>");
    xml.insert(world + 11, "\n" + terrain.geoms);
    xml.insert(xml.find("<worldbody>"), "<asset>\n" + terrain.assets + "</asset>\n");
    {
      // One file per simulation (several are built at once on threads), and one load at a
      // time: MuJoCo's XML parser is not documented as thread-safe.
      static std::mutex loading;
      static std::atomic<long> serial{0};
      const std::lock_guard<std::mutex> lock(loading);
      const std::filesystem::path file =
          std::filesystem::temp_directory_path() /
          ("motif_littledog_" + std::to_string(::getpid()) + "_" + std::to_string(serial++) + ".xml");
      std::ofstream(file) << xml;
      try {
        model_ = load_model(file.string());
      } catch (...) {
        std::filesystem::remove(file);
        throw;
      }
      std::filesystem::remove(file);
    }
    fill_heightfields(model_.get(), terrain);
    for (int g = 0; g < model_->ngeom; ++g) model_->geom_friction[3 * g] = terrain_params.friction;
    data_ = make_data(model_.get());
    const double dt = model_->opt.timestep;
    pd_every_ = static_cast<int>(std::lround(1.0 / (control_.pd_rate * dt)));
    ff_every_ = static_cast<int>(std::lround(1.0 / (control_.ff_rate * dt)));
    if (pd_every_ < 1 || std::abs(pd_every_ * dt * control_.pd_rate - 1.0) > 1e-9)
      throw std::invalid_argument("LittleDogSim: argument 'control.pd_rate' must divide the model's step rate");
    if (ff_every_ < 1 || std::abs(ff_every_ * dt * control_.ff_rate - 1.0) > 1e-9)
      throw std::invalid_argument("LittleDogSim: argument 'control.ff_rate' must divide the model's step rate");
    body_ = id_of(model_.get(), mjOBJ_BODY, "body");
    for (robots::Leg l : robots::all_legs) {
      const auto i = static_cast<std::size_t>(l);
      foot_site_[i] = id_of(model_.get(), mjOBJ_SITE, (std::string(robots::leg_name(l)) + "_foot").c_str());
      foot_sensor_[i] = id_of(model_.get(), mjOBJ_SENSOR, (std::string(robots::leg_name(l)) + "_foot_force").c_str());
      shin_geom_[i] = id_of(model_.get(), mjOBJ_GEOM, (std::string(robots::leg_name(l)) + "_shin").c_str());
      foot_geom_[i] = id_of(model_.get(), mjOBJ_GEOM, (std::string(robots::leg_name(l)) + "_foot").c_str());
    }
    target_.setZero();
    feed_forward_.setZero();
    force_correction_.setZero();
    force_jacobian_.setZero(3, model_->nv);
    stance_.fill(true);
  }

  /// Puts the robot at rest: body position, orientation and the 12 joints (leg-major).
  void reset(const Eigen::Vector3d& body_position, const Eigen::Quaterniond& body_rotation, const Joints12& q) {
    mj_resetData(model_.get(), data_.get());
    for (int k = 0; k < 3; ++k) data_->qpos[k] = body_position(k);
    const Eigen::Quaterniond r = body_rotation.normalized();
    data_->qpos[3] = r.w(), data_->qpos[4] = r.x(), data_->qpos[5] = r.y(), data_->qpos[6] = r.z();
    for (int i = 0; i < 12; ++i) data_->qpos[7 + i] = q(i);
    target_ = q;
    steps_ = 0;
    reference_ = BodyReference{};
    reference_.position = body_position;
    reference_.rotation = r.toRotationMatrix();
    mj_forward(model_.get(), data_.get());
  }

  /// What the joint loop tracks, and which legs carry the body (their feed-forward).
  void command(const Joints12& target, const std::array<bool, 4>& stance) {
    target_ = target;
    stance_ = stance;
  }
  /// The same, with where the body should be (read by inverse dynamics; kept until the next).
  void command(const Joints12& target, const std::array<bool, 4>& stance, const BodyReference& body) {
    command(target, stance);
    reference_ = body;
  }

  /// Advances by whole simulation steps, running the controller at its rates.
  void run(double seconds) {
    const long n = std::lround(seconds / model_->opt.timestep);
    for (long s = 0; s < n; ++s) {
      if (steps_ % ff_every_ == 0) update_feed_forward();
      if (steps_ % pd_every_ == 0) {
        const bool force_control = control_.force_kp > 0.0;
        if (force_control) update_force_correction();
        for (int i = 0; i < 12; ++i) {
          const bool soft = control_.inverse_dynamics && stance_[static_cast<std::size_t>(i / 3)];
          const double kp = soft ? control_.stance_kp : control_.kp, kd = soft ? control_.stance_kd : control_.kd;
          double tau = kp * (target_(i) - data_->qpos[7 + i]) - kd * data_->qvel[6 + i] + feed_forward_(i);
          if (force_control) tau += force_correction_(i);
          data_->ctrl[i] = tau;
          peak_torque_ = std::max(peak_torque_, std::abs(tau));
        }
      }
      mj_step(model_.get(), data_.get());
      ++steps_;
    }
  }

  double time() const { return data_->time; }
  Eigen::Vector3d body_position() const { return vec_at(data_->xpos + 3 * body_); }
  Eigen::Quaterniond body_rotation() const { return quat_at(data_->xquat + 4 * body_); }
  /// The body's linear velocity in the world (the free joint's).
  Eigen::Vector3d body_velocity() const { return vec_at(data_->qvel); }
  /// True while a geom of the trunk itself (not a leg) touches the terrain.
  bool trunk_on_ground() const {
    for (int c = 0; c < data_->ncon; ++c)
      if (model_->geom_bodyid[data_->contact[c].geom1] == body_ ||
          model_->geom_bodyid[data_->contact[c].geom2] == body_)
        return true;
    return false;
  }
  Joints12 joints() const { return Eigen::Map<const Joints12>(data_->qpos + 7); }
  Eigen::Vector3d foot_position(robots::Leg l) const {
    return vec_at(data_->site_xpos + 3 * foot_site_[static_cast<std::size_t>(l)]);
  }
  /// The terrain's force on the foot, in the world.
  Eigen::Vector3d foot_force(robots::Leg l) const {
    const auto i = static_cast<std::size_t>(l);
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> r(data_->site_xmat + 9 * foot_site_[i]);
    return -(r * vec_at(data_->sensordata + model_->sensor_adr[foot_sensor_[i]]));
  }
  double peak_torque() const { return peak_torque_; }
  /// The terrain's force on a stance foot that the last feed-forward update asked for (world;
  /// zero for a swing leg or when no distribution was found): force P control's reference.
  Eigen::Vector3d expected_foot_force(robots::Leg l) const { return expected_force_[static_cast<std::size_t>(l)]; }
  /// The normal force (N) of the terrain's contacts on a leg's shin.
  double shin_contact(robots::Leg l) const { return contact_normal(shin_geom_[static_cast<std::size_t>(l)]); }
  /// The unit normal of the terrain's contacts on a foot (towards the foot; the force-weighted
  /// mean over its contacts), vertical while it has none.
  Eigen::Vector3d foot_contact_normal(robots::Leg l) const {
    const int geom = foot_geom_[static_cast<std::size_t>(l)];
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    for_contacts(geom, [&](const mjContact& k, double normal_force) {
      const Eigen::Vector3d frame_x(k.frame[0], k.frame[1], k.frame[2]);  // from geom1 to geom2
      n += normal_force * (k.geom2 == geom ? frame_x : Eigen::Vector3d(-frame_x));
    });
    return n.norm() > 1e-9 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::UnitZ();
  }
  const mjModel* model() const { return model_.get(); }
  const mjData* data() const { return data_.get(); }

 private:
  // visit(contact, |normal force|) for each of the terrain's contacts on `geom`.
  template <class Visit>
  void for_contacts(int geom, Visit&& visit) const {
    for (int c = 0; c < data_->ncon; ++c) {
      const mjContact& k = data_->contact[c];
      if (k.geom1 != geom && k.geom2 != geom) continue;
      mjtNum f[6];
      mj_contactForce(model_.get(), data_.get(), c, f);
      visit(k, std::abs(f[0]));
    }
  }
  double contact_normal(int geom) const {
    double sum = 0.0;
    for_contacts(geom, [&](const mjContact&, double normal_force) { sum += normal_force; });
    return sum;
  }
  // Forces f (3 per stance foot) with sum f = m g z and sum (p - c) x f = 0 of least
  // sum f' W f, W = n n' + (1 + tangential_weight)(I - n n') per foot (n its contact normal),
  // then tau = -J' f per stance leg (the foot pushes the ground with -f).
  void update_feed_forward() {
    for (auto& e : expected_force_) e.setZero();
    if (control_.inverse_dynamics) return inverse_dynamics();
    feed_forward_.setZero();
    int n = 0;
    for (bool s : stance_) n += s;
    if (n < 2) return;
    const Eigen::Vector3d c = vec_at(data_->subtree_com + 3 * body_);
    const bool weighted = control_.tangential_weight > 0.0;
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(6, 3 * n), w_inv;
    if (weighted) w_inv = Eigen::MatrixXd::Zero(3 * n, 3 * n);
    int k = 0;
    for (robots::Leg l : robots::all_legs) {
      if (!stance_[static_cast<std::size_t>(l)]) continue;
      const Eigen::Vector3d p = foot_position(l) - c;
      a.block<3, 3>(0, 3 * k).setIdentity();
      a.block<3, 3>(3, 3 * k) << 0, -p.z(), p.y(), p.z(), 0, -p.x(), -p.y(), p.x(), 0;
      if (weighted) {
        const Eigen::Vector3d u = foot_contact_normal(l);
        const Eigen::Matrix3d nn = u * u.transpose();
        w_inv.block<3, 3>(3 * k, 3 * k) = nn + (Eigen::Matrix3d::Identity() - nn) / (1.0 + control_.tangential_weight);
      }
      ++k;
    }
    Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Zero();
    b(2) = mj_getTotalmass(model_.get()) * control_.gravity;
    // Unweighted, the plain least-norm formula (its rounding, so that the walks of earlier
    // runs repeat bit for bit).
    const Eigen::VectorXd f = weighted
                                  ? Eigen::VectorXd(w_inv * a.transpose() * (a * w_inv * a.transpose()).ldlt().solve(b))
                                  : Eigen::VectorXd(a.transpose() * (a * a.transpose()).ldlt().solve(b));
    Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor> jac(3, model_->nv);
    k = 0;
    for (robots::Leg l : robots::all_legs) {
      const auto i = static_cast<std::size_t>(l);
      if (!stance_[i]) continue;
      mj_jacSite(model_.get(), data_.get(), jac.data(), nullptr, foot_site_[i]);
      const int leg = 3 * static_cast<int>(l);
      feed_forward_.segment<3>(leg) = -jac.middleCols<3>(6 + leg).transpose() * f.segment<3>(3 * k);
      expected_force_[i] = f.segment<3>(3 * k);
      ++k;
    }
  }

  // Force P control: -J' force_kp (expected - measured) on each stance leg whose feed-forward
  // expects a force (none while the distribution has no solution).
  void update_force_correction() {
    force_correction_.setZero();
    auto& jac = force_jacobian_;  // sized once: this runs at the joint loop's rate
    for (robots::Leg l : robots::all_legs) {
      const auto i = static_cast<std::size_t>(l);
      if (!stance_[i] || expected_force_[i].squaredNorm() == 0.0) continue;
      mj_jacSite(model_.get(), data_.get(), jac.data(), nullptr, foot_site_[i]);
      const int leg = 3 * static_cast<int>(l);
      force_correction_.segment<3>(leg) =
          -control_.force_kp * (jac.middleCols<3>(6 + leg).transpose() * (expected_force_[i] - foot_force(l)));
    }
  }

  // Floating-base inverse dynamics (control.inverse_dynamics): M qdd + h = S' tau + Jc' f.
  // qdd: the body's desired acceleration, the stance feet's joints such that those feet do not
  // accelerate (Jc qdd = 0, the small Jc' qd term left out), the swing leg's joints 0 (its PD
  // tracks). f: the forces on the stance feet that best give the six body rows, within friction
  // pyramids about the measured contact normals. tau: the joint rows.
  void inverse_dynamics() {
    feed_forward_.setZero();
    const int nv = model_->nv;
    std::array<int, 4> legs{};
    int n = 0;
    for (robots::Leg l : robots::all_legs)
      if (stance_[static_cast<std::size_t>(l)]) legs[static_cast<std::size_t>(n++)] = static_cast<int>(l);
    // The body's desired acceleration in qvel's coordinates: the free joint's linear part in
    // the world, its angular part in the body's frame.
    const Eigen::Matrix3d R = body_rotation().toRotationMatrix();
    const Eigen::Vector3d v = body_velocity();
    const Eigen::Vector3d w_body = vec_at(data_->qvel + 3);
    const Eigen::AngleAxisd error(reference_.rotation * R.transpose());
    const Eigen::Vector3d a = reference_.acceleration + control_.body_kp * (reference_.position - body_position()) +
                              control_.body_kd * (reference_.velocity - v);
    const Eigen::Vector3d alpha_world =
        control_.rotation_kp * (error.angle() * error.axis()) - control_.rotation_kd * (R * w_body);
    Eigen::VectorXd qdd = Eigen::VectorXd::Zero(nv);
    qdd.head<3>() = a;
    qdd.segment<3>(3) = R.transpose() * alpha_world;
    std::array<Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor>, 4> jac;
    for (int k = 0; k < n; ++k) {
      const int l = legs[static_cast<std::size_t>(k)];
      auto& j = jac[static_cast<std::size_t>(k)];
      j.resize(3, nv);
      mj_jacSite(model_.get(), data_.get(), j.data(), nullptr, foot_site_[static_cast<std::size_t>(l)]);
      const Eigen::Matrix3d jl = j.middleCols<3>(6 + 3 * l);
      const Eigen::Vector3d rhs = -(j.leftCols<6>() * qdd.head<6>());
      qdd.segment<3>(6 + 3 * l) =
          (jl.transpose() * jl + 1e-8 * Eigen::Matrix3d::Identity()).ldlt().solve(jl.transpose() * rhs);
    }
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> M(nv, nv);
    mj_fullM(model_.get(), M.data(), data_->qM);
    const Eigen::VectorXd need = M * qdd + Eigen::Map<const Eigen::VectorXd>(data_->qfrc_bias, nv);
    Eigen::VectorXd f = Eigen::VectorXd::Zero(3 * n);
    if (n > 0) {
      // min |B f - need_base|^2 + r f' W f subject to the pyramids and the least normal force.
      Eigen::MatrixXd B(6, 3 * n), C = Eigen::MatrixXd::Zero(5 * n, 3 * n), W = Eigen::MatrixXd::Zero(3 * n, 3 * n);
      Eigen::VectorXd d = Eigen::VectorXd::Zero(5 * n);
      for (int k = 0; k < n; ++k) {
        const auto l = static_cast<robots::Leg>(legs[static_cast<std::size_t>(k)]);
        B.middleCols<3>(3 * k) = jac[static_cast<std::size_t>(k)].leftCols<6>().transpose();
        const Eigen::Vector3d u = foot_contact_normal(l);
        const Eigen::Vector3d t1 = u.unitOrthogonal(), t2 = u.cross(t1);
        const Eigen::Matrix3d nn = u * u.transpose();
        W.block<3, 3>(3 * k, 3 * k) = nn + (1.0 + control_.tangential_weight) * (Eigen::Matrix3d::Identity() - nn);
        int row = 5 * k;
        for (const Eigen::Vector3d& t : {t1, Eigen::Vector3d(-t1), t2, Eigen::Vector3d(-t2)})
          C.block<1, 3>(row++, 3 * k) = (t - control_.friction * u).transpose();
        C.block<1, 3>(row, 3 * k) = -u.transpose();
        d(row) = -control_.min_normal;
      }
      const Eigen::MatrixXd H = B.transpose() * B + control_.force_regularisation * W;
      const Eigen::VectorXd g = -(B.transpose() * need.head<6>());
      const QpResult qp = solve_qp(H, g, Eigen::MatrixXd(0, 3 * n), Eigen::VectorXd(0), C, d);
      if (qp.status == Status::Converged) {
        f = qp.x;
        for (int k = 0; k < n; ++k)
          expected_force_[static_cast<std::size_t>(legs[static_cast<std::size_t>(k)])] = f.segment<3>(3 * k);
      }
    }
    Eigen::VectorXd tau = need.tail(nv - 6);
    for (int k = 0; k < n; ++k)
      tau -= jac[static_cast<std::size_t>(k)].rightCols(nv - 6).transpose() * f.segment<3>(3 * k);
    feed_forward_ = tau.head<12>();
  }

  LittleDogControl control_;
  BodyReference reference_;
  ModelPtr model_;
  DataPtr data_;
  int pd_every_ = 1, ff_every_ = 1, body_ = 0;
  long steps_ = 0;
  std::array<int, 4> foot_site_{}, foot_sensor_{}, shin_geom_{}, foot_geom_{};
  Joints12 target_, feed_forward_, force_correction_;
  Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor> force_jacobian_;
  std::array<Eigen::Vector3d, 4> expected_force_{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                                 Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  std::array<bool, 4> stance_{};
  double peak_torque_ = 0.0;
};

}  // namespace motif::examples::sim
