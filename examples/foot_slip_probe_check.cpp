// ctest: the foot slip probe (foot_slip_probe.hpp) against Coulomb's law on planes, where the
// answer is known: a sphere of weight W on a plane of slope tan(a), pushed horizontally
// downhill with P = p W, slides once tan(a) > (mu - p) / (1 + p mu) (0.40 for the probe's mu
// 0.8 and p 0.3), and without a push once tan(a) > mu; pushed uphill it holds. On a box, a
// foot placed beyond the edge slips off, whichever way it is pushed, and one on the top holds.
// Then the expert's slip rule (foothold_expert.hpp) on the same scenes: its slide slope is
// the plane's slope exactly and zero on a box's top, and its risk crosses one half where
// the probe starts to slip, on planes and at the box's edge; its frozen parameters survive a file round trip.
#include <cstdio>
#include <motif/geometry/terrain.hpp>
#include <sstream>
#include <stdexcept>

#include "foot_slip_probe.hpp"
#include "foothold_expert.hpp"

namespace {

int failures = 0;

void expect(bool ok, const char* what, double slip) {
  std::printf("%s %s: slip %.2f mm\n", ok ? "ok  " : "FAIL", what, 1000.0 * slip);
  failures += !ok;
}

motif::HeightMap plane(double slope) {  // downhill along +x
  Eigen::MatrixXd h(121, 121);
  for (int i = 0; i < h.rows(); ++i) h.row(i).setConstant(-slope * 0.001 * i);
  return motif::HeightMap(Eigen::Vector2d(-0.06, -0.06), 0.001, h);
}

}  // namespace

int main() {
  // m: the experiment calls > 3 mm a slip; a holding foot creeps up to about 1.5 mm in MuJoCo's
  // soft contact near the friction limit.
  constexpr double hold = 0.002, slipped = 0.003;
  foot_slip_probe::Probe pushed;
  foot_slip_probe::Settings still_settings;
  still_settings.side_fraction = 0.0;
  foot_slip_probe::Probe still(still_settings);
  const Eigen::Vector2d o = Eigen::Vector2d::Zero();
  expect(pushed.slip(plane(0.0), o, 0.0) < hold, "flat, pushed", pushed.slip(plane(0.0), o, 0.0));
  expect(pushed.slip(plane(0.3), o, 0.0) < hold, "tan 0.3 pushed downhill", pushed.slip(plane(0.3), o, 0.0));
  expect(pushed.slip(plane(0.5), o, 0.0) > slipped, "tan 0.5 pushed downhill", pushed.slip(plane(0.5), o, 0.0));
  expect(pushed.slip(plane(0.5), o, M_PI) < hold, "tan 0.5 pushed uphill", pushed.slip(plane(0.5), o, M_PI));
  expect(still.slip(plane(0.7), o, 0.0) < hold, "tan 0.7 unpushed", still.slip(plane(0.7), o, 0.0));
  expect(still.slip(plane(0.95), o, 0.0) > slipped, "tan 0.95 unpushed", still.slip(plane(0.95), o, 0.0));
  // A 3 cm box whose edge runs along y at x = 0.
  motif::TerrainScene scene;
  scene.floor = 0.0;
  scene.boxes.push_back(
      {Eigen::Vector3d(-0.03, 0.0, 0.015), Eigen::Vector3d(0.03, 0.06, 0.015), Eigen::Matrix3d::Identity()});
  const motif::HeightMap box =
      motif::rasterise(scene, Eigen::AlignedBox2d(Eigen::Vector2d(-0.06, -0.06), Eigen::Vector2d(0.06, 0.06)), 0.001);
  const Eigen::Vector2d top(-0.02, 0.0), beyond(0.004, 0.0);
  expect(pushed.slip(box, top, 0.0) < hold, "box top, pushed towards the edge", pushed.slip(box, top, 0.0));
  expect(pushed.slip(box, beyond, 0.0) > slipped, "4 mm beyond the edge, pushed off", pushed.slip(box, beyond, 0.0));
  // 8 mm beyond the edge the contact's tan is 1.2 > mu: the foot slides off while it takes the
  // load, before the push (back towards the box) would hold it; that counts, as the slip is
  // measured from where the foot was placed.
  const Eigen::Vector2d far(0.008, 0.0);
  expect(pushed.slip(box, far, M_PI) > slipped, "8 mm beyond the edge, pushed back", pushed.slip(box, far, M_PI));

  // The expert's slide slope and slip risk on the same scenes (the defaults, as the
  // calibration's start; the calibrated constants lie near them, docs/locomotion.md).
  const foothold_expert::Parameters p;
  for (double s : {0.0, 0.3, 0.5, 0.95}) {
    const double got = foothold_expert::slide_slope(plane(s), o, p.slip_reach);
    std::printf("%s plane tan %.2f: slide slope %.12f\n", std::abs(got - s) < 1e-12 ? "ok  " : "FAIL", s, got);
    failures += !(std::abs(got - s) < 1e-12);
  }
  auto check = [&](bool ok, const char* what, double v) {
    std::printf("%s %s: %.4f\n", ok ? "ok  " : "FAIL", what, v);
    failures += !ok;
  };
  const double r03 = foothold_expert::slip_risk(foothold_expert::slide_slope(plane(0.3), o, p.slip_reach), p),
               r05 = foothold_expert::slip_risk(foothold_expert::slide_slope(plane(0.5), o, p.slip_reach), p);
  check(r03 < 0.5, "risk on tan 0.3 (the probe holds)", r03);
  check(r05 > 0.5, "risk on tan 0.5 (the probe slips)", r05);
  check(foothold_expert::slide_slope(box, top, p.slip_reach) == 0.0, "slide slope on the box's top",
        foothold_expert::slide_slope(box, top, p.slip_reach));
  // At the box's edge the rule and the probe agree: 2 mm inside it both hold (the sphere's
  // centre sinks 0.45 mm by rolling 3 mm over the edge), 4 mm beyond it both slip.
  const Eigen::Vector2d inside(-0.002, 0.0);
  const double r_in = foothold_expert::slip_risk(foothold_expert::slide_slope(box, inside, p.slip_reach), p),
               r_out = foothold_expert::slip_risk(foothold_expert::slide_slope(box, beyond, p.slip_reach), p);
  check(r_in < 0.5 && pushed.slip(box, inside, 0.0) < hold, "risk 2 mm inside the box's edge (the probe holds)", r_in);
  check(r_out > 0.5, "risk 4 mm beyond the box's edge (the probe slips)", r_out);

  // The frozen expert's file: every digit back, unknown or missing names rejected.
  foothold_expert::Parameters q;
  q.slip_reach = 0.004, q.slip_tilt = 0.40897236421920019, q.slip_width = 0.0859125399771367;
  std::stringstream file;
  q.save(file);
  const foothold_expert::Parameters back = foothold_expert::Parameters::load(file);
  check(back.hash() == q.hash() && back.hash() != p.hash(), "parameters through a file (hash equal)", back.slip_tilt);
  auto rejects = [&](const std::string& text, const char* what) {
    std::stringstream in(text);
    bool threw = false;
    try {
      (void)foothold_expert::Parameters::load(in);
    } catch (const std::invalid_argument&) {
      threw = true;
    }
    check(threw, what, 0.0);
  };
  std::stringstream full;
  p.save(full);
  rejects(full.str() + "slip_sideways 1\n", "load rejects an unknown name");
  rejects(full.str().substr(full.str().find('\n') + 1), "load rejects a missing name");
  rejects("slip_reach nan\n", "load rejects a non-finite value");
  auto throws = [&](auto&& f, const char* what) {
    bool threw = false;
    try {
      (void)f();
    } catch (const std::invalid_argument&) {
      threw = true;
    }
    check(threw, what, 0.0);
  };
  throws([&] { return foothold_expert::slide_slope(plane(0.3), o, 0.0); }, "slide_slope rejects a zero reach");
  foothold_expert::Parameters flat_width;
  flat_width.slip_width = 0.0;
  throws([&] { return foothold_expert::slip_risk(0.3, flat_width); }, "slip_risk rejects a zero width");
  return failures ? 1 : 0;
}
