#include "arcik/ik/solvers/ga.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include "arcik/errors.hpp"
#include "arcik/ik/search.hpp"
#include "ik/kernels/fast_math.hpp"

// The 4-lane kernels are always inlined into the AVX2 clone (see fast_math.hpp), so GCC's note
// on the ABI of 32-byte vectors in a baseline build does not apply.
#pragma GCC diagnostic ignored "-Wpsabi"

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

using detail::blend;

// x^(eta + 1) and x^(1 / (eta + 1)) for x in [0, 1], the powers of SBX and polynomial mutation,
// on scalars or lanes. For an integer eta + 1 (the defaults: 2 and 201) the power is taken by
// repeated squaring; the small roots are sqrt / cbrt, and roots of index 5 or more (eta_m's 201)
// e^(log x / (eta + 1)) by fast_math's kernels, within 1e-13 relative of std::pow and, on lanes,
// a fraction of its cost (issue 5). Other exponents go to std::pow lane by lane.
class EtaPower {
 public:
  explicit EtaPower(double eta)
      : e_(eta + 1.0), inv_(1.0 / (eta + 1.0)), n_(e_ == std::floor(e_) ? static_cast<int>(e_) : 0) {}
  template <class D>
  ARCIK_INLINE D power(D x) const {
    if (n_ == 0) return detail::lanewise(x, [e = e_](double v) { return std::pow(v, e); });
    D r = D{} + 1.0, b = x;
    for (int k = n_;;) {
      if (k & 1) r *= b;
      if ((k >>= 1) == 0) return r;
      b *= b;
    }
  }
  template <class D>
  ARCIK_INLINE D root(D x) const {
    switch (n_) {
      case 1: return x;
      case 2: return sqrtOf(x);
      case 3: return detail::lanewise(x, [](double v) { return std::cbrt(v); });
      case 4: return sqrtOf(sqrtOf(x));
      default:
        if (e_ >= 5.0) return detail::smallRootKernel(x, inv_);
        return detail::lanewise(x, [p = inv_](double v) { return std::pow(v, p); });
    }
  }

 private:
  template <class D>
  ARCIK_INLINE static D sqrtOf(D x) { return detail::lanewise(x, [](double v) { return std::sqrt(v); }); }
  double e_, inv_;
  int n_;  // eta + 1 when it is an integer (eta <= 1000 is validated), else 0
};

// SBX's spread factor for one child (Deb & Agrawal 1995; the bounded form of Deb's NSGA-II code).
// Deb's code, per child: beta = 1 + 2 (y1 - lb) / dy, alpha = 2 - beta^-(eta + 1), and
// betaq = (u alpha)^(1 / (eta + 1)) when u <= 1 / alpha, else (1 / (2 - u alpha))^(1 / (eta + 1)).
// The same values with two divisions per child instead of four (beta^-1 = dy / (dy + 2 (y1 - lb)),
// u <= 1 / alpha as u alpha <= 1 since alpha >= 1) and the case as a select, not a branch: u is
// random, so the branch was mispredicted about as often as taken (issue 5). Equal to Deb's
// expressions to rounding (tested against them).
template <class D>
ARCIK_INLINE D sbxSpread(D inv_beta, D u, const EtaPower& eta) {
  const D alpha = 2.0 - eta.power(inv_beta);
  const D ua = u * alpha;
  return eta.root(blend(ua <= 1.0, ua, 1.0 / (2.0 - ua)));
}

// SBX on one variable of parents ya, yb: children lo <= hi around y1 = min, y2 = max, whose
// spread distribution is cut at the bounds, so both lie in [lb, ub] (clamped against rounding).
template <class D>
ARCIK_INLINE void sbxLanes(D ya, D yb, D lb, D ub, D u, const EtaPower& eta, D& lo, D& hi) {
  const D y1 = detail::minOf(ya, yb), y2 = detail::maxOf(ya, yb);
  const D dy = y2 - y1;
  const D b1 = sbxSpread(dy / (dy + 2.0 * (y1 - lb)), u, eta);
  const D b2 = sbxSpread(dy / (dy + 2.0 * (ub - y2)), u, eta);
  lo = detail::clampOf(0.5 * ((y1 + y2) - b1 * dy), lb, ub);
  hi = detail::clampOf(0.5 * ((y1 + y2) + b2 * dy), lb, ub);
}

// Polynomial mutation of one variable, bounded (Deb & Goyal 1996; Deb's NSGA-II code):
//   u < 0.5:  dq = (2u + (1 - 2u) (1 - (y - lb) / range)^(eta + 1))^(1 / (eta + 1)) - 1
//   else:     dq = 1 - (2(1 - u) + 2(u - 0.5) (1 - (ub - y) / range)^(eta + 1))^(1 / (eta + 1))
// Both cases have the same shape, so they are one computation on selected operands (u is
// random: a branch on it was mispredicted half the time), with 1 / range given.
template <class D>
ARCIK_INLINE D mutationLanes(D y, D lb, D ub, D inv_range, D u, const EtaPower& eta) {
  const auto low = u < 0.5;
  // At 0 for y on the far bound; not below it: with FMA contraction (ARCIK_NATIVE builds) the
  // product with 1 / range is not rounded first, 1 - it can come out -1e-17, and a fractional
  // power of that is NaN (the test of Deb's formulas caught it).
  const D xy = detail::maxOf(1.0 - blend(low, y - lb, ub - y) * inv_range, D{});
  const D a = blend(low, 2.0 * u, 2.0 * (1.0 - u));
  const D b = blend(low, 1.0 - 2.0 * u, 2.0 * (u - 0.5));
  const D r = eta.root(a + b * eta.power(xy));
  return detail::clampOf(y + blend(low, r - 1.0, 1.0 - r) * (ub - lb), lb, ub);
}

// One generation's breeding after selection: pair k's parents, draws and children, variable j of
// the pair at k * d + j in the draw arrays. Every (pair, variable) is independent of the others,
// so the operators run on lanes of variables: SBX where `crossed` is nonzero and the parents
// differ by more than 1e-14 (Deb's code skips equal genes), the children swapped where `coin` is
// nonzero, then the polynomial mutation of each child's variable whose draw v is below p_m, with
// u = v / p_m (given v < p_m, uniform in [0, 1): one draw decides and drives the mutation).
struct GaBreeding {
  int d = 0, pairs = 0;
  const double *lb = nullptr, *ub = nullptr, *inv_range = nullptr;
  double pm = 0.0, inv_pm = 0.0;
  const EtaPower* eta_c = nullptr;
  const EtaPower* eta_m = nullptr;
  const double* const* parent1 = nullptr;  // pair k's parents, d values each
  const double* const* parent2 = nullptr;
  double* const* child1 = nullptr;  // pair k's children
  double* const* child2 = nullptr;
  const double *sbx_u = nullptr, *crossed = nullptr, *coin = nullptr, *v1 = nullptr, *v2 = nullptr;
  // A child's variable drawn for mutation: where it is, its draw, its index. Room for every
  // variable of every child (each entry is written at the count so far, then kept or not).
  struct Mutation {
    double* value;
    double v;
    int j;
  };
  Mutation* todo = nullptr;
};

// The crossover of pair k's variables j.. on lanes of D; the children's variables drawn for a
// mutation are listed in g.todo for mutateLanes (breedAll runs both).
template <class D>
ARCIK_INLINE void crossLanes(const GaBreeding& g, int k, int j, int& todo) {
  using detail::loadLanes;
  constexpr int kLanes = static_cast<int>(sizeof(D) / sizeof(double));
  const std::ptrdiff_t at = static_cast<std::ptrdiff_t>(k) * g.d + j;
  const D ya = loadLanes<D>(g.parent1[k] + j), yb = loadLanes<D>(g.parent2[k] + j);
  const D lb = loadLanes<D>(g.lb + j), ub = loadLanes<D>(g.ub + j);
  D lo, hi;
  sbxLanes(ya, yb, lb, ub, loadLanes<D>(g.sbx_u + at), *g.eta_c, lo, hi);
  const auto cross = (loadLanes<D>(g.crossed + at) != 0.0) & (detail::absolute(ya - yb) > 1e-14);
  const auto flip = loadLanes<D>(g.coin + at) != 0.0;
  detail::storeLanes(g.child1[k] + j, blend(cross, blend(flip, hi, lo), ya));
  detail::storeLanes(g.child2[k] + j, blend(cross, blend(flip, lo, hi), yb));
  // Branchless: every variable is written to the list, the count advances for those drawn.
  for (int l = 0; l < kLanes; ++l) {
    const int jl = j + l;
    const bool free = g.lb[jl] < g.ub[jl];
    g.todo[todo] = {g.child1[k] + jl, g.v1[at + l], jl};
    todo += (g.v1[at + l] < g.pm) & free;
    g.todo[todo] = {g.child2[k] + jl, g.v2[at + l], jl};
    todo += (g.v2[at + l] < g.pm) & free;
  }
}

// The polynomial mutation of the listed variables first .. first + kLanes - 1, packed on lanes:
// about half of the variables are drawn for it (p_m = 0.5), and its powers (a log and an exp
// per variable) were most of a generation's breeding when computed on every lane and blended.
template <class D>
ARCIK_INLINE void mutateLanes(const GaBreeding& g, int first) {
  constexpr int kLanes = static_cast<int>(sizeof(D) / sizeof(double));
  using detail::loadLanes;
  double y[kLanes], lb[kLanes], ub[kLanes], ir[kLanes], u[kLanes], r[kLanes];
  for (int l = 0; l < kLanes; ++l) {
    const GaBreeding::Mutation& m = g.todo[first + l];
    y[l] = *m.value;
    lb[l] = g.lb[m.j];
    ub[l] = g.ub[m.j];
    ir[l] = g.inv_range[m.j];
    u[l] = m.v * g.inv_pm;
  }
  detail::storeLanes(r, mutationLanes(loadLanes<D>(y), loadLanes<D>(lb), loadLanes<D>(ub), loadLanes<D>(ir),
                                      loadLanes<D>(u), *g.eta_m));
  for (int l = 0; l < kLanes; ++l) *g.todo[first + l].value = r[l];
}

// Lanes of D, the rest one at a time: the same IEEE operations either way (no FMA contraction
// in the portable build), so every lane width gives the same children bit for bit.
template <class D>
ARCIK_INLINE void breedAll(const GaBreeding& g) {
  constexpr int kLanes = static_cast<int>(sizeof(D) / sizeof(double));
  int todo = 0;
  for (int k = 0; k < g.pairs; ++k) {
    int j = 0;
    for (; j + kLanes <= g.d; j += kLanes) crossLanes<D>(g, k, j, todo);
    for (; j < g.d; ++j) crossLanes<double>(g, k, j, todo);
  }
  int first = 0;
  for (; first + kLanes <= todo; first += kLanes) mutateLanes<D>(g, first);
  for (; first < todo; ++first) mutateLanes<double>(g, first);
}

#if defined(__GNUC__) && defined(__x86_64__) && !defined(__AVX__)
// The portable build carries an AVX2 clone, chosen at run time as the batched FK's is.
__attribute__((target("avx2"))) void breedAvx2(const GaBreeding& g) { breedAll<detail::Double4>(g); }
#define ARCIK_GA_AVX2_CLONE 1
#endif

void breed(const GaBreeding& g, int lanes) {
  switch (lanes) {
    case 1: breedAll<double>(g); return;
    case 2: breedAll<detail::Double2>(g); return;
    case 4:
#if defined(__AVX__)
      breedAll<detail::Double4>(g);
      return;
#elif defined(ARCIK_GA_AVX2_CLONE)
      if (__builtin_cpu_supports("avx2")) {
        breedAvx2(g);
        return;
      }
#endif
      throw ParameterError("lanes", "4 lanes need an x86-64 CPU with AVX2 (see detail::gaWidestLanes)");
    default: throw ParameterError("lanes", "must be 1, 2 or 4");
  }
}

// One generation's breeding storage, sized once per solve: the draws, the parents' and children's
// columns, and the GaBreeding view of them the kernel reads.
struct BreedingBuffers {
  BreedingBuffers(int d, int pairs, double pm, const double* lb, const double* ub, const double* inv_range,
                  const EtaPower& eta_c, const EtaPower& eta_m)
      : sbx_u(cells(d, pairs)), crossed(sbx_u.size()), coin(sbx_u.size()), v1(sbx_u.size()), v2(sbx_u.size()),
        parent1(pairs), parent2(pairs), child1(pairs), child2(pairs), todo(2 * sbx_u.size()) {
    view.d = d;
    view.pairs = pairs;
    view.lb = lb;
    view.ub = ub;
    view.inv_range = inv_range;
    view.pm = pm;
    view.inv_pm = 1.0 / pm;
    view.eta_c = &eta_c;
    view.eta_m = &eta_m;
    view.parent1 = parent1.data();
    view.parent2 = parent2.data();
    view.child1 = child1.data();
    view.child2 = child2.data();
    view.sbx_u = sbx_u.data();
    view.crossed = crossed.data();
    view.coin = coin.data();
    view.v1 = v1.data();
    view.v2 = v2.data();
    view.todo = todo.data();
  }
  BreedingBuffers(const BreedingBuffers&) = delete;  // the view points into this object
  BreedingBuffers& operator=(const BreedingBuffers&) = delete;
  static std::size_t cells(int d, int pairs) { return static_cast<std::size_t>(pairs) * static_cast<std::size_t>(d); }

  std::vector<double> sbx_u, crossed, coin, v1, v2;
  std::vector<const double*> parent1, parent2;
  std::vector<double*> child1, child2;
  std::vector<GaBreeding::Mutation> todo;
  GaBreeding view;
};

}  // namespace

namespace detail {

int gaWidestLanes() {
#if defined(__AVX__)
  return 4;
#elif defined(ARCIK_GA_AVX2_CLONE)
  static const int lanes = __builtin_cpu_supports("avx2") ? 4 : 2;
  return lanes;
#else
  return 2;
#endif
}

void gaBreed(const GaParams& params, const Eigen::VectorXd& lb, const Eigen::VectorXd& ub,
             const Eigen::MatrixXd& parents1, const Eigen::MatrixXd& parents2, const Eigen::MatrixXd& sbx_u,
             const Eigen::MatrixXd& crossed, const Eigen::MatrixXd& coin, const Eigen::MatrixXd& v1,
             const Eigen::MatrixXd& v2, Eigen::MatrixXd& children1, Eigen::MatrixXd& children2, int lanes) {
  params.validate();
  const int d = static_cast<int>(lb.size()), pairs = static_cast<int>(parents1.cols());
  if (ub.size() != d) throw ParameterError("gaBreed", "lb and ub must have the same size");
  for (const Eigen::MatrixXd* m : {&parents1, &parents2, &sbx_u, &crossed, &coin, &v1, &v2})
    if (m->rows() != d || m->cols() != pairs) throw ParameterError("gaBreed", "every matrix must be dim x pairs");
  const EtaPower eta_c(params.eta_c), eta_m(params.eta_m);
  const Eigen::VectorXd inv_range = (ub - lb).cwiseInverse();
  const double pm = params.mutation_probability > 0.0 ? params.mutation_probability : 1.0 / d;
  BreedingBuffers b(d, pairs, pm, lb.data(), ub.data(), inv_range.data(), eta_c, eta_m);
  auto copy = [](const Eigen::MatrixXd& from, std::vector<double>& to) { std::copy_n(from.data(), from.size(), to.data()); };
  copy(sbx_u, b.sbx_u);
  copy(crossed, b.crossed);
  copy(coin, b.coin);
  copy(v1, b.v1);
  copy(v2, b.v2);
  children1.resize(d, pairs);
  children2.resize(d, pairs);
  for (int k = 0; k < pairs; ++k) {
    b.parent1[k] = parents1.col(k).data();
    b.parent2[k] = parents2.col(k).data();
    b.child1[k] = children1.col(k).data();
    b.child2[k] = children2.col(k).data();
  }
  breed(b.view, lanes);
}

// Exposed for the tests (the reference formulas as oracle).
void sbxVariable(double y1, double y2, double lb, double ub, double eta_c, double u, double& c1, double& c2) {
  sbxLanes(y1, y2, lb, ub, u, EtaPower(eta_c), c1, c2);
}

double polynomialMutation(double y, double lb, double ub, double eta_m, double u) {
  return mutationLanes(y, lb, ub, 1.0 / (ub - lb), u, EtaPower(eta_m));
}

}  // namespace detail

void GaSolver::search(detail::Search& s) const {
  const int n = s.populationSize(), d = s.dim();
  require(params_.elite_count < n, "GaParams::elite_count",
          "must be < SolveOptions::population (" + std::to_string(n) + ")");
  require(params_.tournament_size <= n, "GaParams::tournament_size",
          "must be <= SolveOptions::population (" + std::to_string(n) + ")");
  auto& rng = s.rng();
  const double pm = params_.mutation_probability > 0.0 ? params_.mutation_probability : 1.0 / d;
  const int k = params_.tournament_size, elites = params_.elite_count;
  const EtaPower eta_c(params_.eta_c), eta_m(params_.eta_m);

  Eigen::MatrixXd pop, next(d, n);
  Eigen::VectorXd fit, next_fit(n);
  s.initPopulation(pop, fit, n);
  Eigen::VectorXi order(n), pool = Eigen::VectorXi::LinSpaced(n, 0, n - 1);

  // k distinct individuals by a partial Fisher-Yates shuffle of `pool`; the fittest wins.
  auto tournament = [&]() {
    for (int i = 0; i < k; ++i) std::swap(pool[i], pool[i + rng.index(n - i)]);
    int winner = pool[0];
    for (int i = 1; i < k; ++i)
      if (fit[pool[i]] < fit[winner]) winner = pool[i];
    return winner;
  };
  const Eigen::VectorXd inv_range = s.range().cwiseInverse();
  // With the default probability 1 every variable is crossed: no draw is spent deciding it.
  const double px = params_.sbx_variable_probability;
  const bool every_variable = px >= 1.0;

  // A generation's pairs, their draws and their children (the second child of an odd last
  // pair goes to `spare`, unevaluated).
  const int pairs = (n - elites + 1) / 2;
  std::vector<double> spare(d);
  BreedingBuffers breeding(d, pairs, pm, s.lower().data(), s.upper().data(), inv_range.data(), eta_c, eta_m);
  auto pointChildren = [&] {  // at `next`, whose storage the generations swap
    for (int p = 0; p < pairs; ++p) {
      const int i = elites + 2 * p;
      breeding.child1[p] = next.col(i).data();
      breeding.child2[p] = i + 1 < n ? next.col(i + 1).data() : spare.data();
    }
  };
  pointChildren();
  const int lanes = detail::gaWidestLanes();

  while (s.nextIteration()) {
    // Elitism: the best survive unchanged; ties broken by index so the order is deterministic.
    std::iota(order.data(), order.data() + n, 0);
    std::partial_sort(order.data(), order.data() + elites, order.data() + n,
                      [&](int a, int b) { return fit[a] < fit[b] || (fit[a] == fit[b] && a < b); });
    for (int e = 0; e < elites; ++e) {
      next.col(e) = pop.col(order[e]);
      next_fit[e] = fit[order[e]];
    }
    // Selection and every draw, pair by pair, in a fixed order; then the operators on lanes.
    for (int p = 0; p < pairs; ++p) {
      breeding.parent1[p] = pop.col(tournament()).data();
      breeding.parent2[p] = pop.col(tournament()).data();
      const std::ptrdiff_t at = static_cast<std::ptrdiff_t>(p) * d;
      const bool cross = rng.uniform() < params_.crossover_probability;
      std::uint64_t bits = 0;
      for (int j = 0; j < d; ++j) {
        breeding.crossed[at + j] = cross && (every_variable || rng.uniform() < px) ? 1.0 : 0.0;
        breeding.sbx_u[at + j] = cross ? rng.uniform() : 0.5;
        if (j % 64 == 0) bits = rng.next();  // the fair coins: one bit each
        breeding.coin[at + j] = static_cast<double>((bits >> (j % 64)) & 1);
      }
      for (int j = 0; j < d; ++j) breeding.v1[at + j] = rng.uniform();
      for (int j = 0; j < d; ++j) breeding.v2[at + j] = rng.uniform();
    }
    breed(breeding.view, lanes);
    // Breeding reads only the parents' fitness, so the children are evaluated as one batch.
    if (n > elites) s.evaluateBatch(next.rightCols(n - elites), next_fit.tail(n - elites));
    pop.swap(next);
    fit.swap(next_fit);
    pointChildren();
  }
}

}  // namespace arcik
