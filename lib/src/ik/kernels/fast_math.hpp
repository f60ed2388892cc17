#pragma once
// Elementary functions inline and branch-free, written once for scalars and for SIMD vectors
// (SSE2, the x86-64 baseline, and AVX2 and AVX-512 where the FK and the GA pick them at run
// time), so every lane width gives the same bits:
// - sin and cos together: the polynomials and the three-part reduction constants are those of
//   Cephes (Moshier 1989, sin.c): minimax on [-pi/4, pi/4], within 1 ulp there; the argument is
//   reduced by the nearest multiple of pi/2 in Cody-Waite form (Cody & Waite 1980), exact while
//   that multiple fits the leading part's spare bits, which kSinCosReducedMax keeps well inside;
// - log and exp (fdlibm's reductions, series to full precision) and the small roots built on
//   them, for the GA's polynomial mutation;
// - selects, min/max/clamp and lane loads used by the solvers' vectorised operators.

#include <cmath>
#include <cstdint>
#include <cstring>

namespace arcik::detail {

// b ? x : y without a branch (a bit blend), so scalar code does not pay for mispredicted
// branches on random data. Exact: returns x or y bit for bit.
inline double select(bool b, double x, double y) {
  std::uint64_t xb, yb;
  std::memcpy(&xb, &x, sizeof xb);
  std::memcpy(&yb, &y, sizeof yb);
  const std::uint64_t m = 0 - static_cast<std::uint64_t>(b);
  const std::uint64_t r = (xb & m) | (yb & ~m);
  double out;
  std::memcpy(&out, &r, sizeof out);
  return out;
}

// Up to this |x| the reduced path is accurate to a few ulp of 1; beyond it (and for inf / NaN)
// sinCos() falls back to libm. Far below Cephes' own limit (2^30).
constexpr double kSinCosReducedMax = 1e5;

// The kernels below are written once for a scalar `double` and for short SIMD vectors of
// doubles (GCC/Clang vector extensions: +, *, / and comparisons act lane-wise; a comparison
// gives a lane mask). Vector selects are mask blends, scalar ones bit blends: neither branches.
// They are always inlined, so that a caller compiled for a wider instruction set (the AVX2 and
// AVX-512 clones of the batched FK, the GA's AVX2 clone) gets them compiled for it too; the 4-
// and 8-lane ones therefore never exist out of line, and GCC's ABI note on 32- and 64-byte
// vectors in a baseline build does not apply (callers' own helpers must be always_inline too).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"
typedef double Double2 __attribute__((vector_size(16)));  // SSE2, the x86-64 baseline
typedef double Double4 __attribute__((vector_size(32)));  // AVX
typedef double Double8 __attribute__((vector_size(64)));  // AVX-512
#define ARCIK_INLINE inline __attribute__((always_inline))

ARCIK_INLINE double blend(bool b, double x, double y) { return select(b, x, y); }
template <class M>
ARCIK_INLINE Double2 blend(M m, Double2 x, Double2 y) { return m ? x : y; }
template <class M>
ARCIK_INLINE Double4 blend(M m, Double4 x, Double4 y) { return m ? x : y; }
template <class M>
ARCIK_INLINE Double8 blend(M m, Double8 x, Double8 y) { return m ? x : y; }
ARCIK_INLINE double absolute(double x) { return std::abs(x); }
template <class D>
ARCIK_INLINE D absolute(D x) {
  typedef decltype(x < x) M;
  return reinterpret_cast<D>(reinterpret_cast<M>(x) & (M{} + 0x7fffffffffffffff));
}

// std::max, std::min and std::clamp bit for bit ((a < b) ? b : a, (b < a) ? b : a, and
// v < lo ? lo : hi < v ? hi : v), for doubles and lanes, without branches.
template <class D>
ARCIK_INLINE D maxOf(D a, D b) { return blend(a < b, b, a); }
template <class D>
ARCIK_INLINE D minOf(D a, D b) { return blend(b < a, b, a); }
template <class D>
ARCIK_INLINE D clampOf(D v, D lo, D hi) { return blend(v < lo, lo, blend(hi < v, hi, v)); }
// Unaligned loads and stores of the lanes at p.
template <class D>
ARCIK_INLINE D loadLanes(const double* p) {
  D x;
  std::memcpy(&x, p, sizeof x);
  return x;
}
template <class D>
ARCIK_INLINE void storeLanes(double* p, D x) { std::memcpy(p, &x, sizeof x); }
// f applied to each lane: for libm functions without a lane-wise form (the compiler turns
// sqrt into one vector instruction where math errno is off).
template <class D, class F>
ARCIK_INLINE D lanewise(D x, F f) {
  if constexpr (sizeof(D) == sizeof(double)) {
    return f(x);
  } else {
    for (int l = 0; l < static_cast<int>(sizeof(D) / sizeof(double)); ++l) x[l] = f(x[l]);
    return x;
  }
}

// Cephes' minimax polynomials for |r| <= pi/4 in z = r^2 (sin.c): sin r = r + r z sinTail(z),
// cos r = 1 - z/2 + z^2 cosTail(z), each within 1 ulp there.
template <class D>
ARCIK_INLINE D sinTail(D z) {
  return ((((1.58962301576546568060E-10 * z - 2.50507477628578072866E-8) * z + 2.75573136213857245213E-6) * z -
           1.98412698295895385996E-4) * z + 8.33333333332211858878E-3) * z - 1.66666666666666307295E-1;
}
template <class D>
ARCIK_INLINE D cosTail(D z) {
  return ((((-1.13585365213876817300E-11 * z + 2.08757008419747316778E-9) * z - 2.75573141792967388112E-7) * z +
           2.48015872888517045348E-5) * z - 1.38888888888730564116E-3) * z + 4.16666666666665929218E-2;
}

// The reduced path for |x| <= kSinCosReducedMax (other x give garbage or NaN), D = double,
// Double2, Double4 or Double8. Callers with unbounded input fix up the rare large arguments (sinCos, tipPositions).
template <class D>
ARCIK_INLINE void sinCosKernel(D x, D& s, D& c) {
  // Adding 1.5 * 2^52 rounds a double of magnitude < 2^51 to an integer (round to nearest even).
  constexpr double kRound = 6755399441055744.0;
  constexpr double kTwoOverPi = 0.63661977236758134308;
  // pi/4 = DP1 + DP2 + DP3; DP1 and DP2 have trailing zero bits, so y * DP1 and y * DP2 are exact.
  constexpr double kDp1 = 7.85398125648498535156E-1, kDp2 = 3.77489470793079817668E-8,
                   kDp3 = 2.69515142907905952645E-15;
  const D n = (x * kTwoOverPi + kRound) - kRound;  // nearest integer to x / (pi/2)
  const D y = 2.0 * n;                              // the same multiple in units of pi/4
  const D r = ((x - y * kDp1) - y * kDp2) - y * kDp3;  // in [-pi/4, pi/4]
  const D z = r * r;
  const D ps = r + r * z * sinTail(z);
  const D pc = 1.0 - 0.5 * z + z * z * cosTail(z);
  // The quadrant n mod 4 without integer conversion: f = n/4 - round(n/4) is 0, 0.25, +-0.5 or
  // -0.25 for n = 0, 1, 2, 3 (mod 4). sin(r + n pi/2) and cos(r + n pi/2) by quadrant:
  //   0: (s, c)   1: (c, -s)   2: (-s, -c)   3: (-c, s)
  const D a = 0.25 * n;
  const D f = a - ((a + kRound) - kRound);
  const auto odd = f * f == 0.0625;  // bool for double, a lane mask for vectors
  const D sv = blend(odd, pc, ps), cv = blend(odd, ps, pc);
  s = blend((f < -0.125) | (f > 0.375), -sv, sv);  // quadrants 2 and 3
  c = blend((f > 0.125) | (f < -0.375), -cv, cv);  // quadrants 1 and 2
}

// The integer lanes of D (same width), for the bit manipulations of logKernel and expKernel.
template <class D>
struct LaneBits;
template <>
struct LaneBits<double> {
  typedef std::uint64_t type;
};
template <>
struct LaneBits<Double2> {
  typedef std::uint64_t type __attribute__((vector_size(16)));
};
template <>
struct LaneBits<Double4> {
  typedef std::uint64_t type __attribute__((vector_size(32)));
};
template <class D, class U = typename LaneBits<D>::type>
ARCIK_INLINE U bitsOf(D x) {
  U u;
  std::memcpy(&u, &x, sizeof u);
  return u;
}
template <class D, class U>
ARCIK_INLINE D fromBits(U u) {
  D x;
  std::memcpy(&x, &u, sizeof x);
  return x;
}

// ln 2 = kLn2Hi + kLn2Lo; kLn2Hi has 21 trailing zero bits, so k * kLn2Hi is exact for |k| < 2^21.
constexpr double kLn2Hi = 6.93147180369123816490e-01, kLn2Lo = 1.90821492927058770002e-10;

// Natural logarithm of a positive finite x (normal or subnormal; 0, negatives, inf and NaN give
// garbage), within about 1 ulp. The reduction is fdlibm's (e_log.c): x = 2^k (1 + f) with
// 1 + f in [sqrt(1/2), sqrt(2)), s = f / (2 + f), and log(1 + f) = f - (f^2/2 - s (f^2/2 + R)),
// where R = 2 s^2 / 3 + 2 s^4 / 5 + ... is here the atanh series itself, to s^20 (|s| < 0.1716:
// the first term left out is below 1e-18 of the result).
template <class D>
ARCIK_INLINE D logKernel(D x) {
  typedef typename LaneBits<D>::type U;
  constexpr double kTwo52 = 4503599627370496.0;
  const auto tiny = x < 2.2250738585072014e-308;  // subnormal: scaled up by 2^54 first
  x = blend(tiny, x * 18014398509481984.0, x);
  const U bits = bitsOf(x);
  // The exponent field as a double: 2^52 + field is exact in the bits 0x433 << 52 | field.
  D k = fromBits<D>((bits >> 52) | (U{} + 0x4330000000000000ULL)) - (kTwo52 + 1023.0);
  k = blend(tiny, k - 54.0, k);
  D m = fromBits<D>((bits & (U{} + 0x000fffffffffffffULL)) | (U{} + 0x3ff0000000000000ULL));  // [1, 2)
  const auto big = m > 1.41421356237309504880;
  m = blend(big, 0.5 * m, m);
  k = blend(big, k + 1.0, k);
  const D f = m - 1.0;  // exact (Sterbenz)
  const D s = f / (2.0 + f);
  const D z = s * s;
  const D r = z * (2.0 / 3 + z * (2.0 / 5 + z * (2.0 / 7 + z * (2.0 / 9 + z * (2.0 / 11 + z * (2.0 / 13 +
              z * (2.0 / 15 + z * (2.0 / 17 + z * (2.0 / 19 + z * (2.0 / 21))))))))));
  const D hfsq = 0.5 * f * f;
  return k * kLn2Hi - ((hfsq - (s * (hfsq + r) + k * kLn2Lo)) - f);
}

// e^y for y in [-708, 709] (a normal result; other y give garbage), within about 1 ulp: y = k ln 2
// + r with k the nearest integer to y / ln 2 (Cody-Waite, |r| <= ln 2 / 2), e^r by its Taylor
// series to r^13 (the first term left out is below 5e-18), scaled by 2^k through the exponent bits.
template <class D>
ARCIK_INLINE D expKernel(D y) {
  typedef typename LaneBits<D>::type U;
  constexpr double kRound = 6755399441055744.0;  // 1.5 * 2^52: adding it rounds to an integer
  const D kr = y * 1.44269504088896338700 + kRound;
  const D k = kr - kRound;
  const D r = (y - k * kLn2Hi) - k * kLn2Lo;
  const D p = 1.0 + r * (1.0 + r * (1.0 / 2 + r * (1.0 / 6 + r * (1.0 / 24 + r * (1.0 / 120 + r * (1.0 / 720 +
              r * (1.0 / 5040 + r * (1.0 / 40320 + r * (1.0 / 362880 + r * (1.0 / 3628800 + r * (1.0 / 39916800 +
              r * (1.0 / 479001600 + r * (1.0 / 6227020800.0)))))))))))));
  // kr's low bits hold k in two's complement (relative to kRound's): k + 1023 is the exponent field.
  const U field = bitsOf(kr) - bitsOf(D{} + kRound) + (U{} + 1023);
  return p * fromBits<D>(field << 52);
}

// x^p for x in [0, inf) and p in (0, 0.2] (the small roots of the GA's operators), as
// e^(p log x), within a few ulp; x = 0 gives 0. |p log x| <= 0.2 * 745 keeps e^ normal.
template <class D>
ARCIK_INLINE D smallRootKernel(D x, double p) {
  const D r = expKernel(p * logKernel(x));
  return blend(x == 0.0, D{}, r);
}

#pragma GCC diagnostic pop

// The reduced path alone, scalar: for |x| <= kSinCosReducedMax.
inline void sinCosReduced(double x, double& s, double& c) { sinCosKernel(x, s, c); }

// sin(x) and cos(x) for every double: the reduced path, libm for |x| > kSinCosReducedMax,
// infinities and NaN.
inline void sinCos(double x, double& s, double& c) {
  if (std::abs(x) <= kSinCosReducedMax) {
    sinCosReduced(x, s, c);
  } else {
    s = std::sin(x);
    c = std::cos(x);
  }
}

}  // namespace arcik::detail
