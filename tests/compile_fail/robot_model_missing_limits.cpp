// Must not compile: a robot model without joint limits. The ctest `compile_fail_robot_model`
// checks that the compiler's message names the missing member.
#include <motif/costs/obstacle.hpp>

struct NoLimits {
  using Scalar = double;
  struct Data {};
  static constexpr int compile_time_dof = 2;
  motif::Index dof() const { return 2; }
  motif::Index link_count() const { return 1; }
  Data make_data() const { return {}; }
};
struct Field {
  double distance(const Eigen::Vector3d&, Eigen::Vector3d*) const { return 1.0; }
};

int main() {
  const Field field;
  const motif::ObstacleCost<NoLimits, Field> cost(NoLimits{}, {}, field, 0.1);
}
