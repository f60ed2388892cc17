#pragma once
// sin and cos together, inline and branch-free, written once for scalars and for SIMD vectors
// (SSE2, the x86-64 baseline, and AVX2 where the FK picks it at run time). The polynomials and the three-part reduction constants are those
// of Cephes (Moshier 1989, sin.c): minimax on [-pi/4, pi/4], within 1 ulp there; the argument is
// reduced by the nearest multiple of pi/2 in Cody-Waite form (Cody & Waite 1980), exact while
// that multiple fits the leading part's spare bits, which kSinCosReducedMax keeps well inside.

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
// They are always inlined, so that a caller compiled for a wider instruction set (the AVX2
// clone of the batched FK) gets them compiled for it too; the 4-lane ones therefore never exist
// out of line, and GCC's ABI note on 32-byte vectors in a baseline build does not apply.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"
typedef double Double2 __attribute__((vector_size(16)));  // SSE2, the x86-64 baseline
typedef double Double4 __attribute__((vector_size(32)));  // AVX
#define ARCIK_INLINE inline __attribute__((always_inline))

ARCIK_INLINE double blend(bool b, double x, double y) { return select(b, x, y); }
template <class M>
ARCIK_INLINE Double2 blend(M m, Double2 x, Double2 y) { return m ? x : y; }
template <class M>
ARCIK_INLINE Double4 blend(M m, Double4 x, Double4 y) { return m ? x : y; }
ARCIK_INLINE double absolute(double x) { return std::abs(x); }
template <class D>
ARCIK_INLINE D absolute(D x) {
  typedef decltype(x < x) M;
  return reinterpret_cast<D>(reinterpret_cast<M>(x) & (M{} + 0x7fffffffffffffff));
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
// Double2 or Double4. Callers with unbounded input fix up the rare large arguments (sinCos, tipPositions).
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
