// Forward kinematics of W configurations at once, one per SIMD lane, for the points that a
// trajectory's cost reads (body-sphere centres at every column). Costs like the obstacle
// term place a dozen spheres at a hundred columns per evaluation; one column's chain is a
// sequence of dependent 3 x 3 products, so running W columns side by side fills the vector
// units that a single chain leaves idle (docs/performance.md, "The shelf plan, third round").
//
// The lane kernel mirrors forward_kinematics (robot/chain.hpp) operation for operation, so
// each lane's result has the bits of the scalar kernel's; it covers chains whose joints are
// all revolute about their own z axis with no rotation before the joint (the DH and
// modified-DH form of most arms, the WAM among them). Other chains, and any group of
// columns with a joint value beyond the inline sine's range, take the scalar kernel.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <type_traits>

#include "motif/core/config.hpp"
#include "motif/core/lanes.hpp"
#include "motif/core/types.hpp"
#include "motif/robot/chain.hpp"

namespace motif::detail {

/// True when every joint of the chain is revolute about z with an identity `before`
/// rotation: the chains the lane kernel covers.
template <int Dof, class Scalar>
bool lane_kinematics_applies(const SerialChain<Dof, Scalar>& chain) {
  if constexpr (Dof == Eigen::Dynamic || !std::is_same_v<Scalar, double>) {
    return false;
  } else {
    for (const BasicJoint<double>& j : chain.joints)
      if (j.type != JointType::Revolute || !is_unit_z(j.axis) || !is_identity(j.before.rotation)) return false;
    return true;
  }
}

// Sphere centres at one column from scalar forward kinematics: the reference the lanes
// mirror, and their fallback.
template <int Dof, class Points>
void point_column_scalar(const SerialChain<Dof>& chain, const Points& points, const double* q, ChainData<Dof>& data,
                         double* out) {
  forward_kinematics(chain, Eigen::Map<const JointVector<Dof>>(q, chain.dof()), data);
  for (std::size_t s = 0; s < points.size(); ++s) {
    const Eigen::Vector3d c = link_point(chain, data, points[s].link, points[s].center);
    out[3 * s] = c.x();
    out[3 * s + 1] = c.y();
    out[3 * s + 2] = c.z();
  }
}

#if MOTIF_HAS_LANES

template <int W>
MOTIF_ALWAYS_INLINE void sin_cos_lanes(const Lanes<W>& q, Lanes<W>& s, Lanes<W>& c) noexcept {
  Lanes<W> t, sr, cr;
  sin_cos_reduced(q, t, sr, cr);
  // The quadrant k sits in t's low mantissa bits: odd k swaps sine and cosine, k = 2, 3
  // negate the sine and k = 1, 2 the cosine (the scalar switch, as masks).
  LaneBits<W> k;
  bits_of<W>(t, k);
  const LaneBits<W> odd = -(k & 1);
  const LaneBits<W> negate_sine = ((k >> 1) & 1) << 63, negate_cosine = (((k + 1) >> 1) & 1) << 63;
  select_negate<W>(odd, cr, sr, negate_sine, s);
  select_negate<W>(odd, sr, cr, negate_cosine, c);
}

// out = p + R v, R v in detail::rotate's order (the scalar kernel's).
template <int W>
MOTIF_ALWAYS_INLINE void rotate_add(const std::array<Lanes<W>, 9>& r, const double* v, const std::array<Lanes<W>, 3>& p,
                                    std::array<Lanes<W>, 3>& out) noexcept {
  out[0] = p[0] + ((r[0] * v[0] + r[3] * v[1]) + r[6] * v[2]);
  out[1] = p[1] + ((r[1] * v[0] + r[4] * v[1]) + r[7] * v[2]);
  out[2] = p[2] + (r[2] * v[0] + (r[5] * v[1] + r[8] * v[2]));
}

// Columns q .. q + (W - 1) dof (column-major, `dof` apart) into out .. out + (W - 1) stride.
// Rotations are column-major, as Eigen stores them, and every sum runs in the scalar
// kernel's order.
template <int W, int Dof, class Points>
MOTIF_ALWAYS_INLINE void point_columns_lanes(const SerialChain<Dof>& chain, const Points& points, const double* q,
                                             double* out, Index stride) {
  using L = Lanes<W>;
  std::array<std::array<L, 9>, Dof + 1> rot;
  std::array<std::array<L, 3>, Dof + 1> origin;
  for (int e = 0; e < 9; ++e) broadcast<W>(chain.base.rotation.data()[e], rot[0][e]);
  for (int i = 0; i < 3; ++i) broadcast<W>(chain.base.translation(i), origin[0][i]);
  for (int j = 0; j < Dof; ++j) {
    const BasicJoint<double>& joint = chain.joints[static_cast<std::size_t>(j)];
    const std::array<L, 9>& r = rot[j];
    const std::array<L, 3>& p = origin[j];
    const double* tb = joint.before.translation.data();
    std::array<L, 3> pj;
    rotate_add<W>(r, tb, p, pj);
    L qj;
    for (int k = 0; k < W; ++k) qj[k] = q[j + k * Dof];
    L s, c;
    sin_cos_lanes<W>(qj, s, c);
    std::array<L, 9> rq;
    for (int i = 0; i < 3; ++i) {
      rq[i] = c * r[i] + s * r[3 + i];
      rq[3 + i] = c * r[3 + i] - s * r[i];
      rq[6 + i] = r[6 + i];
    }
    const double* m = joint.after.rotation.data();
    for (int col = 0; col < 3; ++col)
      for (int i = 0; i < 3; ++i)
        rot[j + 1][3 * col + i] = (rq[i] * m[3 * col] + rq[3 + i] * m[3 * col + 1]) + rq[6 + i] * m[3 * col + 2];
    const double* ta = joint.after.translation.data();
    rotate_add<W>(rq, ta, pj, origin[j + 1]);
  }
  for (std::size_t s = 0; s < points.size(); ++s) {
    const auto l = static_cast<std::size_t>(points[s].link);
    std::array<L, 3> v;
    rotate_add<W>(rot[l], points[s].center.data(), origin[l], v);
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < W; ++k)
        out[3 * s + static_cast<std::size_t>(i) + static_cast<std::size_t>(k * stride)] = v[i][k];
  }
}

// Every column of x (dof x T) in groups of W; the tail and the groups with a joint value
// beyond the inline sine's range take the scalar kernel.
template <int W, int Dof, class Points>
MOTIF_ALWAYS_INLINE void point_trajectory_lanes(const SerialChain<Dof>& chain, const Points& points,
                                                const Trajectory<Dof>& x, Eigen::MatrixXd& out) {
  const Index T = x.cols(), stride = out.rows();
  ChainData<Dof> data(chain.dof());
  Index t = 0;
  for (; t + W <= T; t += W) {
    const double* q = x.data() + t * Dof;
    bool in_range = true;
    for (int e = 0; e < W * Dof; ++e) in_range &= std::abs(q[e]) < sin_cos_range;
    if (in_range) [[likely]] {
      point_columns_lanes<W>(chain, points, q, out.data() + t * stride, stride);
    } else {
      for (int k = 0; k < W; ++k) point_column_scalar(chain, points, q + k * Dof, data, out.data() + (t + k) * stride);
    }
  }
  for (; t < T; ++t) point_column_scalar(chain, points, x.data() + t * Dof, data, out.data() + t * stride);
}

/// The lane kernel at width 2 (SSE2 or NEON), for any build.
template <int Dof, class Points>
void point_trajectory_lanes2(const SerialChain<Dof>& chain, const Points& points, const Trajectory<Dof>& x,
                             Eigen::MatrixXd& out) {
  point_trajectory_lanes<2>(chain, points, x, out);
}

#if MOTIF_HAS_AVX2_DISPATCH
/// The lane kernel at width 4, compiled for AVX2 (without FMA: the same bits); call it only
/// where cpu_has_avx2().
template <int Dof, class Points>
MOTIF_TARGET_AVX2 void point_trajectory_lanes4(const SerialChain<Dof>& chain, const Points& points,
                                               const Trajectory<Dof>& x, Eigen::MatrixXd& out) {
  point_trajectory_lanes<4>(chain, points, x, out);
}
#endif

#endif  // MOTIF_HAS_LANES

/// World positions of points (each with `.link` and `.center` in that link's frame) at every
/// column of x: out is (3 P) x T, point p in rows 3p .. 3p + 2. Sizes, links and values
/// are the caller's to check.
template <int Dof, class Points>
void point_trajectory(const SerialChain<Dof>& chain, const Points& points, const Trajectory<Dof>& x,
                      Eigen::MatrixXd& out) {
  out.resize(3 * static_cast<Index>(points.size()), x.cols());
#if MOTIF_HAS_LANES
  if constexpr (Dof != Eigen::Dynamic) {
    if (lane_kinematics_applies(chain)) {
#if defined(__AVX2__)
      point_trajectory_lanes<4>(chain, points, x, out);
#else
#if MOTIF_HAS_AVX2_DISPATCH
      if (cpu_has_avx2()) return point_trajectory_lanes4(chain, points, x, out);
#endif
      point_trajectory_lanes2(chain, points, x, out);
#endif
      return;
    }
  }
#endif
  ChainData<Dof> data(chain.dof());
  for (Index t = 0; t < x.cols(); ++t)
    point_column_scalar(chain, points, x.data() + t * x.rows(), data, out.data() + t * out.rows());
}

}  // namespace motif::detail
