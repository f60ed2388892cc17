// Bat algorithm (Yang 2010) and real-coded GA: convergence on the paper's target, bounds,
// determinism, parameter validation, stop conditions and reentrancy.

#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <thread>
#include <utility>
#include <vector>

#include "arcik/errors.hpp"
#include "arcik/cost/closeness_term.hpp"
#include "arcik/ik/search_context.hpp"
#include "arcik/ik/solvers/bat.hpp"
#include "arcik/ik/solvers/ga.hpp"
#include "ik/kernels/ga_breed.hpp"
#include "arcik/model/presets.hpp"
#include "support/solver_checks.hpp"

using namespace arcik;

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();
const Eigen::Vector3d kPaperTarget(60, 60, 270);  // Djedili et al., section 4

// A zero-residual term that records every configuration the solver evaluates. Single-threaded
// use only (the records are mutable state, which real terms must not have).
class RecordingTerm final : public ResidualTerm {
 public:
  std::string name() const override { return "recording"; }
  int size() const override { return 1; }
  void residuals(const Eigen::VectorXd& q, const Eigen::Vector3d&, Eigen::Ref<Eigen::VectorXd> out) const override {
    seen.push_back(q);
    out.setZero();
  }
  mutable std::vector<Eigen::VectorXd> seen;
};

// The evaluations one solve spends: the initial population, then per iteration a full pass of
// the bats (BA) or the non-elite children (GA).
long long evaluationsPerIteration(const Solver& solver, int population) {
  if (auto* ga = dynamic_cast<const GaSolver*>(&solver)) return population - ga->params().elite_count;
  return population;
}

// The paper's budget on its target, seeds 7..9: the bookkeeping of every solve, and the best
// within 0.5 mm. One seed alone ends above 0.5 mm in 0.7 % (BA) and 1.8 % (GA) of 10,000 seeds,
// so a single fixed seed would pass or fail with the random stream; the best of 3 did not fail
// in 3,333 windows of 3 seeds.
void checkReachesPaperTarget(const Solver& solver) {
  const IkProblem problem(dcmSCdcr(), kPaperTarget);
  double best = kInf;
  for (std::uint64_t seed : {7u, 8u, 9u}) {
    SolveOptions o;
    o.seed = seed;
    const SolveResult r = solver.solve(problem, o);
    INFO(r.report());
    CHECK(r.solver == solver.name());
    CHECK(r.iterations == o.iterations);
    CHECK(r.evaluations == o.population + o.iterations * evaluationsPerIteration(solver, o.population));
    CHECK(r.history.size() == static_cast<std::size_t>(o.iterations) + 1);
    for (std::size_t i = 1; i < r.history.size(); ++i) CHECK(r.history[i] <= r.history[i - 1]);
    CHECK(r.objective == Approx(0.5 * r.error_mm * r.error_mm).margin(1e-12));
    best = std::min(best, r.error_mm);
  }
  CHECK(best < 0.5);
}

// The paper's budget on its target, seeds 1..n: at least 80 % of the solves and the median within
// 0.5 mm. Returns the errors. "Every seed" is not a property of these solvers: over 10,000 seeds
// 1.8 % of GA solves and 0.7 % of BA solves end above 0.5 mm (in local minima), so 29 % (GA) and
// 13 % (BA) of windows of 20 seeds hold one; no window of 20 had more than 4, or a median above
// 0.26 mm (500 windows each).
std::vector<double> checkSeedsReach(const Solver& solver, int seeds) {
  const IkProblem problem(dcmSCdcr(), kPaperTarget);
  std::vector<double> errors;
  int within = 0;
  for (int seed = 1; seed <= seeds; ++seed) {
    SolveOptions o;
    o.seed = static_cast<std::uint64_t>(seed);
    const SolveResult r = solver.solve(problem, o);
    INFO("seed " << seed << ": " << r.report());
    CHECK(problem.robot().withinBounds(r.q));
    within += r.error_mm < 0.5;
    errors.push_back(r.error_mm);
  }
  std::vector<double> sorted = errors;
  std::sort(sorted.begin(), sorted.end());
  const double median = 0.5 * (sorted[(sorted.size() - 1) / 2] + sorted[sorted.size() / 2]);
  INFO(solver.name() << ": " << within << " of " << seeds << " within 0.5 mm, median " << median << " mm");
  CHECK(5 * within >= 4 * seeds);
  CHECK(median < 0.5);
  return errors;
}

// The error distribution over 50 seeds, for reports: arcik_tests "[stats]" -s
void reportStatistics(const Solver& solver) {
  std::vector<double> e = checkSeedsReach(solver, 50);
  std::sort(e.begin(), e.end());
  double mean = 0.0;
  for (double x : e) mean += x / static_cast<double>(e.size());
  WARN(solver.name() << " over seeds 1..50 on [60, 60, 270]: min " << e.front() << " mm, median "
                     << 0.5 * (e[24] + e[25]) << " mm, mean " << mean << " mm, max " << e.back() << " mm");
}

void checkEverythingWithinBounds(const Solver& solver) {
  const Robot robot = dcmSCdcr();
  // The paper's target, and one beyond reach sideways, which drives the search into the walls.
  for (const Eigen::Vector3d& target : {kPaperTarget, Eigen::Vector3d(400, -250, -50)}) {
    double closest_to_wall = kInf;
    // How close one solve comes to a wall depends on its seed (the GA's bounded operators end
    // within 1e-2 rad in about 2 of 3 seeds at this budget): the closest of 8 seeds.
    for (std::uint64_t seed = 3; seed <= 10; ++seed) {
      auto recorder = std::make_shared<RecordingTerm>();
      IkProblem problem(robot, target);
      problem.addTerm(recorder);
      SolveOptions o;
      o.seed = seed;
      const SolveResult r = solver.solve(problem, o);
      INFO(r.report());
      REQUIRE(static_cast<long long>(recorder->seen.size()) >= r.evaluations);
      int outside = 0;
      for (const auto& q : recorder->seen) {
        if (!robot.withinBounds(q)) ++outside;
        closest_to_wall = std::min({closest_to_wall, (q - robot.lowerBounds()).minCoeff(),
                                    (robot.upperBounds() - q).minCoeff()});
      }
      CHECK(outside == 0);
      CHECK(robot.withinBounds(r.q));
    }
    // Beyond reach, the search presses against the walls, so the bounds handling was exercised
    // (BA clamps onto them; the GA's bounded operators approach them: within 0.3 % of the range).
    if (target != kPaperTarget) CHECK(closest_to_wall < 1e-2);
  }
}

void checkDeterminism(const Solver& solver) {
  const IkProblem problem(dcmSCdcr(), kPaperTarget);
  SolveOptions o;
  o.seed = 11;
  const SolveResult a = solver.solve(problem, o), b = solver.solve(problem, o);
  CHECK(a.q == b.q);  // bit-identical
  CHECK(a.history == b.history);
  CHECK(a.evaluations == b.evaluations);
  o.seed = 12;
  const SolveResult c = solver.solve(problem, o);
  CHECK(c.q != a.q);
  CHECK(c.history != a.history);
}

void checkUnreachable(const Solver& solver) {
  // Straight up, 1000 mm away: the best the 360 mm robot can do is stand straight, 640 mm short.
  const IkProblem problem(dcmSCdcr(), Eigen::Vector3d(0, 0, 1000));
  const SolveResult r = solver.solve(problem, SolveOptions{});
  INFO(r.report());
  CHECK(r.status != SolveStatus::Converged);
  CHECK(std::isfinite(r.error_mm));
  CHECK(r.error_mm == Approx(1000.0 - dcmSCdcr().totalLength()).margin(1.0));
  CHECK(r.error_mm >= 1000.0 - dcmSCdcr().totalLength() - 1e-9);
}

void checkEvaluationCap(const Solver& solver) {
  const IkProblem problem(dcmSCdcr(), kPaperTarget);
  for (long long cap : {5LL, 20LL, 301LL}) {
    auto recorder = std::make_shared<RecordingTerm>();
    IkProblem recorded = problem;
    recorded.addTerm(recorder);
    SolveOptions o;
    o.max_evaluations = cap;
    o.tolerance_mm = 0.0;  // never converged: the cap is what stops it
    const SolveResult r = solver.solve(recorded, o);
    INFO(r.report());
    CHECK(r.evaluations == cap);
    CHECK(r.status == SolveStatus::BudgetExhausted);
    CHECK(r.iterations < o.iterations);
    // Evaluations plus the final report of the best (and nothing else).
    CHECK(static_cast<long long>(recorder->seen.size()) == cap + 1);
  }
}

void checkCancellation(const Solver& solver) {
  const IkProblem problem(dcmSCdcr(), kPaperTarget);
  SolveOptions o;
  std::vector<int> seen;
  o.callback = [&](const IterationInfo& info) {
    seen.push_back(info.iteration);
    return info.iteration < 5;
  };
  const SolveResult r = solver.solve(problem, o);
  INFO(r.report());
  CHECK(r.status == SolveStatus::Cancelled);
  CHECK(r.iterations == 5);
  CHECK(r.evaluations == o.population + 5 * evaluationsPerIteration(solver, o.population));
  CHECK(seen == std::vector<int>{0, 1, 2, 3, 4, 5});
  CHECK(std::isfinite(r.error_mm));
}

void checkConcurrentSolves(const Solver& solver) {
  const IkProblem problem(dcmSCdcr(), kPaperTarget);
  SolveOptions o1, o2;
  o1.seed = 21;
  o2.seed = 22;
  const SolveResult s1 = solver.solve(problem, o1), s2 = solver.solve(problem, o2);
  SolveResult t1, t2;
  std::thread a([&] { t1 = solver.solve(problem, o1); });
  std::thread b([&] { t2 = solver.solve(problem, o2); });
  a.join();
  b.join();
  CHECK(t1.q == s1.q);
  CHECK(t1.history == s1.history);
  CHECK(t2.q == s2.q);
  CHECK(t2.history == s2.history);
}

template <typename Params>
void checkRejected(const std::function<std::unique_ptr<Solver>(const Params&)>& make, Params p,
                   const std::function<void(Params&)>& spoil, const std::string& field) {
  spoil(p);
  try {
    make(p);
    FAIL("accepted an invalid " << field);
  } catch (const ParameterError& e) {
    CHECK(e.field() == field);
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------- BA

TEST_CASE("BA reaches the paper's target within 0.5 mm (best of 3 seeds)", "[solver][ba]") {
  checkReachesPaperTarget(BatSolver());
}

TEST_CASE("BA reaches the paper's target for most seeds of 1..20, median within 0.5 mm", "[solver][ba]") {
  checkSeedsReach(BatSolver(), 20);
}

TEST_CASE("BA error distribution over 50 seeds", "[.][stats][ba]") { reportStatistics(BatSolver()); }

TEST_CASE("BA evaluates only configurations within the bounds", "[solver][ba]") {
  checkEverythingWithinBounds(BatSolver());
}

TEST_CASE("BA is deterministic per seed", "[solver][ba]") { checkDeterminism(BatSolver()); }

TEST_CASE("BA on an unreachable target reports the residual", "[solver][ba]") { checkUnreachable(BatSolver()); }

TEST_CASE("BA respects the evaluation cap", "[solver][ba]") { checkEvaluationCap(BatSolver()); }

TEST_CASE("BA can be cancelled by the callback", "[solver][ba]") { checkCancellation(BatSolver()); }

TEST_CASE("BA: one solver object serves two threads", "[solver][ba]") { checkConcurrentSolves(BatSolver()); }

TEST_CASE("BA rejects every invalid parameter, naming it", "[solver][ba]") {
  const std::function<std::unique_ptr<Solver>(const BatParams&)> make = [](const BatParams& p) {
    return std::make_unique<BatSolver>(p);
  };
  CHECK(BatSolver().name() == "ba");
  CHECK_NOTHROW(BatParams{}.validate());
  using Spoil = std::function<void(BatParams&)>;
  const std::vector<std::pair<std::string, std::vector<Spoil>>> cases = {
      {"BatParams::f_min", {[](BatParams& p) { p.f_min = kNaN; }, [](BatParams& p) { p.f_min = -0.1; },
                            [](BatParams& p) { p.f_min = -kInf; }}},
      {"BatParams::f_max", {[](BatParams& p) { p.f_max = kNaN; }, [](BatParams& p) { p.f_max = kInf; },
                            [](BatParams& p) { p.f_max = p.f_min; }, [](BatParams& p) { p.f_max = -1.0; }}},
      {"BatParams::loudness", {[](BatParams& p) { p.loudness = kNaN; }, [](BatParams& p) { p.loudness = 0.0; },
                               [](BatParams& p) { p.loudness = 2.5; }}},
      {"BatParams::pulse_rate", {[](BatParams& p) { p.pulse_rate = kNaN; }, [](BatParams& p) { p.pulse_rate = -0.1; },
                                 [](BatParams& p) { p.pulse_rate = 1.1; }}},
      {"BatParams::alpha", {[](BatParams& p) { p.alpha = kNaN; }, [](BatParams& p) { p.alpha = 0.0; },
                            [](BatParams& p) { p.alpha = 1.01; }}},
      {"BatParams::gamma", {[](BatParams& p) { p.gamma = kNaN; }, [](BatParams& p) { p.gamma = 0.0; },
                            [](BatParams& p) { p.gamma = kInf; }}},
      {"BatParams::walk_scale", {[](BatParams& p) { p.walk_scale = kNaN; }, [](BatParams& p) { p.walk_scale = 0.0; },
                                 [](BatParams& p) { p.walk_scale = 1.5; }}},
      {"BatParams::frequency", {[](BatParams& p) { p.frequency = static_cast<BatParams::Frequency>(5); }}},
  };
  for (const auto& [field, spoils] : cases)
    for (const auto& spoil : spoils) checkRejected(make, BatParams{}, spoil, field);
  // The edges of the allowed ranges are accepted.
  BatParams edge;
  edge.loudness = 2.0;
  edge.pulse_rate = 1.0;
  edge.alpha = 1.0;
  edge.walk_scale = 1.0;
  CHECK_NOTHROW(BatSolver(edge));
}

namespace {

// Yang's loop as BatSolver documents it (either frequency), bat by bat, one evaluate() each and
// plain branches: the oracle of the solver, which evaluates the bats through a look-ahead window
// with lane moves and selects.
SolveResult sequentialBat(const IkProblem& problem, const SolveOptions& o, const BatParams& p) {
  SearchContext s(problem, o);
  const int n = s.populationSize(), d = s.dim();
  auto& rng = s.rng();
  Eigen::MatrixXd x;
  Eigen::VectorXd fx;
  s.initPopulation(x, fx, n);
  Eigen::MatrixXd v = Eigen::MatrixXd::Zero(d, n);
  Eigen::VectorXd loud = Eigen::VectorXd::Constant(n, p.loudness), pulse = Eigen::VectorXd::Constant(n, p.pulse_rate);
  Eigen::Index b;
  fx.minCoeff(&b);
  Eigen::VectorXd best = x.col(b), c(d), eps(d);
  double fbest = fx[b];
  while (s.nextIteration()) {
    const double t = s.iteration();
    const double step = loud.mean() * p.walk_scale;
    const double pulse_now = p.pulse_rate * (1.0 - std::exp(-p.gamma * t));
    for (int i = 0; i < n; ++i) {
      const double beta = rng.uniform();
      const double f_i = p.frequency == BatParams::Frequency::yang ? p.f_min + (p.f_max - p.f_min) * beta  // Yang Eq. 2
                                                                   : p.f_max * beta * (p.f_max - p.f_min);  // paper Eq. 6
      const bool walk = rng.uniform() > pulse[i];
      if (walk)
        for (int j = 0; j < d; ++j) eps[j] = rng.uniform(-1.0, 1.0);
      const double u = rng.uniform();
      for (int j = 0; j < d; ++j) {
        const double vj = v(j, i) + (x(j, i) - best[j]) * f_i;  // Eq. 3
        const double flown = x(j, i) + vj;                       // Eq. 4
        v(j, i) = flown < s.lower()[j] || flown > s.upper()[j] ? 0.0 : vj;
        const double cj = walk ? best[j] + eps[j] * step * s.range()[j] : flown;  // Eq. 5
        c[j] = std::min(std::max(cj, s.lower()[j]), s.upper()[j]);
      }
      const double f = s.evaluate(c);
      if (u < loud[i] && f < fx[i]) {
        x.col(i) = c;
        fx[i] = f;
        loud[i] *= p.alpha;
        pulse[i] = pulse_now;
      }
      if (f < fbest) {
        fbest = f;
        best = c;
      }
    }
  }
  return s.finish("ba");
}

}  // namespace

TEST_CASE("BA equals Yang's sequential loop bit for bit, either frequency", "[solver][ba]") {
  for (BatParams::Frequency form : {BatParams::Frequency::yang, BatParams::Frequency::paper}) {
    BatParams p;
    p.frequency = form;
    INFO("frequency form " << static_cast<int>(form));
    for (std::uint64_t seed : {1, 2, 3, 17}) {
      SolveOptions o;
      o.seed = seed;
      const IkProblem problem(dcmSCdcr(), kPaperTarget);
      testing::checkSameSolve(BatSolver(p).solve(problem, o), sequentialBat(problem, o, p));
    }
    SECTION("odd swarm, evaluation cap inside an iteration, an extra term") {
      SolveOptions o;
      o.population = 13;
      o.iterations = 60;
      o.max_evaluations = 13 * 31 + 5;
      IkProblem problem(dcmSCdcr(), Eigen::Vector3d(-40, 25, 250));
      testing::checkSameSolve(BatSolver(p).solve(problem, o), sequentialBat(problem, o, p));
      problem.addTerm(std::make_shared<ClosenessTerm>(problem.robot().straightConfiguration(), 0.3));
      testing::checkSameSolve(BatSolver(p).solve(problem, o), sequentialBat(problem, o, p));
    }
  }
}

TEST_CASE("BA's paper frequency (Eq. 6) is its own deterministic variant within the bounds", "[solver][ba]") {
  BatParams paper;
  paper.frequency = BatParams::Frequency::paper;
  const BatSolver solver(paper);
  checkDeterminism(solver);
  checkEverythingWithinBounds(solver);
  // The forms differ only in the flights. With the default pulse rate 0.1 most moves are local
  // walks around x*, and a flight (which moves away from x* for f >= 0) seldom improves a bat:
  // on the paper's target both forms may then end on the same walks. With r0 = 0.9 most moves
  // are flights.
  BatParams yang_flights, paper_flights = paper;
  yang_flights.pulse_rate = paper_flights.pulse_rate = 0.9;
  const IkProblem problem(dcmSCdcr(), kPaperTarget);
  for (std::uint64_t seed : {5, 6}) {
    SolveOptions o;
    o.seed = seed;
    const SolveResult a = BatSolver(paper_flights).solve(problem, o), b = BatSolver(yang_flights).solve(problem, o);
    CHECK(a.history.front() == b.history.front());  // the same initial swarm
    CHECK(a.q != b.q);
    CHECK(a.history != b.history);
  }
}

// ---------------------------------------------------------------------------------------- GA

TEST_CASE("GA reaches the paper's target within 0.5 mm (best of 3 seeds)", "[solver][ga]") {
  checkReachesPaperTarget(GaSolver());
}

TEST_CASE("GA reaches the paper's target for most seeds of 1..20, median within 0.5 mm", "[solver][ga]") {
  checkSeedsReach(GaSolver(), 20);
}

TEST_CASE("GA error distribution over 50 seeds", "[.][stats][ga]") { reportStatistics(GaSolver()); }

TEST_CASE("GA evaluates only configurations within the bounds", "[solver][ga]") {
  checkEverythingWithinBounds(GaSolver());
}

TEST_CASE("GA is deterministic per seed", "[solver][ga]") { checkDeterminism(GaSolver()); }

TEST_CASE("GA on an unreachable target reports the residual", "[solver][ga]") { checkUnreachable(GaSolver()); }

TEST_CASE("GA respects the evaluation cap", "[solver][ga]") { checkEvaluationCap(GaSolver()); }

TEST_CASE("GA can be cancelled by the callback", "[solver][ga]") { checkCancellation(GaSolver()); }

TEST_CASE("GA: one solver object serves two threads", "[solver][ga]") { checkConcurrentSolves(GaSolver()); }

TEST_CASE("GA evaluates only the children, not the elites", "[solver][ga]") {
  const IkProblem problem(dcmSCdcr(), kPaperTarget);
  for (int elites : {0, 1, 5}) {
    GaParams p;
    p.elite_count = elites;
    SolveOptions o;
    o.population = 11;  // odd child counts drop the second child of the last pair
    o.iterations = 30;
    const SolveResult r = GaSolver(p).solve(problem, o);
    CHECK(r.evaluations == 11 + 30 * (11 - elites));
  }
}

TEST_CASE("GA rejects every invalid parameter, naming it", "[solver][ga]") {
  const std::function<std::unique_ptr<Solver>(const GaParams&)> make = [](const GaParams& p) {
    return std::make_unique<GaSolver>(p);
  };
  CHECK(GaSolver().name() == "ga");
  CHECK_NOTHROW(GaParams{}.validate());
  using Spoil = std::function<void(GaParams&)>;
  const std::vector<std::pair<std::string, std::vector<Spoil>>> cases = {
      {"GaParams::tournament_size", {[](GaParams& p) { p.tournament_size = 0; },
                                     [](GaParams& p) { p.tournament_size = -3; }}},
      {"GaParams::crossover_probability",
       {[](GaParams& p) { p.crossover_probability = kNaN; }, [](GaParams& p) { p.crossover_probability = -0.1; },
        [](GaParams& p) { p.crossover_probability = 1.1; }}},
      {"GaParams::sbx_variable_probability",
       {[](GaParams& p) { p.sbx_variable_probability = kNaN; }, [](GaParams& p) { p.sbx_variable_probability = -0.1; },
        [](GaParams& p) { p.sbx_variable_probability = 1.1; }}},
      {"GaParams::eta_c", {[](GaParams& p) { p.eta_c = kNaN; }, [](GaParams& p) { p.eta_c = -0.5; },
                           [](GaParams& p) { p.eta_c = kInf; }, [](GaParams& p) { p.eta_c = 1e4; }}},
      {"GaParams::mutation_probability",
       {[](GaParams& p) { p.mutation_probability = kNaN; }, [](GaParams& p) { p.mutation_probability = -0.1; },
        [](GaParams& p) { p.mutation_probability = 1.1; }}},
      {"GaParams::eta_m", {[](GaParams& p) { p.eta_m = kNaN; }, [](GaParams& p) { p.eta_m = -0.5; },
                           [](GaParams& p) { p.eta_m = kInf; }, [](GaParams& p) { p.eta_m = 1e4; }}},
      {"GaParams::elite_count", {[](GaParams& p) { p.elite_count = -1; }}},
  };
  for (const auto& [field, spoils] : cases)
    for (const auto& spoil : spoils) checkRejected(make, GaParams{}, spoil, field);

  // Fields that only fail against the population are rejected by solve.
  const IkProblem problem(dcmSCdcr(), kPaperTarget);
  SolveOptions o;
  o.population = 6;
  GaParams too_many_elites;
  too_many_elites.elite_count = 6;
  GaParams too_big_tournament;
  too_big_tournament.tournament_size = 7;
  for (const auto& [p, field] : {std::pair<GaParams, std::string>{too_many_elites, "GaParams::elite_count"},
                                 std::pair<GaParams, std::string>{too_big_tournament, "GaParams::tournament_size"}}) {
    const GaSolver solver(p);
    try {
      solver.solve(problem, o);
      FAIL("accepted " << field << " against a population of 6");
    } catch (const ParameterError& e) {
      CHECK(e.field() == field);
    }
  }
  GaParams edge;
  edge.elite_count = 5;
  edge.tournament_size = 6;
  edge.crossover_probability = 1.0;
  edge.mutation_probability = 1.0;
  edge.sbx_variable_probability = 0.0;
  edge.eta_c = 0.0;
  edge.eta_m = 1000.0;
  CHECK_NOTHROW(GaSolver(edge).solve(problem, o));
}

// Deb's NSGA-II reference code, literally (std::pow, his divisions and branches): the oracle of
// the GA's rearranged operators.
namespace {

void debSbx(double y1, double y2, double lb, double ub, double eta, double u, double& c1, double& c2) {
  auto betaq = [&](double beta) {
    const double alpha = 2.0 - std::pow(beta, -(eta + 1.0));
    return u <= 1.0 / alpha ? std::pow(u * alpha, 1.0 / (eta + 1.0))
                            : std::pow(1.0 / (2.0 - u * alpha), 1.0 / (eta + 1.0));
  };
  c1 = 0.5 * ((y1 + y2) - betaq(1.0 + 2.0 * (y1 - lb) / (y2 - y1)) * (y2 - y1));
  c2 = 0.5 * ((y1 + y2) + betaq(1.0 + 2.0 * (ub - y2) / (y2 - y1)) * (y2 - y1));
  c1 = std::min(std::max(c1, lb), ub);
  c2 = std::min(std::max(c2, lb), ub);
}

// Uniforms in [0, 1) from splitmix64: inputs for the operator oracles, independent of arcik's Rng.
class SplitMix {
 public:
  explicit SplitMix(std::uint64_t seed) : state_(seed) {}
  double operator()() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
  }

 private:
  std::uint64_t state_;
};

double debMutation(double y, double lb, double ub, double eta, double u) {
  const double mut_pow = 1.0 / (eta + 1.0), range = ub - lb;
  double dq;
  if (u < 0.5) {
    const double xy = 1.0 - (y - lb) / range;
    dq = std::pow(2.0 * u + (1.0 - 2.0 * u) * std::pow(xy, eta + 1.0), mut_pow) - 1.0;
  } else {
    const double xy = 1.0 - (ub - y) / range;
    dq = 1.0 - std::pow(2.0 * (1.0 - u) + 2.0 * (u - 0.5) * std::pow(xy, eta + 1.0), mut_pow);
  }
  return std::min(std::max(y + dq * range, lb), ub);
}

}  // namespace

TEST_CASE("GA operators equal Deb's reference formulas", "[solver][ga]") {
  SplitMix uniform(12345);
  // The defaults (integer eta + 1: squaring and sqrt/cbrt), other integers and a fraction
  // (std::pow), on the preset's bounds and on a lopsided interval.
  for (const double eta : {0.0, 1.0, 2.0, 3.0, 15.0, 20.0, 100.0, 200.0, 2.5}) {
    for (const auto& [lb, ub] : {std::pair{-1.5, 1.5}, std::pair{-0.2, 7.0}}) {
      double worst_sbx = 0.0, worst_mutation = 0.0;
      for (int i = 0; i < 20000; ++i) {
        double y1 = lb + (ub - lb) * uniform(), y2 = lb + (ub - lb) * uniform();
        if (i % 7 == 0) y2 = y1 + 1e-9 * (ub - lb);  // nearly equal parents
        if (i % 11 == 0) y1 = lb;                     // a parent on a bound
        if (y1 > y2) std::swap(y1, y2);
        if (!(y2 - y1 > 1e-14)) continue;
        const double u = uniform();
        double a, b, ra, rb;
        detail::sbxVariable(y1, y2, lb, ub, eta, u, a, b);
        debSbx(y1, y2, lb, ub, eta, u, ra, rb);
        REQUIRE(a >= lb);
        REQUIRE(b <= ub);
        REQUIRE(a <= b);
        worst_sbx = std::max({worst_sbx, std::abs(a - ra), std::abs(b - rb)});

        const double y = i % 13 == 0 ? ub : lb + (ub - lb) * uniform();
        const double m = detail::polynomialMutation(y, lb, ub, eta, u);
        REQUIRE(m >= lb);
        REQUIRE(m <= ub);
        worst_mutation = std::max(worst_mutation, std::abs(m - debMutation(y, lb, ub, eta, u)));
      }
      INFO("eta " << eta << " on [" << lb << ", " << ub << "]");
      // Rounding only: a few ulp of the range, in the values and in the case selection.
      CHECK(worst_sbx <= 1e-12 * (ub - lb));
      CHECK(worst_mutation <= 1e-12 * (ub - lb));
    }
  }
}

TEST_CASE("GA breeding on lanes: every width gives the same children, Deb's within rounding", "[solver][ga]") {
  SplitMix uniform(99);
  // 9 variables (lanes and a scalar tail), one of them fixed (lb == ub); parents on bounds,
  // equal genes, uncrossed variables and both coins.
  const int d = 9, pairs = 300;
  Eigen::VectorXd lb(d), ub(d);
  for (int j = 0; j < d; ++j) {
    lb[j] = -3.0 * uniform();
    ub[j] = j == 4 ? lb[j] : lb[j] + 0.1 + 5.0 * uniform();
  }
  Eigen::MatrixXd p1(d, pairs), p2(d, pairs), u(d, pairs), crossed(d, pairs), coin(d, pairs);
  Eigen::MatrixXd v1(d, pairs), v2(d, pairs);
  for (int k = 0; k < pairs; ++k)
    for (int j = 0; j < d; ++j) {
      p1(j, k) = lb[j] + (ub[j] - lb[j]) * uniform();
      p2(j, k) = k % 5 == 0 ? p1(j, k) : lb[j] + (ub[j] - lb[j]) * uniform();
      if (k % 7 == 0) p1(j, k) = lb[j];
      if (k % 11 == 0) p2(j, k) = ub[j];
      u(j, k) = uniform();
      crossed(j, k) = uniform() < 0.8 ? 1.0 : 0.0;
      coin(j, k) = uniform() < 0.5 ? 1.0 : 0.0;
      v1(j, k) = uniform();
      v2(j, k) = uniform();
    }
  for (const double eta_m : {200.0, 20.0, 2.5}) {
    GaParams params;
    params.eta_m = eta_m;
    params.eta_c = eta_m == 2.5 ? 15.0 : 1.0;
    Eigen::MatrixXd a1, a2;
    detail::gaBreed(params, lb, ub, p1, p2, u, crossed, coin, v1, v2, a1, a2, 1);
    std::vector<int> widths = {2};
    if (detail::gaWidestLanes() == 4) widths.push_back(4);
    for (const int lanes : widths) {
      Eigen::MatrixXd b1, b2;
      detail::gaBreed(params, lb, ub, p1, p2, u, crossed, coin, v1, v2, b1, b2, lanes);
      INFO("eta_m " << eta_m << ", " << lanes << " lanes");
#if !defined(__FMA__)
      // Without FMA contraction every width does the same IEEE operations.
      CHECK((b1.array() == a1.array()).all());
      CHECK((b2.array() == a2.array()).all());
#else
      CHECK((b1 - a1).cwiseAbs().maxCoeff() <= 1e-12 * 8.0);
      CHECK((b2 - a2).cwiseAbs().maxCoeff() <= 1e-12 * 8.0);
#endif
    }
    double worst = 0.0;
    int mutated = 0, crossed_genes = 0;
    for (int k = 0; k < pairs; ++k)
      for (int j = 0; j < d; ++j) {
        double c1 = p1(j, k), c2 = p2(j, k);
        if (crossed(j, k) != 0.0 && std::abs(c1 - c2) > 1e-14) {
          double lo, hi;
          debSbx(std::min(c1, c2), std::max(c1, c2), lb[j], ub[j], params.eta_c, u(j, k), lo, hi);
          c1 = coin(j, k) != 0.0 ? hi : lo;
          c2 = coin(j, k) != 0.0 ? lo : hi;
          ++crossed_genes;
        }
        const double pm = params.mutation_probability;
        if (lb[j] < ub[j]) {
          if (v1(j, k) < pm) c1 = debMutation(c1, lb[j], ub[j], params.eta_m, v1(j, k) / pm), ++mutated;
          if (v2(j, k) < pm) c2 = debMutation(c2, lb[j], ub[j], params.eta_m, v2(j, k) / pm), ++mutated;
        }
        const double range = std::max(ub[j] - lb[j], 1e-300);
        worst = std::max({worst, std::abs(a1(j, k) - c1) / range, std::abs(a2(j, k) - c2) / range});
        REQUIRE(a1(j, k) >= lb[j]);
        REQUIRE(a1(j, k) <= ub[j]);
        REQUIRE(a2(j, k) >= lb[j]);
        REQUIRE(a2(j, k) <= ub[j]);
      }
    INFO("eta_m " << eta_m);
    CHECK(mutated > pairs * d / 2);
    CHECK(crossed_genes > pairs * d / 2);
    CHECK(worst <= 1e-10);
  }
  GaParams params;
  Eigen::MatrixXd c1, c2;
  CHECK_THROWS_AS(detail::gaBreed(params, lb, ub, p1, p2, u, crossed, coin, v1, v2, c1, c2, 3), ParameterError);
  const Eigen::MatrixXd few = p1.leftCols(3);
  CHECK_THROWS_AS(detail::gaBreed(params, lb, ub, few, p2, u, crossed, coin, v1, v2, c1, c2, 1), ParameterError);
}
