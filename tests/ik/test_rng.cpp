// The solvers' random source: the ziggurat's tables against their defining areas, and the
// normal draws against the standard normal's moments and bin probabilities (erfc), with a fixed
// seed and bounds of about five standard errors.

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <vector>

#include "arcik/ik/rng.hpp"
#include "ik/kernels/ziggurat.hpp"

using arcik::Rng;
using arcik::kernels::Ziggurat;

namespace {

double normalCdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }
double density(double x) { return std::exp(-0.5 * x * x); }  // unnormalised, as in the ziggurat

}  // namespace

TEST_CASE("the ziggurat's layers all have area V", "[rng]") {
  const Ziggurat& z = arcik::kernels::ziggurat();
  const int n = Ziggurat::kLayers;
  const double r = Ziggurat::kR, v = Ziggurat::kV;
  CHECK(z.x[1] == r);
  CHECK(z.x[n] == 0.0);
  // Base layer: the box [0, R] x [0, f(R)] plus the tail beyond R, integral sqrt(pi/2) erfc(R/sqrt 2).
  const double tail = std::sqrt(std::acos(-1.0) / 2.0) * std::erfc(r / std::sqrt(2.0));
  CHECK(r * density(r) + tail == Approx(v).epsilon(1e-9));
  CHECK(z.x[0] * z.f[1] == Approx(v).epsilon(1e-12));
  for (int i = 1; i < n; ++i) {
    INFO("layer " << i);
    REQUIRE(z.x[i + 1] < z.x[i]);
    CHECK(z.f[i] == Approx(density(z.x[i])).epsilon(1e-15));
    // The top layer closes the recursion: its area comes out as V to 1e-9 (V has 12 digits).
    CHECK(z.x[i] * (z.f[i + 1] - z.f[i]) == Approx(v).epsilon(1e-8));
  }
}

TEST_CASE("normal() draws the standard normal", "[rng]") {
  Rng rng(20261215);
  const int n = 4000000;
  double s1 = 0, s2 = 0, s4 = 0;
  // Bins of width 0.25 on [-4, 4] and the two tails beyond.
  const double lo = -4.0, width = 0.25;
  const int bins = 32;
  std::vector<long> count(bins + 2, 0), fine(81, 0);
  long beyond_r = 0, nonfinite = 0;
  for (int k = 0; k < n; ++k) {
    const double x = rng.normal();
    nonfinite += !std::isfinite(x);
    s1 += x;
    s2 += x * x;
    s4 += x * x * x * x;
    const int b = x < lo ? 0 : x >= -lo ? bins + 1 : 1 + static_cast<int>((x - lo) / width);
    ++count[static_cast<std::size_t>(b)];
    ++fine[static_cast<std::size_t>(std::abs(x) < 0.4 ? std::min(79, static_cast<int>((x + 0.4) / 0.01)) : 80)];
    beyond_r += std::abs(x) > Ziggurat::kR;
  }
  REQUIRE(nonfinite == 0);
  const double m1 = s1 / n, m2 = s2 / n, m4 = s4 / n;
  // Standard errors: sqrt(1/n), sqrt(2/n) for E x^2, sqrt(96/n) for E x^4 (E x^8 = 105).
  CHECK(std::abs(m1) < 5.0 * std::sqrt(1.0 / n));
  CHECK(std::abs(m2 - 1.0) < 5.0 * std::sqrt(2.0 / n));
  CHECK(std::abs(m4 - 3.0) < 5.0 * std::sqrt(96.0 / n));
  // Pearson's chi-square over the 34 bins (33 degrees of freedom: mean 33, sd 8.1; P(> 80) < 1e-5).
  double chi2 = 0.0;
  for (int b = 0; b < bins + 2; ++b) {
    const double a = b == 0 ? -INFINITY : lo + (b - 1) * width;
    const double c = b == bins + 1 ? INFINITY : lo + b * width;
    const double expected = n * (normalCdf(c) - normalCdf(a));
    const double d = static_cast<double>(count[static_cast<std::size_t>(b)]) - expected;
    chi2 += d * d / expected;
  }
  INFO("chi-square " << chi2);
  CHECK(chi2 < 80.0);
  // Finely near 0, where the top layers' wedges decide (a top layer accepted without its wedge
  // test moves 0.13 % of the mass there and passed the coarse bins above): 80 bins of width
  // 0.01 on [-0.4, 0.4] and the rest; 80 degrees of freedom, mean 80, sd 12.6, P(> 145) < 1e-6.
  double chi2_fine = 0.0;
  for (int b = 0; b <= 80; ++b) {
    const double a = -0.4 + 0.01 * b, c = a + 0.01;
    const double p = b < 80 ? normalCdf(c) - normalCdf(a) : 1.0 - (normalCdf(0.4) - normalCdf(-0.4));
    const double d = static_cast<double>(fine[static_cast<std::size_t>(b)]) - n * p;
    chi2_fine += d * d / (n * p);
  }
  INFO("fine chi-square " << chi2_fine);
  CHECK(chi2_fine < 145.0);
  // The tail sampler's share: P(|x| > R) = erfc(R / sqrt 2), about 2.6e-4 (about 1030 draws here).
  const double p = std::erfc(Ziggurat::kR / std::sqrt(2.0));
  CHECK(std::abs(static_cast<double>(beyond_r) - n * p) < 5.0 * std::sqrt(n * p));
}

TEST_CASE("normal() in the tail beyond R follows the normal's tail", "[rng]") {
  // Conditioned on |x| > R the excess |x| - R has mean E = phi(R) / Q(R) - R (Q the upper tail
  // probability); checked on the draws that land there.
  Rng rng(7);
  const double r = Ziggurat::kR;
  double sum = 0.0;
  long hits = 0;
  for (int k = 0; k < 40000000; ++k) {
    const double x = rng.normal();
    if (std::abs(x) > r) {
      sum += std::abs(x) - r;
      ++hits;
    }
  }
  const double q = 0.5 * std::erfc(r / std::sqrt(2.0));
  const double phi = std::exp(-0.5 * r * r) / std::sqrt(2.0 * std::acos(-1.0));
  const double mean = phi / q - r;  // about 0.24; the excess's sd is about the same
  REQUIRE(hits > 8000);
  CHECK(std::abs(sum / hits - mean) < 5.0 * mean / std::sqrt(static_cast<double>(hits)));
}

TEST_CASE("the same seed gives the same normals", "[rng]") {
  Rng a(42), b(42), c(43);
  bool differs = false;
  for (int k = 0; k < 1000; ++k) {
    const double x = a.normal();
    CHECK(x == b.normal());
    differs |= x != c.normal();
  }
  CHECK(differs);
}

// Without FMA contraction (which may fuse the wedge's y differently in the two): see
// tests/support/solver_checks.hpp.
#if !defined(__FMA__)
TEST_CASE("normal() gives the bits of the plain ziggurat reference", "[rng][kernels]") {
  // Seeds whose streams pass through the wedges and the tail many times.
  for (std::uint64_t seed : {1ULL, 7ULL, 20261215ULL}) {
    Rng a(seed), b(seed);
    int tail = 0;
    for (int k = 0; k < 200000; ++k) {
      const double x = a.normal(), y = arcik::kernels::normalReference(b);
      if (x != y) FAIL("draw " << k << " of seed " << seed << ": " << x << " != " << y);
      tail += std::abs(x) > Ziggurat::kR;
    }
    CHECK(tail > 0);  // the tail branch was exercised
    CHECK(a.next() == b.next());  // the same number of draws
  }
}
#endif
