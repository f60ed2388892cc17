#include "arcik/ik/rng.hpp"

namespace arcik::detail {

const Rng::Ziggurat& Rng::ziggurat() {
  // Computed once (thread-safe initialisation of a local static) from R and V: each layer's top
  // x[i+1] = f^-1(f(x[i]) + V / x[i]), so that its box has area V. With Marsaglia & Tsang's R and
  // V for 256 layers the recursion closes at the peak: the top layer's box has area V to 1e-9.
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

double Rng::normalTail(bool negative) {
  const double r = Ziggurat::kR;
  double a, b;
  do {
    // 1 - uniform() is in (0, 1]: no log of 0.
    a = -std::log(1.0 - uniform()) / r;
    b = -std::log(1.0 - uniform());
  } while (b + b < a * a);
  return negative ? -(r + a) : r + a;
}

}  // namespace arcik::detail
