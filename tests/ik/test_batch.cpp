// Batch evaluation (IkProblem::objectives, Search::evaluateBatch) and batch solving (solveBatch).
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "arcik/errors.hpp"
#include "arcik/ik/batch.hpp"
#include "arcik/ik/rng.hpp"
#include "arcik/ik/search_context.hpp"
#include "arcik/ik/solver_factory.hpp"
#include "arcik/ik/solvers/pso_lm.hpp"
#include "arcik/kinematics/forward_kinematics.hpp"
#include "arcik/model/presets.hpp"
#include "arcik/seed.hpp"
#include "ik/kernels/evaluation_window.hpp"

using namespace arcik;

namespace {

// A soft term pulling theta_1 towards 0.2 (residual 3 (theta_1 - 0.2)).
class Pull final : public ResidualTerm {
 public:
  std::string name() const override { return "pull"; }
  int size() const override { return 1; }
  void residuals(const Eigen::VectorXd& q, const Eigen::Vector3d& tip, Eigen::Ref<Eigen::VectorXd> out) const override {
    out[0] = 3.0 * (q[0] - 0.2) + 1e-3 * tip.z();
  }
};

// Throws once the solver evaluates a configuration with theta_1 > 1.5 (about one random point in seven).
class Thrower final : public ResidualTerm {
 public:
  std::string name() const override { return "thrower"; }
  int size() const override { return 0; }
  void residuals(const Eigen::VectorXd& q, const Eigen::Vector3d&, Eigen::Ref<Eigen::VectorXd>) const override {
    if (q[0] > 1.5) throw std::runtime_error("thrower: theta_1 > 1.5");
  }
};

std::vector<Eigen::Vector3d> randomTargets(const Robot& robot, int n, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Eigen::Vector3d> targets;
  Eigen::VectorXd q(robot.numVariables());
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < q.size(); ++j) q[j] = rng.uniform(robot.lowerBounds()[j], robot.upperBounds()[j]);
    targets.push_back(tipPosition(robot, q));
  }
  return targets;
}

void checkIdentical(const SolveResult& a, const SolveResult& b) {
  CHECK(a.q == b.q);
  CHECK(a.history == b.history);
  CHECK(a.evaluations == b.evaluations);
  CHECK(a.status == b.status);
  CHECK(a.error_mm == b.error_mm);
}

}  // namespace

TEST_CASE("batch objectives equal the single objective, with and without terms", "[solver][batch]") {
  Rng rng(3);
  IkProblem problem(dcmSCdcr(), Eigen::Vector3d(60, 60, 270));
  for (int with_term = 0; with_term < 2; ++with_term) {
    if (with_term) problem.addTerm(std::make_shared<Pull>());
    auto ws = problem.makeWorkspace();
    for (int n : {1, 5, 20, 37}) {
      Eigen::MatrixXd q(4, n);
      for (int i = 0; i < q.size(); ++i) q.data()[i] = rng.uniform(-2.0, 2.0);
      Eigen::VectorXd f(n), e2(n);
      problem.objectives(q, ws, f, e2);
      for (int i = 0; i < n; ++i) {
        double e2_single;
        const double f_single = problem.objective(q.col(i), ws, &e2_single);
        CHECK(std::abs(f[i] - f_single) <= 1e-12 * std::max(1.0, f_single));
        CHECK(std::abs(e2[i] - e2_single) <= 1e-12 * std::max(1.0, e2_single));
      }
    }
  }
}

TEST_CASE("evaluateBatch keeps evaluate's budget accounting", "[solver][batch]") {
  const IkProblem problem(dcmSCdcr(), Eigen::Vector3d(60, 60, 270));
  SolveOptions o;
  o.max_evaluations = 7;
  SearchContext s(problem, o);
  Eigen::MatrixXd x = Eigen::MatrixXd::Zero(4, 10);
  x(0, 4) = 0.3;  // the best of the evaluated columns
  x(1, 9) = 0.9;  // better still, but past the cap
  Eigen::VectorXd f(10);
  s.evaluateBatch(x, f);
  for (int i = 0; i < 7; ++i) CHECK(std::isfinite(f[i]));
  for (int i = 7; i < 10; ++i) CHECK(f[i] == std::numeric_limits<double>::infinity());
  CHECK(s.best() == x.col(4));
  CHECK(s.bestObjective() == f[4]);
  CHECK(s.stopped());
  s.evaluateBatch(x.leftCols(3), f.head(3));
  CHECK(f.head(3).minCoeff() == std::numeric_limits<double>::infinity());
  const SolveResult r = s.finish("test");
  CHECK(r.evaluations == 7);
  CHECK_THAT(r.message, Catch::Contains("evaluation cap"));
}

namespace {

// Pull, counting its evaluations (single-threaded tests only).
class CountingPull final : public ResidualTerm {
 public:
  std::string name() const override { return "counting pull"; }
  int size() const override { return 1; }
  void residuals(const Eigen::VectorXd& q, const Eigen::Vector3d& tip, Eigen::Ref<Eigen::VectorXd> out) const override {
    ++calls;
    out[0] = 3.0 * (q[0] - 0.2) + 1e-3 * tip.z();
  }
  mutable int calls = 0;
};

}  // namespace

TEST_CASE("evaluateAhead and accept keep evaluate's accounting; unaccepted columns leave no trace", "[solver][batch]") {
  IkProblem problem(dcmSCdcr(), Eigen::Vector3d(60, 60, 270));
  auto term = std::make_shared<CountingPull>();
  problem.addTerm(term);
  auto ws = problem.makeWorkspace();
  Rng rng(8);
  Eigen::MatrixXd x(4, 8);
  for (int i = 0; i < x.size(); ++i) x.data()[i] = rng.uniform(-1.0, 1.0);
  Eigen::VectorXd f_single(8);
  for (int i = 0; i < 8; ++i) f_single[i] = problem.objective(x.col(i), ws);
  Eigen::Index overall;
  f_single.minCoeff(&overall);
  SolveOptions o;
  o.max_evaluations = 4;
  SearchContext s(problem, o);
  term->calls = 0;
  kernels::EvaluationWindow ws_ahead(s, 8, kernels::EvaluationWindow::Rebuild::rest);
  ws_ahead.evaluateAhead(x);
  CHECK(term->calls == 0);  // the terms wait for accept()
  CHECK(s.finish("probe").evaluations == 0);
  SearchContext t(problem, o);
  term->calls = 0;  // s.finish() evaluated its (default) best
  kernels::EvaluationWindow t_ahead(t, 8, kernels::EvaluationWindow::Rebuild::rest);
  t_ahead.evaluateAhead(x);
  // Accept every column but the overall best, in order, until the cap.
  std::vector<int> accepted;
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 8; ++i) {
    if (i == overall) continue;
    const double f = t_ahead.accept(x.col(i), i);
    if (static_cast<int>(accepted.size()) < 4) {
      CHECK(std::abs(f - f_single[i]) <= 1e-12 * std::max(1.0, f_single[i]));
      accepted.push_back(i);
      best = std::min(best, f);
    } else {
      CHECK(f == std::numeric_limits<double>::infinity());
    }
  }
  CHECK(term->calls == 4);
  CHECK(t.bestObjective() == best);
  CHECK(t.best() != x.col(overall));
  CHECK(t.stopped());
  const SolveResult r = t.finish("probe");
  CHECK(r.evaluations == 4);
}

TEST_CASE("solveBatch on 1 and 2 threads equals the sequential solves", "[solver][batch][threads]") {
  const Robot robot = dcmSCdcr();
  const auto targets = randomTargets(robot, 40, 99);
  const IkProblem base(robot, Eigen::Vector3d(0, 0, 360));
  SolveOptions o;
  o.seed = 5;
  o.tolerance_mm = 1e-6;
  for (const std::string name : {"pso_lm", "pso", "abc"}) {
    DYNAMIC_SECTION(name) {
      const auto solver = makeSolver(name);
      const auto one = solveBatch(*solver, base, targets, o, 1);
      const auto two = solveBatch(*solver, base, targets, o, 2);
      const auto many = solveBatch(*solver, base, targets, o, 7);
      REQUIRE(one.size() == targets.size());
      REQUIRE(two.size() == targets.size());
      for (std::size_t i = 0; i < targets.size(); ++i) {
        SolveOptions oi = o;
        oi.seed = batchSeed(o.seed, i);
        const SolveResult direct = solver->solve(base.withTarget(targets[i]), oi);
        checkIdentical(one[i], direct);
        checkIdentical(two[i], direct);
        checkIdentical(many[i], direct);
      }
    }
  }
  CHECK(batchSeed(5, 0) != batchSeed(5, 1));
  CHECK(batchSeed(5, 0) != batchSeed(6, 0));
  CHECK(solveBatch(PsoLmSolver(), base, std::vector<Eigen::Vector3d>{}, o, 2).empty());
  CHECK(solveBatch(PsoLmSolver(), base, std::vector<TipGoal>{}, o, 2).empty());
}

TEST_CASE("solveBatch with a seed per goal equals the single solves with those seeds", "[solver][batch][threads]") {
  const Robot robot = dcmSCdcr();
  const auto targets = randomTargets(robot, 30, 41);
  const IkProblem base(robot, Eigen::Vector3d(0, 0, 360));
  std::vector<TipGoal> goals;
  std::vector<std::uint64_t> seeds;
  for (std::size_t i = 0; i < targets.size(); ++i) {
    goals.push_back(TipGoal::atPosition(targets[i]));
    seeds.push_back(deriveSeed(77, 3, i / 3) + i % 3);  // any seeds: here blocks of three
  }
  SolveOptions o;
  o.seed = 5;  // not used
  o.tolerance_mm = 1e-6;
  const PsoLmSolver solver;
  const auto one = solveBatch(solver, base, goals, seeds, o, 1);
  const auto two = solveBatch(solver, base, goals, seeds, o, 2);
  REQUIRE(one.size() == goals.size());
  for (std::size_t i = 0; i < goals.size(); ++i) {
    SolveOptions oi = o;
    oi.seed = seeds[i];
    const SolveResult direct = solver.solve(base.withGoal(goals[i]), oi);
    checkIdentical(one[i], direct);
    checkIdentical(two[i], direct);
  }
  // With seeds batchSeed(s, i) it is the batch without them.
  std::vector<std::uint64_t> plain;
  for (std::size_t i = 0; i < goals.size(); ++i) plain.push_back(batchSeed(o.seed, i));
  const auto with = solveBatch(solver, base, goals, plain, o, 2);
  const auto without = solveBatch(solver, base, goals, o, 2);
  for (std::size_t i = 0; i < goals.size(); ++i) checkIdentical(with[i], without[i]);
  seeds.pop_back();
  CHECK_THROWS_AS(solveBatch(solver, base, goals, seeds, o, 2), ParameterError);
  try {
    solveBatch(solver, base, goals, seeds, o, 2);
  } catch (const ParameterError& e) {
    CHECK(e.field() == "seeds");
    CHECK(std::string(e.what()).find("29 entries for 30 goals") != std::string::npos);
  }
}

TEST_CASE("solveBatch validates its input and propagates a solve's exception", "[solver][batch][threads]") {
  const Robot robot = dcmSCdcr();
  IkProblem base(robot, Eigen::Vector3d(0, 0, 360));
  const auto targets = randomTargets(robot, 16, 4);
  const PsoLmSolver solver;
  CHECK_THROWS_AS(solveBatch(solver, base, targets, SolveOptions{}, -1), ParameterError);
  SolveOptions bad;
  bad.population = 0;
  CHECK_THROWS_AS(solveBatch(solver, base, targets, bad, 2), ParameterError);
  auto with_nan = targets;
  with_nan[3].x() = NAN;
  CHECK_THROWS_AS(solveBatch(solver, base, with_nan, SolveOptions{}, 2), ParameterError);

  base.addTerm(std::make_shared<Thrower>());
  for (int threads : {1, 2}) {
    try {
      solveBatch(makeSolver("pso").operator*(), base, targets, SolveOptions{}, threads);
      FAIL("no exception");
    } catch (const std::runtime_error& e) {
      CHECK_THAT(e.what(), Catch::Contains("thrower"));
    }
  }
}

TEST_CASE("the default solver converges on the paper's targets", "[solver][pso_lm]") {
  // Experiment 1 (60, 60, 270) and the line of experiment 2, (10 t, 0, 360 - 10 t), t = 0..10.
  std::vector<Eigen::Vector3d> targets{{60, 60, 270}};
  for (int t = 0; t <= 10; ++t) targets.emplace_back(10.0 * t, 0.0, 360.0 - 10.0 * t);
  const IkProblem base(dcmSCdcr(), targets[0]);
  SolveOptions o;
  o.tolerance_mm = 1e-6;
  const auto solver = makeSolver("pso_lm");
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    o.seed = seed;
    for (const auto& r : solveBatch(*solver, base, targets, o, 2)) {
      INFO(r.report());
      CHECK(r.converged());
      CHECK(base.robot().withinBounds(r.q));
    }
  }
}
