// Lanes: W doubles that every arithmetic operator acts on at once (the compiler's vector
// extension; SSE2 or NEON registers at W = 2, AVX at W = 4), for kernels that run the same
// scalar recipe on several inputs side by side, e.g. forward kinematics of several columns
// of a trajectory. Each lane does exactly the scalar operations in the scalar order (no
// fused multiply-add unless the whole build enables it), so a lane kernel gives the bits of
// the scalar code it mirrors.
//
// MOTIF_HAS_LANES is 1 where the extension exists (GCC, Clang); callers keep a scalar path.
// MOTIF_HAS_AVX2_DISPATCH is 1 on x86-64 builds that can compile an AVX2 variant of a
// kernel (`MOTIF_TARGET_AVX2`) and choose it at run time (cpu_has_avx2()).
#pragma once

#include <cstdint>
#include <cstring>

#if defined(__GNUC__)
#define MOTIF_HAS_LANES 1
#else
#define MOTIF_HAS_LANES 0
#endif

#if MOTIF_HAS_LANES && defined(__x86_64__)
#define MOTIF_HAS_AVX2_DISPATCH 1
#define MOTIF_TARGET_AVX2 __attribute__((target("avx2")))
#else
#define MOTIF_HAS_AVX2_DISPATCH 0
#define MOTIF_TARGET_AVX2
#endif

namespace motif::detail {

#if MOTIF_HAS_LANES

template <int W>
struct LaneTypes {
  using Real __attribute__((vector_size(8 * W))) = double;
  using Bits __attribute__((vector_size(8 * W))) = std::int64_t;
};
template <int W>
using Lanes = typename LaneTypes<W>::Real;
template <int W>
using LaneBits = typename LaneTypes<W>::Bits;

// The helpers write through references: a function returning 4 lanes by value draws GCC's
// note on the AVX calling convention wherever it is instantiated.
template <int W>
inline __attribute__((always_inline)) void bits_of(const Lanes<W>& x, LaneBits<W>& b) noexcept {
  std::memcpy(&b, &x, sizeof b);
}
template <int W>
inline __attribute__((always_inline)) void lanes_of(const LaneBits<W>& b, Lanes<W>& x) noexcept {
  std::memcpy(&x, &b, sizeof x);
}
/// Every lane x.
template <int W>
inline __attribute__((always_inline)) void broadcast(double x, Lanes<W>& v) noexcept {
  for (int i = 0; i < W; ++i) v[i] = x;
}
/// Lane i of out: where mask lane i is all ones, a's; where it is zero, b's; sign bit flipped
/// where `negate` lane i has it set.
template <int W>
inline __attribute__((always_inline)) void select_negate(const LaneBits<W>& mask, const Lanes<W>& a, const Lanes<W>& b,
                                                         const LaneBits<W>& negate, Lanes<W>& out) noexcept {
  LaneBits<W> ba, bb;
  bits_of<W>(a, ba);
  bits_of<W>(b, bb);
  lanes_of<W>(((ba & mask) | (bb & ~mask)) ^ negate, out);
}

#endif  // MOTIF_HAS_LANES

/// True when this x86-64 processor runs AVX2 (checked once).
inline bool cpu_has_avx2() noexcept {
#if MOTIF_HAS_AVX2_DISPATCH
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
#else
  return false;
#endif
}

}  // namespace motif::detail
