#include "arcik/ik/rng.hpp"

#include "ik/kernels/ziggurat.hpp"

namespace arcik {

const double* Rng::zigguratX() { return kernels::ziggurat().x; }
const double* Rng::zigguratF() { return kernels::ziggurat().f; }

double Rng::normalTail(bool negative) {
  // Beyond R, from the base layer: R + a with a = -log(U1) / R, kept when -2 log(U2) >= a^2.
  const double r = kernels::Ziggurat::kR;
  double a, b;
  do {
    // 1 - uniform() is in (0, 1]: no log of 0.
    a = -std::log(1.0 - uniform()) / r;
    b = -std::log(1.0 - uniform());
  } while (b + b < a * a);
  return negative ? -(r + a) : r + a;
}

namespace kernels {

const Ziggurat& ziggurat() {
  // From R and V: each layer's top x[i+1] = f^-1(f(x[i]) + V / x[i]), so that its box has area
  // V. With Marsaglia & Tsang's R and V for 256 layers the recursion closes at the peak: the top
  // layer's box has area V to 1e-9.
  static const Ziggurat table = [] {
    Ziggurat z{};
    const double r = Ziggurat::kR, v = Ziggurat::kV;
    z.x[0] = v / std::exp(-0.5 * r * r);
    z.x[1] = r;
    for (int i = 1; i < Ziggurat::kLayers - 1; ++i)
      z.x[i + 1] = std::sqrt(-2.0 * std::log(v / z.x[i] + std::exp(-0.5 * z.x[i] * z.x[i])));
    z.x[Ziggurat::kLayers] = 0.0;
    for (int i = 0; i <= Ziggurat::kLayers; ++i) z.f[i] = std::exp(-0.5 * z.x[i] * z.x[i]);
    return z;
  }();
  return table;
}

double normalReference(Rng& rng) {
  const Ziggurat& z = ziggurat();
  for (;;) {
    const std::uint64_t w = rng.next();
    const int i = static_cast<int>(w % Ziggurat::kLayers);
    const double u = static_cast<double>(static_cast<std::int64_t>(w) / 2048) * 0x1.0p-52;
    // The signed division rounds towards zero where the shift rounds down: they differ for
    // negative w with low bits set, so take the floor explicitly.
    const double uf = static_cast<std::int64_t>(w) < 0 && (w & 2047u) != 0 ? u - 0x1.0p-52 : u;
    const double x = uf * z.x[i];
    if (std::abs(x) < z.x[i + 1]) return x;
    if (i == 0) {
      const double r = Ziggurat::kR;
      double a, b;
      do {
        a = -std::log(1.0 - rng.uniform()) / r;
        b = -std::log(1.0 - rng.uniform());
      } while (b + b < a * a);
      return uf < 0.0 ? -(r + a) : r + a;
    }
    const double y = z.f[i] + rng.uniform() * (z.f[i + 1] - z.f[i]);
    if (y < std::exp(-0.5 * x * x)) return x;
  }
}

}  // namespace kernels
}  // namespace arcik
