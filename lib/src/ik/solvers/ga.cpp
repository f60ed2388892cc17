#include "arcik/ik/solvers/ga.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <utility>

#include "arcik/errors.hpp"
#include "arcik/ik/search.hpp"

namespace arcik {

void GaParams::validate() const {
  require(tournament_size >= 1, "GaParams::tournament_size", "must be >= 1 (1 = no selection pressure)");
  require(std::isfinite(crossover_probability) && crossover_probability >= 0.0 && crossover_probability <= 1.0,
          "GaParams::crossover_probability", "must be in [0, 1]");
  require(std::isfinite(sbx_variable_probability) && sbx_variable_probability >= 0.0 && sbx_variable_probability <= 1.0,
          "GaParams::sbx_variable_probability", "must be in [0, 1]");
  require(std::isfinite(eta_c) && eta_c >= 0.0 && eta_c <= 1000.0, "GaParams::eta_c", "must be in [0, 1000]");
  require(std::isfinite(mutation_probability) && mutation_probability >= 0.0 && mutation_probability <= 1.0,
          "GaParams::mutation_probability", "must be in [0, 1] (0 = 1/D)");
  require(std::isfinite(eta_m) && eta_m >= 0.0 && eta_m <= 1000.0, "GaParams::eta_m", "must be in [0, 1000]");
  require(elite_count >= 0, "GaParams::elite_count", "must be >= 0");
}

GaSolver::GaSolver(GaParams params) : params_(params) { params_.validate(); }

namespace {

// x^(eta + 1) and x^(1 / (eta + 1)) for x >= 0, the powers of SBX and polynomial mutation. For
// an integer eta + 1 (the defaults: 2 and 201) the power is taken by repeated squaring and the
// small roots by sqrt / cbrt: a few ulp from std::pow, about ten times cheaper (issue 5); any
// other eta goes to std::pow.
class EtaPower {
 public:
  explicit EtaPower(double eta)
      : e_(eta + 1.0), inv_(1.0 / (eta + 1.0)), n_(e_ == std::floor(e_) ? static_cast<int>(e_) : 0) {}
  double power(double x) const {
    if (n_ == 0) return std::pow(x, e_);
    double r = 1.0, b = x;
    for (int k = n_;;) {
      if (k & 1) r *= b;
      if ((k >>= 1) == 0) return r;
      b *= b;
    }
  }
  double root(double x) const {
    switch (n_) {
      case 1: return x;
      case 2: return std::sqrt(x);
      case 3: return std::cbrt(x);
      case 4: return std::sqrt(std::sqrt(x));
      default: return std::pow(x, inv_);
    }
  }

 private:
  double e_, inv_;
  int n_;  // eta + 1 when it is an integer (eta <= 1000 is validated), else 0
};

// SBX on one variable, bounded (Deb & Agrawal 1995; the bounded spread factors of Deb's NSGA-II
// code): children c1 <= c2 around parents y1 < y2 whose spread distribution is cut at the bounds.
// Deb's code, per child: beta = 1 + 2 (y1 - lb) / dy, alpha = 2 - beta^-(eta + 1), and
// betaq = (u alpha)^(1 / (eta + 1)) when u <= 1 / alpha, else (1 / (2 - u alpha))^(1 / (eta + 1)).
// The same values with two divisions per child instead of four (beta^-1 = dy / (dy + 2 (y1 - lb)),
// u <= 1 / alpha as u alpha <= 1 since alpha >= 1) and the case as a select, not a branch: u is
// random, so the branch was mispredicted about as often as taken (issue 5). Equal to Deb's
// expressions to rounding (tested against them).
inline double sbxSpread(double inv_beta, double u, const EtaPower& eta) {
  const double alpha = 2.0 - eta.power(inv_beta);
  const double ua = u * alpha;
  const double arg = ua <= 1.0 ? ua : 1.0 / (2.0 - ua);
  return eta.root(arg);
}

void sbxVariable(double y1, double y2, double lb, double ub, const EtaPower& eta, double u, double& c1, double& c2) {
  const double dy = y2 - y1;
  const double b1 = sbxSpread(dy / (dy + 2.0 * (y1 - lb)), u, eta);
  const double b2 = sbxSpread(dy / (dy + 2.0 * (ub - y2)), u, eta);
  c1 = 0.5 * ((y1 + y2) - b1 * dy);
  c2 = 0.5 * ((y1 + y2) + b2 * dy);
  // The bounded form keeps both in [lb, ub] up to rounding.
  c1 = std::clamp(c1, lb, ub);
  c2 = std::clamp(c2, lb, ub);
}

// Polynomial mutation of one variable, bounded (Deb & Goyal 1996; Deb's NSGA-II code):
//   u < 0.5:  dq = (2u + (1 - 2u) (1 - (y - lb) / range)^(eta + 1))^(1 / (eta + 1)) - 1
//   else:     dq = 1 - (2(1 - u) + 2(u - 0.5) (1 - (ub - y) / range)^(eta + 1))^(1 / (eta + 1))
// Both cases have the same shape, so they are one computation on selected operands (u is
// random: a branch on it was mispredicted half the time), with 1 / range given.
double polynomialMutation(double y, double lb, double ub, double inv_range, const EtaPower& eta, double u) {
  const bool low = u < 0.5;
  const double xy = 1.0 - (low ? y - lb : ub - y) * inv_range;
  const double a = low ? 2.0 * u : 2.0 * (1.0 - u);
  const double b = low ? 1.0 - 2.0 * u : 2.0 * (u - 0.5);
  const double r = eta.root(a + b * eta.power(xy));
  const double dq = low ? r - 1.0 : 1.0 - r;
  return std::clamp(y + dq * (ub - lb), lb, ub);
}

}  // namespace

namespace detail {

// Exposed for the tests (the reference formulas as oracle).
void sbxVariable(double y1, double y2, double lb, double ub, double eta_c, double u, double& c1, double& c2) {
  const EtaPower eta(eta_c);
  sbxVariable(y1, y2, lb, ub, eta, u, c1, c2);
}

double polynomialMutation(double y, double lb, double ub, double eta_m, double u) {
  return polynomialMutation(y, lb, ub, 1.0 / (ub - lb), EtaPower(eta_m), u);
}

}  // namespace detail

void GaSolver::search(detail::Search& s) const {
  const int n = s.populationSize(), d = s.dim();
  require(params_.elite_count < n, "GaParams::elite_count",
          "must be < SolveOptions::population (" + std::to_string(n) + ")");
  require(params_.tournament_size <= n, "GaParams::tournament_size",
          "must be <= SolveOptions::population (" + std::to_string(n) + ")");
  auto& rng = s.rng();
  const Eigen::VectorXd &lb = s.lower(), &ub = s.upper();
  const double pm = params_.mutation_probability > 0.0 ? params_.mutation_probability : 1.0 / d;
  const int k = params_.tournament_size, elites = params_.elite_count;
  const EtaPower eta_c(params_.eta_c), eta_m(params_.eta_m);

  Eigen::MatrixXd pop, next(d, n);
  Eigen::VectorXd fit, next_fit(n);
  s.initPopulation(pop, fit, n);
  Eigen::VectorXi order(n), pool = Eigen::VectorXi::LinSpaced(n, 0, n - 1);
  Eigen::VectorXd c1(d), c2(d);

  // k distinct individuals by a partial Fisher-Yates shuffle of `pool`; the fittest wins.
  auto tournament = [&]() {
    for (int i = 0; i < k; ++i) std::swap(pool[i], pool[i + rng.index(n - i)]);
    int winner = pool[0];
    for (int i = 1; i < k; ++i)
      if (fit[pool[i]] < fit[winner]) winner = pool[i];
    return winner;
  };
  const Eigen::VectorXd inv_range = s.range().cwiseInverse();
  auto mutate = [&](Eigen::VectorXd& c) {
    for (int j = 0; j < d; ++j)
      if (rng.uniform() < pm && ub[j] > lb[j])
        c[j] = polynomialMutation(c[j], lb[j], ub[j], inv_range[j], eta_m, rng.uniform());
  };
  // With the default probability 1 every variable is crossed: no draw is spent deciding it.
  const double px = params_.sbx_variable_probability;
  const bool every_variable = px >= 1.0;

  while (s.nextIteration()) {
    // Elitism: the best survive unchanged; ties broken by index so the order is deterministic.
    std::iota(order.data(), order.data() + n, 0);
    std::partial_sort(order.data(), order.data() + elites, order.data() + n,
                      [&](int a, int b) { return fit[a] < fit[b] || (fit[a] == fit[b] && a < b); });
    for (int e = 0; e < elites; ++e) {
      next.col(e) = pop.col(order[e]);
      next_fit[e] = fit[order[e]];
    }
    for (int i = elites; i < n; i += 2) {
      const int p1 = tournament(), p2 = tournament();
      c1 = pop.col(p1);
      c2 = pop.col(p2);
      if (rng.uniform() < params_.crossover_probability) {
        for (int j = 0; j < d; ++j) {
          // Equal genes cannot spread (Deb's code skips them).
          if ((!every_variable && rng.uniform() >= px) || std::abs(c1[j] - c2[j]) <= 1e-14) continue;
          const double y1 = std::min(c1[j], c2[j]), y2 = std::max(c1[j], c2[j]);
          double a, b;
          sbxVariable(y1, y2, lb[j], ub[j], eta_c, rng.uniform(), a, b);
          // Which child gets which value: a fair coin, as a select (a branch on it mispredicts).
          const bool flip = rng.uniform() < 0.5;
          c1[j] = flip ? b : a;
          c2[j] = flip ? a : b;
        }
      }
      mutate(c1);
      mutate(c2);
      // With an odd number of children the second of the last pair is dropped, unevaluated.
      next.col(i) = c1;
      if (i + 1 < n) next.col(i + 1) = c2;
    }
    // Breeding reads only the parents' fitness, so the children are evaluated as one batch.
    if (n > elites) s.evaluateBatch(next.rightCols(n - elites), next_fit.tail(n - elites));
    pop.swap(next);
    fit.swap(next_fit);
  }
}

}  // namespace arcik
