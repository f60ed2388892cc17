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
void sbxVariable(double y1, double y2, double lb, double ub, const EtaPower& eta, double u, double& c1, double& c2) {
  auto betaq = [&](double beta) {
    const double alpha = 2.0 - 1.0 / eta.power(beta);  // 2 - beta^-(eta + 1)
    return u <= 1.0 / alpha ? eta.root(u * alpha) : eta.root(1.0 / (2.0 - u * alpha));
  };
  const double dy = y2 - y1;
  c1 = 0.5 * ((y1 + y2) - betaq(1.0 + 2.0 * (y1 - lb) / dy) * dy);
  c2 = 0.5 * ((y1 + y2) + betaq(1.0 + 2.0 * (ub - y2) / dy) * dy);
  // The bounded form keeps both in [lb, ub] up to rounding.
  c1 = std::clamp(c1, lb, ub);
  c2 = std::clamp(c2, lb, ub);
}

// Polynomial mutation of one variable, bounded (Deb & Goyal 1996; Deb's NSGA-II code).
double polynomialMutation(double y, double lb, double ub, const EtaPower& eta, double u) {
  const double range = ub - lb;
  double dq;
  if (u < 0.5) {
    const double xy = 1.0 - (y - lb) / range;
    dq = eta.root(2.0 * u + (1.0 - 2.0 * u) * eta.power(xy)) - 1.0;
  } else {
    const double xy = 1.0 - (ub - y) / range;
    dq = 1.0 - eta.root(2.0 * (1.0 - u) + 2.0 * (u - 0.5) * eta.power(xy));
  }
  return std::clamp(y + dq * range, lb, ub);
}

}  // namespace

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
  auto mutate = [&](Eigen::VectorXd& c) {
    for (int j = 0; j < d; ++j)
      if (rng.uniform() < pm && ub[j] > lb[j]) c[j] = polynomialMutation(c[j], lb[j], ub[j], eta_m, rng.uniform());
  };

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
          if (rng.uniform() >= params_.sbx_variable_probability || std::abs(c1[j] - c2[j]) <= 1e-14) continue;
          double y1 = c1[j], y2 = c2[j], a, b;
          if (y1 > y2) std::swap(y1, y2);
          sbxVariable(y1, y2, lb[j], ub[j], eta_c, rng.uniform(), a, b);
          if (rng.uniform() < 0.5) std::swap(a, b);
          c1[j] = a;
          c2[j] = b;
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
