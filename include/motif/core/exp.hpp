// exp(x) for many arguments at once, for the weights exp(-h (S - min S) / range) that STOMP
// forms for every rollout and timestep: a table of 2^(j/64) and a degree-5 polynomial, run on
// two or four lanes (core/lanes.hpp). The lanes and the scalar function do the same IEEE
// operations in the same order, so every path gives the same bits on every thread; libm's
// exp is one call per value and differs between library versions.
//
// Accuracy: below 1 ulp of the true value on [-708, 709] (0.81 the worst of 4 million
// arguments against a long-double exp; tests/test_exp.cpp checks 1 ulp); it gives glibc's
// bits for about 97% of arguments. Outside the range: 0 below -708 (the true value is below
// 3.3e-308, a weight that cannot matter next to exp(0) = 1), +inf above 709; NaN gives NaN.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>

#include "motif/core/lanes.hpp"

namespace motif {
namespace detail {

// clang-format off
// 2^(j / 64) = hi + lo, j = 0 .. 63: hi correctly rounded, lo the rest (from 60 digits).
inline constexpr double exp2_sixty_fourths_hi[64] = {
    0x1.0000000000000p+0, 0x1.02c9a3e778061p+0, 0x1.059b0d3158574p+0, 0x1.0874518759bc8p+0,
    0x1.0b5586cf9890fp+0, 0x1.0e3ec32d3d1a2p+0, 0x1.11301d0125b51p+0, 0x1.1429aaea92de0p+0,
    0x1.172b83c7d517bp+0, 0x1.1a35beb6fcb75p+0, 0x1.1d4873168b9aap+0, 0x1.2063b88628cd6p+0,
    0x1.2387a6e756238p+0, 0x1.26b4565e27cddp+0, 0x1.29e9df51fdee1p+0, 0x1.2d285a6e4030bp+0,
    0x1.306fe0a31b715p+0, 0x1.33c08b26416ffp+0, 0x1.371a7373aa9cbp+0, 0x1.3a7db34e59ff7p+0,
    0x1.3dea64c123422p+0, 0x1.4160a21f72e2ap+0, 0x1.44e086061892dp+0, 0x1.486a2b5c13cd0p+0,
    0x1.4bfdad5362a27p+0, 0x1.4f9b2769d2ca7p+0, 0x1.5342b569d4f82p+0, 0x1.56f4736b527dap+0,
    0x1.5ab07dd485429p+0, 0x1.5e76f15ad2148p+0, 0x1.6247eb03a5585p+0, 0x1.6623882552225p+0,
    0x1.6a09e667f3bcdp+0, 0x1.6dfb23c651a2fp+0, 0x1.71f75e8ec5f74p+0, 0x1.75feb564267c9p+0,
    0x1.7a11473eb0187p+0, 0x1.7e2f336cf4e62p+0, 0x1.82589994cce13p+0, 0x1.868d99b4492edp+0,
    0x1.8ace5422aa0dbp+0, 0x1.8f1ae99157736p+0, 0x1.93737b0cdc5e5p+0, 0x1.97d829fde4e50p+0,
    0x1.9c49182a3f090p+0, 0x1.a0c667b5de565p+0, 0x1.a5503b23e255dp+0, 0x1.a9e6b5579fdbfp+0,
    0x1.ae89f995ad3adp+0, 0x1.b33a2b84f15fbp+0, 0x1.b7f76f2fb5e47p+0, 0x1.bcc1e904bc1d2p+0,
    0x1.c199bdd85529cp+0, 0x1.c67f12e57d14bp+0, 0x1.cb720dcef9069p+0, 0x1.d072d4a07897cp+0,
    0x1.d5818dcfba487p+0, 0x1.da9e603db3285p+0, 0x1.dfc97337b9b5fp+0, 0x1.e502ee78b3ff6p+0,
    0x1.ea4afa2a490dap+0, 0x1.efa1bee615a27p+0, 0x1.f50765b6e4540p+0, 0x1.fa7c1819e90d8p+0,
};
inline constexpr double exp2_sixty_fourths_lo[64] = {
    0x0.0p+0, -0x1.19083535b085dp-56, 0x1.d73e2a475b465p-55, 0x1.186be4bb284ffp-57,
    0x1.8a62e4adc610bp-54, 0x1.03a1727c57b53p-59, -0x1.6c51039449b3ap-54, -0x1.32fbf9af1369ep-54,
    -0x1.19041b9d78a76p-55, 0x1.e5b4c7b4968e4p-55, 0x1.e016e00a2643cp-54, 0x1.dc775814a8495p-55,
    0x1.9b07eb6c70573p-54, 0x1.2bd339940e9d9p-55, 0x1.612e8afad1255p-55, 0x1.0024754db41d5p-54,
    0x1.6f46ad23182e4p-55, 0x1.32721843659a6p-54, -0x1.63aeabf42eae2p-54, -0x1.5e436d661f5e3p-56,
    0x1.ada0911f09ebcp-55, -0x1.ef3691c309278p-58, 0x1.89b7a04ef80d0p-59, 0x1.3c1a3b69062f0p-56,
    0x1.d4397afec42e2p-56, -0x1.4b309d25957e3p-54, -0x1.07abe1db13cadp-55, 0x1.9bb2c011d93adp-54,
    0x1.6324c054647adp-54, 0x1.ba6f93080e65ep-54, -0x1.383c17e40b497p-54, -0x1.bb60987591c34p-54,
    -0x1.bdd3413b26456p-54, -0x1.bbe3a683c88abp-57, -0x1.16e4786887a99p-55, -0x1.0245957316dd3p-54,
    -0x1.41577ee04992fp-55, 0x1.05d02ba15797ep-56, -0x1.d4c1dd41532d8p-54, -0x1.fc6f89bd4f6bap-54,
    0x1.6e9f156864b27p-54, 0x1.5cc13a2e3976cp-55, -0x1.75fc781b57ebcp-57, -0x1.d185b7c1b85d1p-54,
    0x1.c7c46b071f2bep-56, -0x1.359495d1cd533p-54, -0x1.d2f6edb8d41e1p-54, 0x1.0fac90ef7fd31p-54,
    0x1.7a1cd345dcc81p-54, -0x1.2805e3084d708p-57, -0x1.5584f7e54ac3bp-56, 0x1.23dd07a2d9e84p-55,
    0x1.11065895048ddp-55, 0x1.2884dff483cadp-54, 0x1.503cbd1e949dbp-56, -0x1.cbc3743797a9cp-54,
    0x1.2ed02d75b3707p-55, 0x1.c2300696db532p-54, -0x1.1a5cd4f184b5cp-54, 0x1.39e8980a9cc8fp-55,
    -0x1.e9c23179c2893p-54, 0x1.dc7f486a4b6b0p-54, 0x1.9d3e12dd8a18bp-54, 0x1.74853f3a5931ep-55,
};
// clang-format on

struct ExpConstants {
  static constexpr double round_shift = 0x1.8p52;  // adding it rounds to an integer
  static constexpr double sixty_four_over_ln2 = 0x1.71547652b82fep+6;
  static constexpr double ln2_over_64_hi = 0x1.62e42fee00000p-7;  // 32 bits: k * hi is exact
  static constexpr double ln2_over_64_lo = 0x1.a39ef35793c76p-39;
  static constexpr double c3 = 0x1.5555555555555p-3;  // 1/6
  static constexpr double c4 = 0x1.5555555555555p-5;  // 1/24
  static constexpr double c5 = 0x1.1111111111111p-7;  // 1/120
  static constexpr double lowest = -708.0;            // below: 0 (2^m stays normal above)
  static constexpr double highest = 709.0;            // above: +inf
};

}  // namespace detail

/// exp(x) by the recipe above: x = (64 m + j) ln2 / 64 + r with |r| <= ln2 / 128, then
/// 2^m (hi + (lo + hi e)) with 2^(j/64) = hi + lo and e = r + r^2 / 2 + ... + r^5 / 120: one
/// rounding of a sum whose small part is accurate.
inline double table_exp(double x) noexcept {
  using C = detail::ExpConstants;
  const double s = x * C::sixty_four_over_ln2 + C::round_shift;
  const double k = s - C::round_shift;
  const std::uint64_t ki = std::bit_cast<std::uint64_t>(s) - std::bit_cast<std::uint64_t>(C::round_shift);
  const std::uint64_t j = ki & 63u;
  const double r = (x - k * C::ln2_over_64_hi) - k * C::ln2_over_64_lo;
  const double e = r + r * r * (0.5 + r * (C::c3 + r * (C::c4 + r * C::c5)));
  // 2^m from its bits ((ki - j) / 64 = m, in [-1022, 1023] on the range): an exact scaling.
  const double two_m = std::bit_cast<double>(((ki - j) << 46) + (std::uint64_t{1023} << 52));
  const double hi = detail::exp2_sixty_fourths_hi[j];
  const double y = two_m * (hi + (detail::exp2_sixty_fourths_lo[j] + hi * e));
  return x < C::lowest ? 0.0 : x > C::highest ? std::numeric_limits<double>::infinity() : y;
}

namespace detail {

#if MOTIF_HAS_LANES
// table_exp on W lanes: the same operations, lane by lane.
template <int W>
inline __attribute__((always_inline)) void table_exp_lanes(const double* in, double* out) noexcept {
  using C = ExpConstants;
  Lanes<W> x, shift, s, k, r, e, t, y;
  std::memcpy(&x, in, sizeof x);
  broadcast<W>(C::round_shift, shift);
  s = x * C::sixty_four_over_ln2 + shift;
  k = s - shift;
  LaneBits<W> sb, shift_bits, ki, j, tb;
  bits_of<W>(s, sb);
  bits_of<W>(shift, shift_bits);
  ki = sb - shift_bits;
  j = ki & 63;
  r = (x - k * C::ln2_over_64_hi) - k * C::ln2_over_64_lo;
  e = r + r * r * (0.5 + r * (C::c3 + r * (C::c4 + r * C::c5)));
  Lanes<W> hi, lo;
  for (int i = 0; i < W; ++i) {
    hi[i] = exp2_sixty_fourths_hi[j[i]];
    lo[i] = exp2_sixty_fourths_lo[j[i]];
  }
  tb = ((ki - j) << 46) + (std::int64_t{1023} << 52);
  lanes_of<W>(tb, t);
  y = t * (hi + (lo + hi * e));
  Lanes<W> zero, inf;
  broadcast<W>(0.0, zero);
  broadcast<W>(std::numeric_limits<double>::infinity(), inf);
  const LaneBits<W> none{};
  select_negate<W>(x < C::lowest, zero, y, none, y);
  select_negate<W>(x > C::highest, inf, y, none, y);
  std::memcpy(out, &y, sizeof y);
}

MOTIF_TARGET_AVX2 inline void table_exp_in_place_avx2(double* x, std::size_t n) noexcept {
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) table_exp_lanes<4>(x + i, x + i);
  for (; i < n; ++i) x[i] = table_exp(x[i]);
}
#endif

}  // namespace detail

/// x[i] = table_exp(x[i]) for i < n: four lanes where the processor runs AVX2, else two; the
/// same bits on every path.
inline void table_exp_in_place(double* x, std::size_t n) noexcept {
#if MOTIF_HAS_LANES
#if MOTIF_HAS_AVX2_DISPATCH
  if (detail::cpu_has_avx2()) {
    detail::table_exp_in_place_avx2(x, n);
    return;
  }
#endif
  std::size_t i = 0;
  for (; i + 2 <= n; i += 2) detail::table_exp_lanes<2>(x + i, x + i);
  for (; i < n; ++i) x[i] = table_exp(x[i]);
#else
  for (std::size_t i = 0; i < n; ++i) x[i] = table_exp(x[i]);
#endif
}

}  // namespace motif
