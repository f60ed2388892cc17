#pragma once
// The ziggurat of Rng::normal (internal): Marsaglia & Tsang (2000), "The ziggurat method for
// generating random variables", J. Stat. Softw. 5(8), with 256 layers.

#include <cstdint>

#include "arcik/ik/rng.hpp"

namespace arcik::kernels {

// The layers (tests check them): x[0] = V / f(R) the width of the base layer (box [0, R] x
// [0, f(R)] plus the tail), x[1] = R, and layer i >= 1 the box [0, x[i]] x [f(x[i]), f(x[i+1])],
// all of area V, with f(x) = exp(-x^2 / 2), f[i] = f(x[i]) and x[256] = 0.
struct Ziggurat {
  static constexpr int kLayers = 256;
  static constexpr double kR = 3.6541528853610088;
  static constexpr double kV = 0.00492867323399;
  double x[kLayers + 1];
  double f[kLayers + 1];
};
// Computed once (thread-safe initialisation of a local static).
const Ziggurat& ziggurat();

// The plain reference of Rng::normal: Marsaglia & Tsang's algorithm as their paper states it,
// a layer i and a uniform u in [-1, 1) from one draw, then the box, the base layer's tail
// (Marsaglia 1964) and the wedge tested in turn. Rng::normal must give its bits.
double normalReference(Rng& rng);

}  // namespace arcik::kernels
