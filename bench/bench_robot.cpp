// WAM kinematics and dynamics, fixed and dynamic Dof, with Orocos KDL measured in the same
// run as the baseline.
#include <benchmark/benchmark.h>

#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <motif/core/random.hpp>
#include <motif/robots/barrett_wam.hpp>

#include "../tests/kdl_wam.hpp"

namespace {

using Vec7 = Eigen::Matrix<double, 7, 1>;

// A pool of random configurations so that branch predictors see varied inputs.
struct Inputs {
  std::vector<Vec7> q, qd, qdd;
  Inputs() {
    motif::Xoshiro256 g(1);
    const auto w = motif::robots::barrett_wam();
    for (int n = 0; n < 64; ++n) {
      Vec7 a, b, c;
      for (int i = 0; i < 7; ++i) {
        a(i) = w.chain.lower(i) + g.uniform() * (w.chain.upper(i) - w.chain.lower(i));
        b(i) = 2 * g.uniform() - 1;
        c(i) = 2 * g.uniform() - 1;
      }
      q.push_back(a);
      qd.push_back(b);
      qdd.push_back(c);
    }
  }
};
const Inputs inputs;

motif::SerialChain<Eigen::Dynamic> dynamic_wam() {
  return motif::dynamic_chain(motif::robots::barrett_wam().chain);
}

void WAM_ForwardKinematicsWithSpheres(benchmark::State& state) {
  const auto w = motif::robots::barrett_wam();
  motif::ChainData<7> data;
  Eigen::Matrix3Xd centers;
  std::size_t n = 0;
  for (auto _ : state) {
    motif::forward_kinematics(w.chain, inputs.q[n++ & 63], data);
    motif::sphere_centers(w.chain, data, w.spheres, centers);
    benchmark::DoNotOptimize(centers.data());
  }
}

void WAM_ForwardKinematicsWithSpheres_Dynamic(benchmark::State& state) {
  const auto w = motif::robots::barrett_wam();
  const auto chain = dynamic_wam();
  motif::ChainData<Eigen::Dynamic> data(7);
  Eigen::Matrix3Xd centers;
  std::vector<Eigen::VectorXd> qs(inputs.q.begin(), inputs.q.end());
  std::size_t n = 0;
  for (auto _ : state) {
    motif::forward_kinematics(chain, qs[n++ & 63], data);
    motif::sphere_centers(chain, data, w.spheres, centers);
    benchmark::DoNotOptimize(centers.data());
  }
}

void WAM_ForwardKinematics_KDL(benchmark::State& state) {
  const KDL::Chain chain = motif::test::kdl_chain(motif::robots::barrett_wam());
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::JntArray q(7);
  KDL::Frame f;
  std::size_t n = 0;
  for (auto _ : state) {  // all 7 frames, as motif computes them
    q.data = inputs.q[n++ & 63];
    for (int seg = 1; seg <= 7; ++seg) benchmark::DoNotOptimize(fk.JntToCart(q, f, seg));
  }
}

void WAM_Jacobian(benchmark::State& state) {
  const auto w = motif::robots::barrett_wam();
  motif::ChainData<7> data;
  Eigen::Matrix<double, 6, 7> jac;
  std::size_t n = 0;
  for (auto _ : state) {
    motif::forward_kinematics(w.chain, inputs.q[n++ & 63], data);
    motif::jacobian(w.chain, data, 7, Eigen::Vector3d::Zero(), jac);
    benchmark::DoNotOptimize(jac.data());
  }
}

void WAM_Jacobian_Dynamic(benchmark::State& state) {
  const auto chain = dynamic_wam();
  motif::ChainData<Eigen::Dynamic> data(7);
  Eigen::Matrix<double, 6, Eigen::Dynamic> jac(6, 7);
  std::vector<Eigen::VectorXd> qs(inputs.q.begin(), inputs.q.end());
  std::size_t n = 0;
  for (auto _ : state) {
    motif::forward_kinematics(chain, qs[n++ & 63], data);
    motif::jacobian(chain, data, 7, Eigen::Vector3d::Zero(), jac);
    benchmark::DoNotOptimize(jac.data());
  }
}

void WAM_Jacobian_KDL(benchmark::State& state) {
  const KDL::Chain chain = motif::test::kdl_chain(motif::robots::barrett_wam());
  KDL::ChainJntToJacSolver solver(chain);
  KDL::JntArray q(7);
  KDL::Jacobian jac(7);
  std::size_t n = 0;
  for (auto _ : state) {
    q.data = inputs.q[n++ & 63];
    benchmark::DoNotOptimize(solver.JntToJac(q, jac));
  }
}

void WAM_InverseDynamics(benchmark::State& state) {
  const auto w = motif::robots::barrett_wam();
  motif::ChainData<7> data;
  Vec7 tau;
  const Eigen::Vector3d g(0, 0, -9.81);
  std::size_t n = 0;
  for (auto _ : state) {
    const std::size_t k = n++ & 63;
    motif::inverse_dynamics(w.chain, inputs.q[k], inputs.qd[k], inputs.qdd[k], g, data, tau);
    benchmark::DoNotOptimize(tau.data());
  }
}

void WAM_InverseDynamics_Dynamic(benchmark::State& state) {
  const auto chain = dynamic_wam();
  motif::ChainData<Eigen::Dynamic> data(7);
  Eigen::VectorXd tau(7);
  const Eigen::Vector3d g(0, 0, -9.81);
  std::vector<Eigen::VectorXd> q(inputs.q.begin(), inputs.q.end()), qd(inputs.qd.begin(), inputs.qd.end()),
      qdd(inputs.qdd.begin(), inputs.qdd.end());
  std::size_t n = 0;
  for (auto _ : state) {
    const std::size_t k = n++ & 63;
    motif::inverse_dynamics(chain, q[k], qd[k], qdd[k], g, data, tau);
    benchmark::DoNotOptimize(tau.data());
  }
}

void WAM_InverseDynamics_KDL(benchmark::State& state) {
  const KDL::Chain chain = motif::test::kdl_chain(motif::robots::barrett_wam());
  KDL::ChainIdSolver_RNE solver(chain, KDL::Vector(0, 0, -9.81));
  KDL::JntArray q(7), qd(7), qdd(7), tau(7);
  KDL::Wrenches ext(7, KDL::Wrench::Zero());
  std::size_t n = 0;
  for (auto _ : state) {
    const std::size_t k = n++ & 63;
    q.data = inputs.q[k];
    qd.data = inputs.qd[k];
    qdd.data = inputs.qdd[k];
    benchmark::DoNotOptimize(solver.CartToJnt(q, qd, qdd, ext, tau));
  }
}

void WAM_MassMatrix(benchmark::State& state) {
  const auto w = motif::robots::barrett_wam();
  motif::ChainData<7> data;
  Eigen::Matrix<double, 7, 7> m;
  std::size_t n = 0;
  for (auto _ : state) {
    motif::mass_matrix(w.chain, inputs.q[n++ & 63], data, m);
    benchmark::DoNotOptimize(m.data());
  }
}

void WAM_MassMatrix_Dynamic(benchmark::State& state) {
  const auto chain = dynamic_wam();
  motif::ChainData<Eigen::Dynamic> data(7);
  Eigen::MatrixXd m(7, 7);
  std::vector<Eigen::VectorXd> q(inputs.q.begin(), inputs.q.end());
  std::size_t n = 0;
  for (auto _ : state) {
    motif::mass_matrix(chain, q[n++ & 63], data, m);
    benchmark::DoNotOptimize(m.data());
  }
}

void WAM_MassMatrix_KDL(benchmark::State& state) {
  const KDL::Chain chain = motif::test::kdl_chain(motif::robots::barrett_wam());
  KDL::ChainDynParam dyn(chain, KDL::Vector(0, 0, -9.81));
  KDL::JntArray q(7);
  KDL::JntSpaceInertiaMatrix m(7);
  std::size_t n = 0;
  for (auto _ : state) {
    q.data = inputs.q[n++ & 63];
    benchmark::DoNotOptimize(dyn.JntToMass(q, m));
  }
}

}  // namespace

BENCHMARK(WAM_ForwardKinematicsWithSpheres);
BENCHMARK(WAM_ForwardKinematicsWithSpheres_Dynamic);
BENCHMARK(WAM_ForwardKinematics_KDL);
BENCHMARK(WAM_Jacobian);
BENCHMARK(WAM_Jacobian_Dynamic);
BENCHMARK(WAM_Jacobian_KDL);
BENCHMARK(WAM_InverseDynamics);
BENCHMARK(WAM_InverseDynamics_Dynamic);
BENCHMARK(WAM_InverseDynamics_KDL);
BENCHMARK(WAM_MassMatrix);
BENCHMARK(WAM_MassMatrix_Dynamic);
BENCHMARK(WAM_MassMatrix_KDL);
