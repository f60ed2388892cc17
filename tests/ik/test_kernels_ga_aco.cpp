// The GA's and ACO_R's kernels (lib/src/ik/kernels) against their plain forms, bit for bit, and
// each solver against a sequential loop of its algorithm built on the plain forms (one
// evaluate() per candidate): the same results bit for bit.

#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <numeric>
#include <vector>

#include "arcik/errors.hpp"
#include "arcik/cost/closeness_term.hpp"
#include "arcik/ik/search_context.hpp"
#include "arcik/ik/solvers/aco.hpp"
#include "arcik/ik/solvers/ga.hpp"
#include "arcik/model/presets.hpp"
#include "ik/kernels/aco_archive.hpp"
#include "ik/kernels/ga_breed.hpp"
#include "support/solver_checks.hpp"

using namespace arcik;

namespace {

const Eigen::Vector3d kPaperTarget(60, 60, 270);  // Djedili et al., section 4

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool sameBits(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return false;
  for (Eigen::Index i = 0; i < a.size(); ++i)
    if (!sameBits(a.data()[i], b.data()[i])) return false;
  return true;
}

// The robots of the oracle solves: the preset, and one with a free bending plane (5 variables:
// lanes and a scalar tail) and a term (the objective's extra part).
std::vector<IkProblem> problems() {
  std::vector<IkProblem> out;
  out.emplace_back(dcmSCdcr(), kPaperTarget);
  std::vector<Section> s = dcmSCdcr().sections();
  s[1].phi_free = true;
  s[1].phi = 0.0;  // a free plane has no fixed phi
  IkProblem free_plane(Robot(s, "free plane"), Eigen::Vector3d(50, -40, 250));
  free_plane.addTerm(std::make_shared<ClosenessTerm>(Eigen::VectorXd::Constant(5, 0.1), 1e-3));
  out.push_back(std::move(free_plane));
  return out;
}

// ------------------------------------------------------------------------------------------- GA

// GaSolver's generation as a sequential loop: the same draws in the same order, the plain
// breeding loop, and one evaluate() per child.
SolveResult sequentialGa(const IkProblem& problem, const SolveOptions& o, const GaParams& p) {
  SearchContext s(problem, o);
  const int n = s.populationSize(), d = s.dim(), k = p.tournament_size, elites = p.elite_count;
  auto& rng = s.rng();
  Eigen::MatrixXd pop, next(d, n);
  Eigen::VectorXd fit, next_fit(n);
  s.initPopulation(pop, fit, n);
  Eigen::VectorXi pool = Eigen::VectorXi::LinSpaced(n, 0, n - 1);
  auto tournament = [&]() {
    for (int i = 0; i < k; ++i) std::swap(pool[i], pool[i + rng.index(n - i)]);
    int winner = pool[0];
    for (int i = 1; i < k; ++i)
      if (fit[pool[i]] < fit[winner]) winner = pool[i];
    return winner;
  };
  const int pairs = (n - elites + 1) / 2;
  std::vector<double> spare(d);
  detail::GaBreeding breeding(p, s.lower(), s.upper(), pairs);
  while (s.nextIteration()) {
    std::vector<int> order(static_cast<std::size_t>(n));
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return fit[a] < fit[b]; });
    for (int e = 0; e < elites; ++e) {
      next.col(e) = pop.col(order[static_cast<std::size_t>(e)]);
      next_fit[e] = fit[order[static_cast<std::size_t>(e)]];
    }
    for (int q = 0; q < pairs; ++q) {
      breeding.parent1(q) = pop.col(tournament()).data();
      breeding.parent2(q) = pop.col(tournament()).data();
      const int i = elites + 2 * q;
      breeding.child1(q) = next.col(i).data();
      breeding.child2(q) = i + 1 < n ? next.col(i + 1).data() : spare.data();
      const bool cross = rng.uniform() < p.crossover_probability;
      std::uint64_t bits = 0;
      for (int j = 0; j < d; ++j) {
        breeding.crossed(q)[j] = cross && (p.sbx_variable_probability >= 1.0 || rng.uniform() < p.sbx_variable_probability);
        breeding.sbxU(q)[j] = cross ? rng.uniform() : 0.5;
        if (j % 64 == 0) bits = rng.next();
        breeding.coin(q)[j] = static_cast<double>((bits >> (j % 64)) & 1);
      }
      for (int j = 0; j < d; ++j) breeding.v1(q)[j] = rng.uniform();
      for (int j = 0; j < d; ++j) breeding.v2(q)[j] = rng.uniform();
    }
    breeding.breedReference();
    for (int i = elites; i < n; ++i) next_fit[i] = s.evaluate(next.col(i));
    pop.swap(next);
    fit.swap(next_fit);
  }
  return s.finish("ga");
}

// Random breeding inputs: a fixed variable (lb == ub), parents on the bounds, equal genes,
// uncrossed variables and both coins.
struct BreedingInputs {
  Eigen::VectorXd lb, ub;
  Eigen::MatrixXd p1, p2, u, crossed, coin, v1, v2;
  BreedingInputs(int d, int pairs, Rng& rng) : lb(d), ub(d) {
    for (int j = 0; j < d; ++j) {
      lb[j] = -3.0 * rng.uniform();
      ub[j] = j == 4 ? lb[j] : lb[j] + 0.1 + 5.0 * rng.uniform();
    }
    for (Eigen::MatrixXd* m : {&p1, &p2, &u, &crossed, &coin, &v1, &v2}) m->resize(d, pairs);
    for (int k = 0; k < pairs; ++k)
      for (int j = 0; j < d; ++j) {
        p1(j, k) = lb[j] + (ub[j] - lb[j]) * rng.uniform();
        p2(j, k) = k % 5 == 0 ? p1(j, k) : lb[j] + (ub[j] - lb[j]) * rng.uniform();
        if (k % 7 == 0) p1(j, k) = lb[j];
        if (k % 11 == 0) p2(j, k) = ub[j];
        u(j, k) = rng.uniform();
        crossed(j, k) = rng.uniform() < 0.8 ? 1.0 : 0.0;
        coin(j, k) = rng.uniform() < 0.5 ? 1.0 : 0.0;
        v1(j, k) = rng.uniform();
        v2(j, k) = rng.uniform();
      }
  }
};

}  // namespace

TEST_CASE("GA breeding kernel equals its scalar loop bit for bit", "[solver][ga][kernel]") {
  Rng rng(4242);
  std::vector<int> widths = {1, 2};
  if (detail::gaWidestLanes() == 4) widths.push_back(4);
  int compared = 0;
  for (const int d : {1, 3, 5, 9, 17}) {
    const BreedingInputs in(d, 157, rng);
    // The defaults (integer eta + 1: squaring, sqrt, the small-root kernel), other integers, a
    // fraction (std::pow), and p_m = 1/D.
    for (const auto& [eta_c, eta_m, pm] : {std::tuple{1.0, 200.0, 0.5}, std::tuple{15.0, 20.0, 0.0},
                                           std::tuple{0.0, 3.0, 1.0}, std::tuple{2.5, 2.5, 0.3}}) {
      GaParams params;
      params.eta_c = eta_c;
      params.eta_m = eta_m;
      params.mutation_probability = pm;
      Eigen::MatrixXd r1, r2;
      detail::gaBreed(params, in.lb, in.ub, in.p1, in.p2, in.u, in.crossed, in.coin, in.v1, in.v2, r1, r2, 0);
      REQUIRE(r1.allFinite());
      REQUIRE(r2.allFinite());
      for (const int lanes : widths) {
        Eigen::MatrixXd c1, c2;
        detail::gaBreed(params, in.lb, in.ub, in.p1, in.p2, in.u, in.crossed, in.coin, in.v1, in.v2, c1, c2, lanes);
        INFO("d " << d << ", eta_c " << eta_c << ", eta_m " << eta_m << ", p_m " << pm << ", " << lanes << " lanes");
#if !defined(__FMA__)
        // Without FMA contraction the kernel and the loop do the same IEEE operations.
        CHECK(sameBits(c1, r1));
        CHECK(sameBits(c2, r2));
#else
        CHECK((c1 - r1).cwiseAbs().maxCoeff() <= 1e-12 * 8.0);
        CHECK((c2 - r2).cwiseAbs().maxCoeff() <= 1e-12 * 8.0);
#endif
        ++compared;
      }
    }
  }
  CHECK(compared == 5 * 4 * static_cast<int>(widths.size()));
  // A width the kernel does not have.
  const BreedingInputs in(9, 3, rng);
  Eigen::MatrixXd c1, c2;
  CHECK_THROWS_AS(detail::gaBreed(GaParams{}, in.lb, in.ub, in.p1, in.p2, in.u, in.crossed, in.coin, in.v1, in.v2,
                                  c1, c2, 3),
                  ParameterError);
}

TEST_CASE("GA equals its sequential loop bit for bit", "[solver][ga]") {
  GaParams odd;  // every draw path: pair and variable crossover draws, p_m = 1/D, no elites
  odd.crossover_probability = 0.7;
  odd.sbx_variable_probability = 0.5;
  odd.mutation_probability = 0.0;
  odd.eta_c = 2.0;
  odd.eta_m = 20.5;
  odd.elite_count = 0;
  odd.tournament_size = 2;
  for (const IkProblem& problem : problems()) {
    for (const GaParams& p : {GaParams{}, odd}) {
      for (const int seed : {1, 2, 7}) {
        SolveOptions o;
        o.seed = static_cast<std::uint64_t>(seed);
        testing::checkSameSolve(GaSolver(p).solve(problem, o), sequentialGa(problem, o, p));
        o.population = 13;  // an odd number of children: the last pair's second child unused
        o.iterations = 25;
        o.max_evaluations = 200;  // the cap inside a generation
        testing::checkSameSolve(GaSolver(p).solve(problem, o), sequentialGa(problem, o, p));
      }
    }
  }
}

// ------------------------------------------------------------------------------------------ ACO

namespace {

double truncatedNormal(Rng& rng, double mu, double sd, double lo, double hi) {
  double y = mu;
  if (sd > 0.0) {
    for (int attempt = 0; attempt < 64; ++attempt) {
      y = mu + sd * rng.normal();
      if (y >= lo && y <= hi) break;
    }
    y = std::clamp(y, lo, hi);
  }
  return y;
}

// ACO_R as AcoSolver documents it, ant by ant: the plain archive update (a stable sort of all
// k + m) and the spreads summed for every ant.
SolveResult sequentialAco(const IkProblem& problem, const SolveOptions& o, const AcoParams& p) {
  SearchContext s(problem, o);
  const int d = s.dim(), m = s.populationSize();
  const int k = p.archive_size > 0 ? p.archive_size : m;
  auto& rng = s.rng();
  detail::AcoArchive archive(d, k, m);
  Eigen::MatrixXd x;
  Eigen::VectorXd fx;
  s.initPopulation(x, fx, k);
  archive.initialise(x, fx);
  std::vector<double> w(static_cast<std::size_t>(k));
  for (int l = 0; l < k; ++l) {
    const double qk = p.q * k;
    w[static_cast<std::size_t>(l)] = std::exp(-static_cast<double>(l) * l / (2.0 * qk * qk));
  }
  const double total = std::accumulate(w.begin(), w.end(), 0.0);
  std::vector<double> sigma(static_cast<std::size_t>(d));
  Eigen::VectorXd ant(d);
  while (s.nextIteration()) {
    for (int a = 0; a < m; ++a) {
      const double r = rng.uniform() * total;
      int l = 0;
      for (double sum = w[0]; l < k - 1 && sum <= r; sum += w[static_cast<std::size_t>(++l)]) {
      }
      archive.spreadReference(l, p.xi, sigma.data());
      for (int i = 0; i < d; ++i)
        ant[i] = truncatedNormal(rng, archive.solution(l)[i], sigma[static_cast<std::size_t>(i)], s.lower()[i], s.upper()[i]);
      Eigen::Map<Eigen::VectorXd>(archive.ant(a), d) = ant;
      archive.antObjectives()[a] = s.evaluate(ant);
    }
    archive.keepBestReference();
  }
  return s.finish("aco");
}

}  // namespace

TEST_CASE("ACO_R archive kernel equals its plain form bit for bit", "[solver][aco][kernel]") {
  Rng rng(77);
  for (const auto& [d, k, m] : {std::tuple{4, 20, 20}, std::tuple{3, 7, 13}, std::tuple{5, 30, 2}, std::tuple{1, 2, 1}}) {
    INFO("d " << d << ", k " << k << ", m " << m);
    detail::AcoArchive fast(d, k, m), plain(d, k, m);
    // Objectives on a coarse grid (ties), with NaN and +infinity among them.
    auto objective = [&]() {
      const double r = rng.uniform();
      if (r < 0.05) return std::numeric_limits<double>::quiet_NaN();
      if (r < 0.1) return std::numeric_limits<double>::infinity();
      return std::floor(rng.uniform() * 8.0);
    };
    Eigen::MatrixXd x(d, k);
    Eigen::VectorXd f(k);
    for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = rng.uniform(-2.0, 2.0);
    for (int i = 0; i < k; ++i) f[i] = objective();
    fast.initialise(x, f);
    plain.initialise(x, f);
    std::vector<double> s_fast(static_cast<std::size_t>(d)), s_plain(static_cast<std::size_t>(d));
    for (int iteration = 0; iteration < 300; ++iteration) {
      for (int a = 0; a < m; ++a) {
        for (int i = 0; i < d; ++i) fast.ant(a)[i] = plain.ant(a)[i] = rng.uniform(-2.0, 2.0);
        fast.antObjectives()[a] = plain.antObjectives()[a] = objective();
      }
      fast.keepBest();
      plain.keepBestReference();
      bool same = true;
      for (int l = 0; l < k; ++l) {
        same &= sameBits(fast.objective(l), plain.objective(l));
        for (int i = 0; i < d; ++i) same &= sameBits(fast.solution(l)[i], plain.solution(l)[i]);
        if (l > 0) same &= !(plain.objective(l) < plain.objective(l - 1));  // sorted, NaN as +inf
      }
      REQUIRE(same);
      // The cached spreads (asked twice: the second from the cache) equal the plain sum.
      for (const int l : {0, k - 1, k / 2, 0}) {
        const double* cached = fast.spread(l, 0.85);
        plain.spreadReference(l, 0.85, s_plain.data());
        for (int i = 0; i < d; ++i) REQUIRE(sameBits(cached[i], s_plain[static_cast<std::size_t>(i)]));
      }
    }
  }
}

TEST_CASE("ACO_R equals its sequential loop bit for bit", "[solver][aco]") {
  AcoParams small;  // an archive smaller than the ants, and a wider rank distribution
  small.archive_size = 7;
  small.q = 0.3;
  small.xi = 0.5;
  AcoParams large;  // an archive larger than the ants
  large.archive_size = 30;
  large.q = 0.05;
  for (const IkProblem& problem : problems()) {
    for (const AcoParams& p : {AcoParams{}, small, large}) {
      for (const int seed : {1, 2, 7}) {
        SolveOptions o;
        o.seed = static_cast<std::uint64_t>(seed);
        testing::checkSameSolve(AcoSolver(p).solve(problem, o), sequentialAco(problem, o, p));
        o.population = 13;
        o.iterations = 25;
        o.max_evaluations = 200;  // the cap inside an iteration
        testing::checkSameSolve(AcoSolver(p).solve(problem, o), sequentialAco(problem, o, p));
      }
    }
  }
}
