#pragma once
// The per-agent moves of BA and PSO on pairs of dimensions at once (SSE2 lanes, internal), each
// beside its plain scalar reference; tests/ik/test_kernels.cpp holds them equal bit for bit.
// Random cases are selects, not branches: whether a bat walks, whether a move leaves the box is
// random, so branches on them are mispredicted often; both arms are computed and the chosen
// values are the branches' ones.

#include <algorithm>

#include "ik/kernels/fast_math.hpp"

namespace arcik::kernels {

namespace lanes {

template <class D>
ARCIK_INLINE void batLanes(int j, double f, double step, bool walk, const double* xi, const double* vi,
                           const double* ei, const double* best, const double* lo, const double* hi,
                           const double* range, double* ci, double* vn) {
  using namespace arcik::detail;
  const D xj = loadLanes<D>(xi + j), bj = loadLanes<D>(best + j), loj = loadLanes<D>(lo + j), hij = loadLanes<D>(hi + j);
  const D vj = loadLanes<D>(vi + j) + (xj - bj) * f;
  const D c = xj + vj;
  storeLanes(vn + j, blend((c < loj) | (c > hij), D{}, vj));
  const D walked = bj + loadLanes<D>(ei + j) * step * loadLanes<D>(range + j);
  const D chosen = blend((D{} + static_cast<double>(walk)) != 0.0, walked, c);
  storeLanes(ci + j, minOf(maxOf(chosen, loj), hij));
}

template <class D>
ARCIK_INLINE void psoLanes(int j, double w, const double* x, const double* v, const double* pb, const double* g,
                           const double* a, const double* b, const double* vmax, const double* lo, const double* hi,
                           double* xn, double* vn) {
  using namespace arcik::detail;
  const D xj = loadLanes<D>(x + j), vm = loadLanes<D>(vmax + j);
  D vj = w * loadLanes<D>(v + j) + loadLanes<D>(a + j) * (loadLanes<D>(pb + j) - xj) +
         loadLanes<D>(b + j) * (loadLanes<D>(g + j) - xj);
  vj = minOf(maxOf(vj, D{} - vm), vm);
  const D free = xj + vj;
  const D clamped = minOf(maxOf(free, loadLanes<D>(lo + j)), loadLanes<D>(hi + j));
  storeLanes(vn + j, blend(clamped == free, vj, D{}));
  storeLanes(xn + j, clamped);
}

}  // namespace lanes

// Bat i's move in d dimensions (Yang 2010, Eq. 3-5): the flight v' = v + (x - x*) f, c = x + v'
// or, when the bat walks, c = x* + eps step range; c clamped into the box (Yang's simplebounds)
// and v' dropped in every dimension where the flight left the box (absorbing walls).
ARCIK_INLINE void batMove(int d, double f, double step, bool walk, const double* x, const double* v,
                          const double* eps, const double* best, const double* lo, const double* hi,
                          const double* range, double* c, double* v_new) {
  int j = 0;
  for (; j + 2 <= d; j += 2) lanes::batLanes<detail::Double2>(j, f, step, walk, x, v, eps, best, lo, hi, range, c, v_new);
  if (j < d) lanes::batLanes<double>(j, f, step, walk, x, v, eps, best, lo, hi, range, c, v_new);
}

inline void batMoveReference(int d, double f, double step, bool walk, const double* x, const double* v,
                             const double* eps, const double* best, const double* lo, const double* hi,
                             const double* range, double* c, double* v_new) {
  for (int j = 0; j < d; ++j) {
    const double vj = v[j] + (x[j] - best[j]) * f;
    const double flown = x[j] + vj;
    v_new[j] = flown < lo[j] || flown > hi[j] ? 0.0 : vj;
    const double chosen = walk ? best[j] + eps[j] * step * range[j] : flown;
    c[j] = std::min(std::max(chosen, lo[j]), hi[j]);
  }
}

// Particle i's move in d dimensions (Kennedy & Eberhart 1995, Eq. 9-10 of the paper, with Shi &
// Eberhart's inertia w): v' = w v + a (p - x) + b (g - x) with a = c1 r1, b = c2 r2 per
// dimension, |v'| <= vmax, x' = x + v' clamped into the box, v' dropped where x' was clamped.
ARCIK_INLINE void psoMove(int d, double w, const double* x, const double* v, const double* p, const double* g,
                          const double* a, const double* b, const double* vmax, const double* lo, const double* hi,
                          double* x_new, double* v_new) {
  int j = 0;
  for (; j + 2 <= d; j += 2) lanes::psoLanes<detail::Double2>(j, w, x, v, p, g, a, b, vmax, lo, hi, x_new, v_new);
  if (j < d) lanes::psoLanes<double>(j, w, x, v, p, g, a, b, vmax, lo, hi, x_new, v_new);
}

inline void psoMoveReference(int d, double w, const double* x, const double* v, const double* p, const double* g,
                             const double* a, const double* b, const double* vmax, const double* lo,
                             const double* hi, double* x_new, double* v_new) {
  for (int j = 0; j < d; ++j) {
    double vj = w * v[j] + a[j] * (p[j] - x[j]) + b[j] * (g[j] - x[j]);
    vj = std::min(std::max(vj, 0.0 - vmax[j]), vmax[j]);
    const double free = x[j] + vj;
    const double clamped = std::min(std::max(free, lo[j]), hi[j]);
    v_new[j] = clamped == free ? vj : 0.0;
    x_new[j] = clamped;
  }
}

}  // namespace arcik::kernels
