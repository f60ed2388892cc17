#pragma once
// The random source of every solver: xoshiro256++ (Blackman & Vigna 2018) seeded by splitmix64,
// with its own uniform and normal transforms so results are bit-identical across standard
// libraries (std:: distributions are implementation-defined).

#include <cmath>
#include <cstdint>

namespace arcik::detail {

// Thread safety: not thread-safe; one generator per solve call (scratch state).
class Rng {
 public:
  explicit Rng(std::uint64_t seed) {
    for (auto& word : s_) word = splitmix(seed);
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
  // Standard normal (Marsaglia polar method).
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u, v, r2;
    do {
      u = 2.0 * uniform() - 1.0;
      v = 2.0 * uniform() - 1.0;
      r2 = u * u + v * v;
    } while (r2 >= 1.0 || r2 == 0.0);
    const double m = std::sqrt(-2.0 * std::log(r2) / r2);
    spare_ = v * m;
    has_spare_ = true;
    return u * m;
  }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  static std::uint64_t splitmix(std::uint64_t& x) {
    std::uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  std::uint64_t s_[4];
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace arcik::detail
