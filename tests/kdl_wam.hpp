// The WAM built as an Orocos KDL chain from the same numbers: the independent reference
// for motif's kinematics and dynamics (tests and benchmarks only).
#pragma once

#include <kdl/chain.hpp>
#include <motif/robots/barrett_wam.hpp>

namespace motif::test {

inline KDL::Chain kdl_chain(const robots::BarrettWam& w) {
  KDL::Chain chain;
  for (std::size_t i = 0; i < 7; ++i) {
    const auto& j = w.chain.joints[i];
    const auto& L = w.chain.links[i];
    // motif's DH "after" part is Tz(d) Tx(a) Rx(alpha): read a, alpha, d back from it.
    const double a = j.after.translation.x(), d = j.after.translation.z();
    const double alpha = std::atan2(j.after.rotation(2, 1), j.after.rotation(2, 2));
    const KDL::RotationalInertia inertia(L.inertia(0, 0), L.inertia(1, 1), L.inertia(2, 2), L.inertia(0, 1),
                                         L.inertia(0, 2), L.inertia(1, 2));
    chain.addSegment(
        KDL::Segment(KDL::Joint(KDL::Joint::RotZ), KDL::Frame::DH(a, alpha, d, 0.0),
                     KDL::RigidBodyInertia(L.mass, KDL::Vector(L.com.x(), L.com.y(), L.com.z()), inertia)));
  }
  return chain;
}

}  // namespace motif::test
