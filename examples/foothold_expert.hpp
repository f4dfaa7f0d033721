// The synthetic foothold expert of motif_foothold_learning (seed sec 5.4): no human is here,
// so a hidden rule of the foothold's geometry at the full 1 mm resolution stands in for the
// seed's demonstrator. The library never includes this file (scripts/check_rooms.py and the
// room_rules test enforce it); the learner sees only the candidates' features and the
// expert's choices.
//
// The rule follows the seed's criteria, each through a non-linear transform, so that it is
// neither one of the learner's features nor linear in them (the example reports the R^2 of
// its best linear fit):
//  - slip on a tilted contact: a logistic of the slope the loaded foot can slide down, how
//    far the foot sphere's resting centre can sink within a few millimetres of where it was
//    placed over that distance (on a plane, the plane's slope), its reach, threshold and width
//    calibrated on training terrains against a MuJoCo probe (examples/foot_slip_probe.hpp);
//  - a foot stuck in a tight pocket (the rim rising above the contact on most sides within
//    12-20 mm), while a mild concavity (a rim 1-5 mm up on average) beats flat ground, as
//    the seed's Fig 5.6 says;
//  - the distance to a drop-off edge (a point within 4 cm more than 2 cm below the contact);
//  - shin and knee clearance at the robot's pose for that foothold (the library's pose
//    finder), every millimetre along the shin against the highest terrain under it;
//  - stability (the next support triangle's in-radius, saturating) and progress (saturating).
// Its choice is noisy (Gumbel noise on the utility: an imperfect demonstrator).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <iomanip>
#include <istream>
#include <limits>
#include <motif/core/random.hpp>
#include <motif/locomotion/foot_contact.hpp>
#include <motif/locomotion/foothold_scorer.hpp>
#include <motif/locomotion/pose_features.hpp>
#include <numbers>
#include <ostream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace foothold_expert {

using motif::Index;

struct Parameters {
  // Slip: risk = 1 / (1 + exp(-(s - slip_tilt) / slip_width)) with s = sphere_descent(reach) /
  // reach; the three constants are replaced by the probe's calibration (motif_foothold_learning
  // does it on training terrains and writes them to foothold_expert.txt for the walks).
  double slip_reach = 0.005, slip_tilt = 0.42, slip_width = 0.08, slip_weight = 3.0;
  // Pockets: stuck when the rim rises more than pocket_depth on more than pocket_fraction of
  // 16 directions; a mild concavity (mean rim in [mild_lo, mild_hi]) earns mild_bonus.
  double pocket_depth = 0.008, pocket_fraction = 0.6, pocket_weight = 2.0;
  double mild_lo = 0.001, mild_hi = 0.005, mild_bonus = 0.4;
  // Drop-off edges: penalty edge_weight * exp(-distance / edge_scale).
  double edge_drop = 0.02, edge_radius = 0.04, edge_scale = 0.008, edge_weight = 2.5;
  // Shin and knee: penalty weight * (shortfall / margin)^2 below the margins.
  double shin_margin = 0.008, shin_weight = 3.0, knee_margin = 0.02, knee_weight = 1.0;
  // Stability and progress (saturating): reward weight * min(value, cap).
  double stability_cap = 0.035, stability_weight = 40.0, progress_cap = 0.08, progress_weight = 15.0;
  double lateral_weight = 200.0;  ///< times the squared lateral step
  double noise = 0.15;            ///< Gumbel scale on the utility
  double clearly_worse = 0.5;     ///< the scripted walker's choice is recorded below the expert's by this much

  /// The parameters by name, in a fixed order (the JSON's, the hash's and the file's).
  template <class Self>
  static auto fields(Self& self) {
    using Ref = decltype(&self.slip_reach);
    return std::vector<std::pair<const char*, Ref>>{{"slip_reach", &self.slip_reach},
                                                    {"slip_tilt", &self.slip_tilt},
                                                    {"slip_width", &self.slip_width},
                                                    {"slip_weight", &self.slip_weight},
                                                    {"pocket_depth", &self.pocket_depth},
                                                    {"pocket_fraction", &self.pocket_fraction},
                                                    {"pocket_weight", &self.pocket_weight},
                                                    {"mild_lo", &self.mild_lo},
                                                    {"mild_hi", &self.mild_hi},
                                                    {"mild_bonus", &self.mild_bonus},
                                                    {"edge_drop", &self.edge_drop},
                                                    {"edge_radius", &self.edge_radius},
                                                    {"edge_scale", &self.edge_scale},
                                                    {"edge_weight", &self.edge_weight},
                                                    {"shin_margin", &self.shin_margin},
                                                    {"shin_weight", &self.shin_weight},
                                                    {"knee_margin", &self.knee_margin},
                                                    {"knee_weight", &self.knee_weight},
                                                    {"stability_cap", &self.stability_cap},
                                                    {"stability_weight", &self.stability_weight},
                                                    {"progress_cap", &self.progress_cap},
                                                    {"progress_weight", &self.progress_weight},
                                                    {"lateral_weight", &self.lateral_weight},
                                                    {"noise", &self.noise},
                                                    {"clearly_worse", &self.clearly_worse}};
  }

  /// The parameters as (name, value), for the JSON and the hash.
  std::vector<std::pair<std::string, double>> named() const {
    std::vector<std::pair<std::string, double>> out;
    for (const auto& [name, v] : fields(*this)) out.emplace_back(name, *v);
    return out;
  }

  /// Writes "name value" lines, every digit kept: the frozen expert for later runs.
  void save(std::ostream& out) const {
    out << std::setprecision(17);
    for (const auto& [name, v] : fields(*this)) out << name << ' ' << *v << '\n';
  }

  /// Reads what save wrote; every parameter must be there, and nothing else.
  static Parameters load(std::istream& in) {
    Parameters p;
    auto f = fields(p);
    std::vector<bool> seen(f.size(), false);
    std::string name;
    double v = 0.0;
    while (in >> name >> v) {
      std::size_t k = 0;
      while (k < f.size() && name != f[k].first) ++k;
      if (k == f.size()) throw std::invalid_argument("foothold_expert::Parameters::load: unknown parameter " + name);
      if (!std::isfinite(v))
        throw std::invalid_argument("foothold_expert::Parameters::load: " + name + " is not finite");
      *f[k].second = v;
      seen[k] = true;
    }
    if (!in.eof()) throw std::invalid_argument("foothold_expert::Parameters::load: unreadable line after " + name);
    for (std::size_t k = 0; k < f.size(); ++k)
      if (!seen[k])
        throw std::invalid_argument(std::string("foothold_expert::Parameters::load: missing ") + f[k].first);
    return p;
  }

  /// FNV-1a over the parameters' bytes: the frozen expert's fingerprint.
  std::uint64_t hash() const {
    std::uint64_t h = 1469598103934665603ULL;
    for (const auto& [name, v] : named()) {
      for (char c : name) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ULL;
      unsigned char bytes[sizeof(double)];
      std::memcpy(bytes, &v, sizeof v);
      for (unsigned char b : bytes) h = (h ^ b) * 1099511628211ULL;
    }
    return h;
  }
};

/// Where a foot sphere dropped onto the foothold comes to rest: the map node under it that
/// lifts its centre highest. Returns the contact normal's horizontal part over its vertical
/// part (the tangent of the contact's tilt, pointing downhill): on a slope the plane's
/// slope, on an edge that the sphere straddles zero (it rests on the top), and in a V the
/// side it touches first.
inline Eigen::Vector2d contact_normal_slope(const motif::HeightMap& map, const Eigen::Vector2d& f) {
  return motif::foot_contact_slope(map, f, motif::LittleDog::foot_radius);
}

/// How far the foot sphere, resting on the map at `f`, can sink by sliding at most `reach`
/// sideways: its centre's resting height at f minus the lowest within the disc of radius
/// `reach` (on the map's grid). A loaded foot slides while the terrain lets it sink, so
/// descent / reach is the slope it can slide down: on a plane, the plane's slope; on top of an
/// edge, where the contact's own tilt is zero, the drop beside it.
inline double sphere_descent(const motif::HeightMap& map, const Eigen::Vector2d& f, double reach) {
  if (!(reach >= map.resolution()))
    throw std::invalid_argument("foothold_expert::sphere_descent: reach must be at least the map's resolution");
  const double res = map.resolution(), r = motif::LittleDog::foot_radius;
  const int m = static_cast<int>(std::floor(reach / res + 1e-9)), k = static_cast<int>(std::ceil(r / res));
  const int n = m + k, w = 2 * n + 1;
  // The heights once on a local grid, then the sphere's resting height at each offset.
  std::vector<double> h(static_cast<std::size_t>(w * w));
  for (int i = -n; i <= n; ++i)
    for (int j = -n; j <= n; ++j)
      h[static_cast<std::size_t>((i + n) * w + j + n)] = map.height(f + res * Eigen::Vector2d(i, j));
  // The sphere's footprint with its profile, highest lift first, so that a resting height's
  // max can stop once no node left can beat it (exact: the same max, fewer nodes). It depends
  // on the resolution only, so each thread keeps the last one.
  struct Node {
    int di, dj;
    double lift;
  };
  thread_local double disc_res = 0.0;
  thread_local std::vector<Node> disc;
  if (disc_res != res) {
    disc.clear();
    for (int i = -k; i <= k; ++i)
      for (int j = -k; j <= k; ++j) {
        const double d2 = res * res * (i * i + j * j);
        if (d2 <= r * r) disc.push_back({i, j, std::sqrt(r * r - d2)});
      }
    std::stable_sort(disc.begin(), disc.end(), [](const Node& x, const Node& y) { return x.lift > y.lift; });
    disc_res = res;
  }
  const double highest = *std::max_element(h.begin(), h.end());
  // The resting height at offset (a, b), or any value >= `stop` once it is known to reach it.
  auto rest = [&](int a, int b, double stop) {
    double top = -std::numeric_limits<double>::infinity();
    for (const Node& q : disc) {
      if (q.lift + highest <= top || top >= stop) break;
      top = std::max(top, h[static_cast<std::size_t>((a + q.di + n) * w + b + q.dj + n)] + q.lift);
    }
    return top;
  };
  const double z0 = rest(0, 0, std::numeric_limits<double>::infinity());
  double low = z0;
  for (int a = -m; a <= m; ++a)
    for (int b = -m; b <= m; ++b)
      if (a * a + b * b <= m * m) low = std::min(low, rest(a, b, low));
  return z0 - low;
}

/// The slope a loaded foot at `f` can slide down within `reach` (sphere_descent / reach).
inline double slide_slope(const motif::HeightMap& map, const Eigen::Vector2d& f, double reach) {
  return sphere_descent(map, f, reach) / reach;
}

/// The rim around a foothold: per direction (16), the highest terrain relative to the
/// contact between 12 and 20 mm away.
inline std::array<double, 16> rim(const motif::HeightMap& map, const Eigen::Vector3d& f) {
  std::array<double, 16> out{};
  for (int k = 0; k < 16; ++k) {
    const double a = 2.0 * std::numbers::pi * k / 16;
    const Eigen::Vector2d u(std::cos(a), std::sin(a));
    double top = -std::numeric_limits<double>::infinity();
    for (double rho = 0.012; rho <= 0.020 + 1e-12; rho += 0.001)
      top = std::max(top, map.height(f.head<2>() + rho * u) - f.z());
    out[static_cast<std::size_t>(k)] = top;
  }
  return out;
}

/// Distance to the nearest drop-off within `edge_radius` (infinity if none).
inline double edge_distance(const motif::HeightMap& map, const Eigen::Vector3d& f, const Parameters& p) {
  const double res = 2.0 * map.resolution();  // every 2 mm
  const int n = static_cast<int>(std::ceil(p.edge_radius / res));
  double best = std::numeric_limits<double>::infinity();
  for (int i = -n; i <= n; ++i)
    for (int j = -n; j <= n; ++j) {
      const Eigen::Vector2d d(i * res, j * res);
      const double dist = d.norm();
      if (dist > p.edge_radius || dist >= best) continue;
      if (map.height(f.head<2>() + d) < f.z() - p.edge_drop) best = dist;
    }
  return best;
}

/// Lowest clearance of a segment of radius `radius` over the terrain: every millimetre along
/// it, its height minus the radius minus the highest terrain within 5 mm under it.
inline double segment_clearance(const motif::HeightMap& map, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                double radius) {
  const double len = (b - a).norm();
  const int n = std::max(2, static_cast<int>(std::ceil(len / 0.001)) + 1);
  double c = std::numeric_limits<double>::infinity();
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d p = a + (b - a) * (double(k) / (n - 1));
    double under = -std::numeric_limits<double>::infinity();
    for (int i = -5; i <= 5; i += 5)
      for (int j = -5; j <= 5; j += 5) under = std::max(under, map.height(p.head<2>() + 0.001 * Eigen::Vector2d(i, j)));
    c = std::min(c, p.z() - radius - under);
  }
  return c;
}

struct Judgement {
  double utility = 0.0;
};

/// The slip risk of a foot whose slide slope is `slope`.
inline double slip_risk(double slope, const Parameters& p) {
  if (!(p.slip_width > 0.0)) throw std::invalid_argument("foothold_expert::slip_risk: slip_width must be positive");
  return 1.0 / (1.0 + std::exp(-(slope - p.slip_tilt) / p.slip_width));
}

/// The terrain terms (slip down the slide slope, pockets and mild concavity, drop-off edges)
/// at foothold f.
inline double terrain_terms(const motif::HeightMap& map, const Eigen::Vector3d& f, const Parameters& p) {
  double u = -p.slip_weight * slip_risk(slide_slope(map, f.head<2>(), p.slip_reach), p);
  const auto r = rim(map, f);
  int high = 0;
  double mean = 0.0;
  for (double h : r) {
    high += h > p.pocket_depth;
    mean += h / 16.0;
  }
  const double frac = high / 16.0;
  if (frac > p.pocket_fraction) u -= p.pocket_weight * (frac - p.pocket_fraction) / (1.0 - p.pocket_fraction);
  if (mean >= p.mild_lo && mean <= p.mild_hi && frac <= p.pocket_fraction) u += p.mild_bonus;
  const double e = edge_distance(map, f, p);
  if (std::isfinite(e)) u -= p.edge_weight * std::exp(-e / p.edge_scale);
  return u;
}

/// The expert's utility of placing `swing` at candidate `f`, with the robot at `pose`.
inline Judgement judge(const motif::LittleDog& dog, const motif::HeightMap& map, const motif::FootSet& current,
                       motif::Leg swing, const Eigen::Vector3d& f, const motif::BodyPose& pose, double heading,
                       const Parameters& p) {
  Judgement j;
  double u = terrain_terms(map, f, p);
  // Shin and knee of the swinging leg at the pose.
  const auto i = static_cast<Index>(swing);
  motif::ChainData<3> d;
  motif::forward_kinematics(dog.chain(swing), Eigen::Vector3d(pose.joints.segment<3>(3 * i)), d);
  const Eigen::Matrix3d rot = pose.rotation();
  const Eigen::Vector3d knee = pose.position + rot * d.origin[2];
  const Eigen::Vector3d foot =
      pose.position + rot * (d.rotation[2] * dog.foot[static_cast<std::size_t>(i)] + d.origin[2]);
  // The shin up to the foot sphere's top (the sphere itself stands on the foothold).
  const Eigen::Vector3d shin_end = foot + (knee - foot).normalized() * motif::LittleDog::foot_radius;
  const double shin = segment_clearance(map, knee, shin_end, motif::LittleDog::shin_radius);
  if (shin < p.shin_margin) u -= p.shin_weight * std::pow((p.shin_margin - shin) / p.shin_margin, 2);
  const double kc = knee.z() - map.height(knee.head<2>());
  if (kc < p.knee_margin) u -= p.knee_weight * std::pow((p.knee_margin - kc) / p.knee_margin, 2);
  // Stability and progress.
  motif::FootSet feet = current;
  feet[static_cast<std::size_t>(i)] = f;
  const auto t = motif::detail::support_without(feet, motif::next_in_gait(swing));
  u += p.stability_weight * std::min(motif::detail::inradius(t[0], t[1], t[2]), p.stability_cap);
  const Eigen::Vector2d fwd(std::cos(heading), std::sin(heading)), left(-fwd.y(), fwd.x());
  const Eigen::Vector2d step = (f - current[static_cast<std::size_t>(i)]).head<2>();
  u += p.progress_weight * std::min(step.dot(fwd), p.progress_cap);
  u -= p.lateral_weight * std::pow(step.dot(left), 2);
  j.utility = u;
  return j;
}

/// The expert's terrain terms alone (slip, pockets, drop-off edges) at xy: its reward map.
inline double terrain_utility(const motif::HeightMap& map, const Eigen::Vector2d& xy, const Parameters& p) {
  if (!map.contains(xy)) return -std::numeric_limits<double>::infinity();
  return terrain_terms(map, Eigen::Vector3d(xy.x(), xy.y(), map.height(xy)), p);
}

/// The expert as the planner's foothold scorer (motif::FootholdScorer), without its noise:
/// the whole utility for a step's candidates, the terrain terms for the reward map.
class Scorer {
 public:
  explicit Scorer(Parameters p = {}) : p_(p), dog_(motif::robots::littledog()) {}
  double terrain_reward(const motif::HeightMap& map, motif::Leg, const Eigen::Vector2d& xy, double) const {
    return terrain_utility(map, xy, p_);
  }
  double reward(const motif::FootholdContext& c) const {
    return judge(dog_, c.map, c.feet, c.swing, c.foothold, c.pose, c.heading, p_).utility;
  }
  const motif::TemplateLibrary& library() const noexcept { return lib_; }
  const motif::FootholdScales& scales() const noexcept { return scales_; }
  const Parameters& parameters() const noexcept { return p_; }

 private:
  Parameters p_;
  motif::LittleDog dog_;
  motif::TemplateLibrary lib_;
  motif::FootholdScales scales_;
};

/// A standard Gumbel variate (the noise of a soft-max choice).
inline double gumbel(motif::Xoshiro256& rng) {
  return -std::log(-std::log(std::max(rng.uniform(), 1e-300)));
}

}  // namespace foothold_expert
