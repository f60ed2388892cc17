#pragma once
// The random source of every solver: xoshiro256++ (Blackman & Vigna 2018) seeded by splitmix64,
// with its own uniform and normal transforms so results are bit-identical across standard
// libraries (std:: distributions are implementation-defined). normal() does call libm's exp and
// log: once for its tables, and in its rare wedge and tail draws.

#include <cmath>
#include <cstdint>

#include "arcik/seed.hpp"

namespace arcik {

// Thread safety: not thread-safe; one generator per solve call (scratch state).
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : zig_x_(zigguratX()), zig_f_(zigguratF()) {
    for (auto& word : s_) word = splitmix64Next(seed);
  }
  std::uint64_t next() {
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
  // Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Two independent uniforms in [0, 1) with 32 random bits each, from one draw: half the
  // generator's cost where that resolution is plenty (PSO's r1, r2).
  void uniformPair(double& a, double& b) { pairOf(next(), a, b); }
  // The two uniforms of uniformPair from a draw of next() kept for later.
  static void pairOf(std::uint64_t x, double& a, double& b) {
    // Through int64 (the same values, below 2^32): x86 has no unsigned 64-bit conversion.
    a = static_cast<double>(static_cast<std::int64_t>(x >> 32)) * 0x1.0p-32;
    b = static_cast<double>(static_cast<std::int64_t>(x & 0xffffffffULL)) * 0x1.0p-32;
  }
  // Uniform integer in [0, n), 0 < n < 2^31 (Lemire's multiply-shift on 32 bits; bias < n / 2^32).
  int index(int n) { return static_cast<int>(((next() >> 32) * static_cast<std::uint64_t>(n)) >> 32); }
  // Two uniform integers in [0, n) and [0, m) from one draw (its high and low 32 bits, each
  // mapped as index() maps the high ones): half the generator's cost for ABC's pairs of choices.
  void indexPair(int n, int m, int& a, int& b) {
    const std::uint64_t x = next();
    a = static_cast<int>(((x >> 32) * static_cast<std::uint64_t>(n)) >> 32);
    b = static_cast<int>(((x & 0xffffffffULL) * static_cast<std::uint64_t>(m)) >> 32);
  }
  // Standard normal: the ziggurat of Marsaglia & Tsang (2000) with 256 layers. One draw of
  // next() gives the layer (its low 8 bits) and a signed 53-bit uniform (its high bits); most
  // draws end there with one multiplication and one comparison. The rest test a wedge (one exp)
  // or sample the tail beyond R (Marsaglia 1964, two logs).
  double normal() {
    for (;;) {
      const std::uint64_t w = next();
      const int i = static_cast<int>(w & 255u);
      // In [-1, 1): the high 53 bits as a signed integer (an arithmetic shift), times 2^-52.
      const double u = static_cast<double>(static_cast<std::int64_t>(w) >> 11) * 0x1.0p-52;
      const double x = u * zig_x_[i];
      if (std::abs(x) < zig_x_[i + 1]) return x;  // inside the layer's box (for layer 0, |x| < R)
      if (i == 0) return normalTail(u < 0.0);
      const double y = zig_f_[i] + uniform() * (zig_f_[i + 1] - zig_f_[i]);
      if (y < std::exp(-0.5 * x * x)) return x;  // under the curve in the layer's wedge
    }
  }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  // Beyond R, from the base layer: R + a with a = -log(U1) / R, kept when -2 log(U2) >= a^2.
  double normalTail(bool negative);
  // The ziggurat's layer widths x[0..256] and heights f[0..256] (computed once, shared).
  static const double* zigguratX();
  static const double* zigguratF();
  std::uint64_t s_[4];
  const double* zig_x_;  // held, so normal() needs no guard of a function-local static
  const double* zig_f_;
};

}  // namespace arcik
