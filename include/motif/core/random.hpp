// Seeded random streams. Every random draw in motif comes from a generator that the caller
// seeds; per-rollout streams are derived from (seed, iteration, rollout) so that results do
// not depend on the order in which threads run.
//
// Generator: xoshiro256++ (Blackman & Vigna 2019), seeded through SplitMix64.
// Normal variates: the ziggurat method of Marsaglia & Tsang (2000) with 256 layers; about
// 99% of draws cost one 64-bit word, one multiply and one compare; fill_standard_normals
// takes two draws from each word (24 bits each) for bulk noise.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <limits>

#include "motif/core/config.hpp"

namespace motif {

/// SplitMix64 finaliser: a bijective 64-bit mixer.
constexpr std::uint64_t mix64(std::uint64_t z) noexcept {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/// xoshiro256++: small, fast, statistically strong; satisfies UniformRandomBitGenerator.
class Xoshiro256 {
 public:
  using result_type = std::uint64_t;

  explicit Xoshiro256(std::uint64_t seed = 0) noexcept { reseed(seed); }

  void reseed(std::uint64_t seed) noexcept {
    std::uint64_t z = seed;
    for (auto& word : s_) {
      z += 0x9e3779b97f4a7c15ULL;
      word = mix64(z);
    }
  }

  static constexpr result_type min() noexcept { return 0; }
  static constexpr result_type max() noexcept { return std::numeric_limits<result_type>::max(); }

  MOTIF_ALWAYS_INLINE result_type operator()() noexcept {
    const std::uint64_t result = rotl(s_[0] + s_[3], 23) + s_[0];
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  /// Uniform in [0, 1) with 53 random bits.
  double uniform() noexcept { return static_cast<double>((*this)() >> 11) * 0x1.0p-53; }

 private:
  static constexpr std::uint64_t rotl(std::uint64_t x, int k) noexcept { return (x << k) | (x >> (64 - k)); }
  std::array<std::uint64_t, 4> s_{};
};

/// The stream of one rollout: independent of thread count and evaluation order.
inline Xoshiro256 rollout_stream(std::uint64_t seed, std::uint64_t iteration, std::uint64_t rollout) noexcept {
  const std::uint64_t key = mix64(mix64(seed ^ 0x6a09e667f3bcc909ULL) + 0x9e3779b97f4a7c15ULL * (iteration + 1));
  return Xoshiro256(mix64(key ^ (0xbb67ae8584caa73bULL * (rollout + 1))));
}

namespace detail {

struct ZigguratTables {
  static constexpr int layers = 256;
  static constexpr double r = 3.6541528853610088;  // start of the tail
  static constexpr double v = 4.92867323399e-3;    // area of every layer
  std::array<double, layers + 1> x{};              // layer edges, x[0] = v / f(r) (base strip width)
  std::array<double, layers> ratio{};              // x[i+1] / x[i]: the always-accept fraction
  std::array<double, layers + 1> f{};              // exp(-x^2 / 2) at the edges
  // For 24-bit abscissas v in [-2^23, 2^23): accept |v| < half_limit (= ratio 2^23, rounded
  // up: the same test for integers), return v half_scale (= x 2^-23, exact).
  std::array<std::int32_t, layers> half_limit{};
  std::array<double, layers> half_scale{};

  ZigguratTables() noexcept {
    const auto pdf = [](double t) { return std::exp(-0.5 * t * t); };
    x[0] = v / pdf(r);
    x[1] = r;
    for (int i = 1; i < layers - 1; ++i) x[i + 1] = std::sqrt(-2.0 * std::log(v / x[i] + pdf(x[i])));
    x[layers] = 0.0;
    for (int i = 0; i < layers; ++i) ratio[i] = x[i + 1] / x[i];
    for (int i = 0; i <= layers; ++i) f[i] = pdf(x[i]);
    for (int i = 0; i < layers; ++i) {
      half_limit[i] = static_cast<std::int32_t>(std::ceil(std::ldexp(ratio[i], 23)));
      half_scale[i] = std::ldexp(x[i], -23);
    }
  }
};

// Built once at program start (no guard on the hot path).
inline const ZigguratTables ziggurat_tables{};

}  // namespace detail

namespace detail {

// The rare ziggurat cases (about 1 draw in 100): the tail and the wedges. Kept out of line
// so that the fast path inlines into sampling loops.
template <class Generator>
MOTIF_NOINLINE double standard_normal_slow(Generator& gen, int layer, double u) noexcept {
  const auto& zt = ziggurat_tables;
  for (;;) {
    if (layer == 0) {  // the tail beyond r, by Marsaglia's method
      double a = 0.0, b = 0.0;
      do {
        a = -std::log1p(-gen.uniform()) / ZigguratTables::r;
        b = -std::log1p(-gen.uniform());
      } while (b + b < a * a);
      return u < 0.0 ? -(ZigguratTables::r + a) : ZigguratTables::r + a;
    }
    const double xs = u * zt.x[layer];
    const double y = zt.f[layer] + gen.uniform() * (zt.f[layer + 1] - zt.f[layer]);
    if (y < std::exp(-0.5 * xs * xs)) return xs;
    // Rejected: draw afresh.
    const std::uint64_t bits = gen();
    layer = static_cast<int>(bits & 0xffu);
    u = static_cast<double>(static_cast<std::int64_t>(bits) >> 10) * 0x1.0p-53;
    if (std::abs(u) < zt.ratio[layer]) return u * zt.x[layer];
  }
}

}  // namespace detail

/// A standard normal variate from a 64-bit generator with a uniform() member (Xoshiro256).
template <class Generator>
MOTIF_ALWAYS_INLINE double standard_normal(Generator& gen) noexcept {
  const auto& zt = detail::ziggurat_tables;
  const std::uint64_t bits = gen();
  const int layer = static_cast<int>(bits & 0xffu);
  // Top 54 bits as a signed integer: u uniform in [-1, 1).
  const double u = static_cast<double>(static_cast<std::int64_t>(bits) >> 10) * 0x1.0p-53;
  if (std::abs(u) < zt.ratio[layer]) [[likely]]
    return u * zt.x[layer];
  return detail::standard_normal_slow(gen, layer, u);
}

namespace detail {

// One normal from 32 random bits: the low 8 pick the layer, the high 24 are a signed
// abscissa. The rare cases go to the same slow path as standard_normal.
template <class Generator>
MOTIF_ALWAYS_INLINE double standard_normal_from_half(Generator& gen, std::uint32_t half) noexcept {
  const auto& zt = ziggurat_tables;
  const int layer = static_cast<int>(half & 0xffu);
  const std::int32_t v = static_cast<std::int32_t>(half) >> 8;  // in [-2^23, 2^23)
  if (std::abs(v) < zt.half_limit[layer]) [[likely]]
    return static_cast<double>(v) * zt.half_scale[layer];
  return standard_normal_slow(gen, layer, static_cast<double>(v) * 0x1.0p-23);
}

}  // namespace detail

/// count standard normal variates into out, two from each 64-bit word (its low half first),
/// the last one from a word of its own when count is odd. Each variate has 24 random bits
/// where standard_normal has 54: a step of x 2^-23 (at most 4.4e-7) between neighbouring
/// values, far below what exploration noise needs, for about half the instructions a draw.
template <class Generator>
void fill_standard_normals(Generator& gen, double* out, std::size_t count) noexcept {
  std::size_t i = 0;
  for (; i + 2 <= count; i += 2) {
    const std::uint64_t bits = gen();
    out[i] = detail::standard_normal_from_half(gen, static_cast<std::uint32_t>(bits));
    out[i + 1] = detail::standard_normal_from_half(gen, static_cast<std::uint32_t>(bits >> 32));
  }
  if (i < count) out[i] = detail::standard_normal_from_half(gen, static_cast<std::uint32_t>(gen()));
}

}  // namespace motif
