// ctest: the foot slip probe (foot_slip_probe.hpp) against Coulomb's law on planes, where the
// answer is known: a sphere of weight W on a plane of slope tan(a), pushed horizontally
// downhill with P = p W, slides once tan(a) > (mu - p) / (1 + p mu) (0.40 for the probe's mu
// 0.8 and p 0.3), and without a push once tan(a) > mu; pushed uphill it holds. On a box, a
// foot placed beyond the edge slips off, whichever way it is pushed, and one on the top holds.
#include <cstdio>
#include <motif/geometry/terrain.hpp>

#include "foot_slip_probe.hpp"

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
  return failures ? 1 : 0;
}
