// One STOMP iteration (and an IRL fit) allocates nothing: Eigen's runtime guard (EIGEN_RUNTIME_NO_MALLOC)
// catches Eigen allocations, and a counting global operator new catches all the others.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <motif/core/random.hpp>
#include <motif/irl/path_integral_irl.hpp>
#include <motif/optim/owlqn.hpp>
#include <motif/policy/pi2.hpp>
#include <new>

#include "test_helpers.hpp"

namespace {
std::atomic<long> allocations{0};
}

#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
  ++allocations;
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}

template <int Dof, class Exec>
void expect_no_allocation_in_step(Exec& exec, int reuse, bool original = false) {
  auto p = motif::test::line_problem<Dof>(7, 100);
  const auto q = motif::test::bent_target(p);
  motif::StompParameters sp;
  sp.rollouts = 20;
  sp.reused_rollouts = reuse;
  sp.evaluate_projected = sp.include_mean = original;  // as the authors' code
  motif::Stomp<Dof, motif::test::QuadraticCost<Dof>> stomp(p, q, sp);
  stomp.reset(p.straight_line(), 1);
  ASSERT_TRUE(stomp.step(exec));  // the first step may size per-worker scratch
  const long before = allocations.load();
  Eigen::internal::set_is_malloc_allowed(false);
  bool ok = true;
  for (int i = 0; i < 5; ++i) ok = ok && stomp.step(exec);
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_TRUE(ok);
  EXPECT_EQ(allocations.load() - before, 0);
}

TEST(NoAllocation, StompStepFixedDof) {
  motif::SequentialExecutor seq;
  expect_no_allocation_in_step<7>(seq, 0);
  expect_no_allocation_in_step<7>(seq, 5);
  expect_no_allocation_in_step<7>(seq, 5, true);
}

TEST(NoAllocation, StompStepDynamicDof) {
  motif::SequentialExecutor seq;
  expect_no_allocation_in_step<Eigen::Dynamic>(seq, 5);
  expect_no_allocation_in_step<Eigen::Dynamic>(seq, 5, true);
}

TEST(NoAllocation, StompStepThreadPool) {
  motif::ThreadPool pool(2);
  expect_no_allocation_in_step<7>(pool, 5);
  expect_no_allocation_in_step<7>(pool, 5, true);
}

// An episode that allocates nothing itself: q_t = sum_d (g_t' theta_d - 1)^2.
struct LoopTask {
  Eigen::MatrixXd basis;
  void run(const Eigen::MatrixXd& theta, motif::Xoshiro256& rng, Eigen::Ref<Eigen::VectorXd> c) const {
    for (Eigen::Index t = 0; t < basis.rows(); ++t) {
      c(t) = 0.0;
      for (Eigen::Index d = 0; d < theta.rows(); ++d) {
        const double y = basis.row(t).dot(theta.row(d)) - 1.0;
        c(t) += y * y;
      }
    }
    c(basis.rows()) = 0.01 * rng.uniform();
  }
};

TEST(NoAllocation, Pi2Step) {
  for (const auto noise : {motif::Pi2Noise::Shaped, motif::Pi2Noise::Diagonal}) {
    const LoopTask task{Eigen::MatrixXd::Constant(30, 6, 0.2)};
    motif::Pi2Parameters p;
    p.rollouts = 8;
    p.reused_rollouts = 3;
    p.noise = noise;
    motif::Pi2<LoopTask> pi2(task.basis, Eigen::MatrixXd::Identity(6, 6), task, p);
    pi2.reset(Eigen::MatrixXd::Zero(3, 6), 1);
    ASSERT_TRUE(pi2.step());
    const long before = allocations.load();
    Eigen::internal::set_is_malloc_allowed(false);
    bool ok = true;
    for (int i = 0; i < 5; ++i) ok = ok && pi2.step();
    Eigen::internal::set_is_malloc_allowed(true);
    EXPECT_TRUE(ok);
    EXPECT_EQ(allocations.load() - before, 0);
  }
}

// OWL-QN sizes its workspace before its first call of f: from then on (the whole
// iteration loop and the result) Eigen may not allocate, checked by its runtime guard.
TEST(NoAllocation, OwlqnIterations) {
  const Eigen::VectorXd a = Eigen::VectorXd::LinSpaced(40, 1.0, 20.0), b = Eigen::VectorXd::LinSpaced(40, -2.0, 2.0);
  int calls = 0;
  auto f = [&](const Eigen::VectorXd& x, Eigen::VectorXd& g) {
    if (calls++ == 0) Eigen::internal::set_is_malloc_allowed(false);
    g = a.cwiseProduct(x - b);  // g arrives sized
    return 0.5 * (x - b).cwiseAbs2().dot(a);
  };
  motif::OwlqnParameters p;
  p.max_iterations = 30;
  p.tolerance = 0.0;
  p.gradient_tolerance = 0.0;
  const long before = allocations.load();
  const motif::OwlqnResult r = motif::minimize_l1(f, Eigen::VectorXd::Zero(40), 0.1, p);
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_GT(calls, 20);
  EXPECT_GT(r.iterations, 10);
  EXPECT_EQ(allocations.load() - before, 0);
}

// The IRL fit's objective allocates its buffers when it is built and at its first gradient;
// from then on the whole fit (OWL-QN's workspace sized first) allocates nothing.
TEST(NoAllocation, IrlLossInsideOwlqn) {
  motif::Xoshiro256 rng(5);
  std::vector<motif::IrlExample> examples(7);
  for (auto& e : examples) {
    e.demonstration = Eigen::VectorXd::Zero(12);
    e.samples.resize(37, 12);
    for (Eigen::Index r = 0; r < 37; ++r)
      for (Eigen::Index c = 0; c < 12; ++c) e.samples(r, c) = motif::standard_normal(rng);
  }
  motif::SequentialExecutor sequential;
  auto all = [](std::size_t) { return true; };
  motif::IrlLoss loss(examples, true, all, sequential);
  Eigen::VectorXd g(12);
  loss.value(Eigen::VectorXd::Zero(12));
  loss.gradient(g);
  struct Guarded {  // forbids Eigen's allocations from the solver's first call on
    decltype(loss)& inner;
    int values = 0;
    double value(const Eigen::VectorXd& w) {
      if (values++ == 0) Eigen::internal::set_is_malloc_allowed(false);
      return inner.value(w);
    }
    void gradient(Eigen::VectorXd& grad) { inner.gradient(grad); }
  } guarded{loss};
  motif::OwlqnParameters p;
  p.max_iterations = 40;
  const long before = allocations.load();
  const motif::OwlqnResult r = motif::minimize_l1(guarded, Eigen::VectorXd::Zero(12), 0.05, p);
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_GT(r.iterations, 5);
  EXPECT_GT((r.x.array() != 0.0).count(), 0);
  EXPECT_EQ(allocations.load() - before, 0);
}

TEST(NoAllocation, CounterWorks) {
  const long before = allocations.load();
  static std::vector<int>* volatile sink = nullptr;
  sink = new std::vector<int>(100);
  delete sink;
  EXPECT_GE(allocations.load() - before, 1);
}
