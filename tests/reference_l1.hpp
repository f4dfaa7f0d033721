// The reference solvers OWL-QN is compared with, wrapped once for the tests and the
// benchmarks: libLBFGS's own OWL-QN on any smooth objective, and liblinear's L1-regularised
// logistic regression (L1R_LR, coordinate descent). Each is compiled in only when found.
#pragma once

#include <Eigen/Core>
#include <vector>

#ifdef MOTIF_HAVE_LIBLBFGS
#include <lbfgs.h>
#endif
#ifdef MOTIF_HAVE_LIBLINEAR
#include <linear.h>
#endif

namespace motif::reference {

#ifdef MOTIF_HAVE_LIBLBFGS
/// Minimises f(x) + c sum_{i >= start} |x_i| from zero with libLBFGS (backtracking line search,
/// as its OWL-QN requires). f: double(const Eigen::VectorXd&, Eigen::VectorXd& gradient).
/// `evaluations` (if given) receives the number of calls of f.
template <class Objective>
Eigen::VectorXd liblbfgs_owlqn(const Objective& f, int n, double c, int start = 0, double tolerance = 1e-14,
                               int* evaluations = nullptr) {
  struct Context {
    const Objective* f;
    int calls = 0;
  } context{&f};
  auto evaluate = [](void* instance, const lbfgsfloatval_t* x, lbfgsfloatval_t* g, int size, lbfgsfloatval_t) {
    auto* ctx = static_cast<Context*>(instance);
    ++ctx->calls;
    Eigen::VectorXd grad(size);
    const double v = (*ctx->f)(Eigen::Map<const Eigen::VectorXd>(x, size), grad);
    Eigen::Map<Eigen::VectorXd>(g, size) = grad;
    return static_cast<lbfgsfloatval_t>(v);
  };
  lbfgs_parameter_t param;
  lbfgs_parameter_init(&param);
  param.orthantwise_c = c;
  param.orthantwise_start = start;
  param.linesearch = LBFGS_LINESEARCH_BACKTRACKING;
  param.epsilon = 1e-10;
  param.delta = tolerance;
  param.past = 3;
  param.max_iterations = 5000;
  lbfgsfloatval_t* x = lbfgs_malloc(n);
  for (int i = 0; i < n; ++i) x[i] = 0.0;
  lbfgsfloatval_t fx = 0.0;
  lbfgs(n, x, &fx, +evaluate, nullptr, &context, &param);
  const Eigen::VectorXd out = Eigen::Map<Eigen::VectorXd>(x, n);
  lbfgs_free(x);
  if (evaluations) *evaluations = context.calls;
  return out;
}
#endif

#ifdef MOTIF_HAVE_LIBLINEAR
/// liblinear's L1R_LR without bias: minimises |w|_1 + C sum_i log(1 + exp(-y_i w'x_i)) for
/// the rows x_i of `features` and labels y_i in {-1, +1}. Returns the weights of label +1.
class LiblinearL1Logistic {
 public:
  LiblinearL1Logistic(const Eigen::MatrixXd& features, const Eigen::VectorXd& labels)
      : n_(static_cast<int>(features.cols())) {
    const int samples = static_cast<int>(features.rows());
    nodes_.resize(static_cast<std::size_t>(samples) * static_cast<std::size_t>(n_ + 1));
    rows_.resize(static_cast<std::size_t>(samples));
    labels_.assign(labels.data(), labels.data() + samples);
    for (int i = 0; i < samples; ++i) {
      feature_node* row = &nodes_[static_cast<std::size_t>(i) * static_cast<std::size_t>(n_ + 1)];
      rows_[static_cast<std::size_t>(i)] = row;
      for (int j = 0; j < n_; ++j) row[j] = {j + 1, features(i, j)};
      row[n_] = {-1, 0.0};
    }
    set_print_string_function([](const char*) {});
  }

  Eigen::VectorXd solve(double c, double eps) const {
    problem prob{};
    prob.l = static_cast<int>(rows_.size());
    prob.n = n_;
    prob.y = const_cast<double*>(labels_.data());
    prob.x = const_cast<feature_node**>(rows_.data());
    prob.bias = -1;
    parameter param{};
    param.solver_type = L1R_LR;
    param.C = c;
    param.eps = eps;
    model* m = train(&prob, &param);
    const double sign = m->label[0] == 1 ? 1.0 : -1.0;  // liblinear's weights are its first label's
    Eigen::VectorXd w(n_);
    for (int j = 0; j < n_; ++j) w(j) = sign * m->w[j];
    free_and_destroy_model(&m);
    return w;
  }

 private:
  int n_;
  std::vector<feature_node> nodes_;
  std::vector<feature_node*> rows_;
  std::vector<double> labels_;
};
#endif

}  // namespace motif::reference
