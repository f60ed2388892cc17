#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "arcik/errors.hpp"
#include "arcik/cost/closeness_term.hpp"
#include "arcik/ik/solvers/levenberg_marquardt.hpp"
#include "arcik/ik/solvers/pso_lm.hpp"
#include "arcik/ik/rng.hpp"
#include "arcik/kinematics/forward_kinematics.hpp"
#include "arcik/model/presets.hpp"
#include "ik/solvers/restarts.hpp"
#include "support/test_robots.hpp"

using namespace arcik;

namespace {
// The tip of a uniform random configuration of `robot`: a reachable target.
Eigen::Vector3d randomTarget(const Robot& robot, Rng& rng) {
  Eigen::VectorXd q(robot.numVariables());
  for (int j = 0; j < q.size(); ++j) q[j] = rng.uniform(robot.lowerBounds()[j], robot.upperBounds()[j]);
  return tipPosition(robot, q);
}

// stop_at_tolerance at 1e-6 mm, seeded with the goal's index.
SolveOptions tightStop(int i) {
  SolveOptions o;
  o.seed = static_cast<std::uint64_t>(i);
  o.tolerance_mm = 1e-6;
  o.stop_at_tolerance = true;
  return o;
}

std::string fieldOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ParameterError& e) {
    return e.field();
  }
  return "";
}
}  // namespace

TEST_CASE("PSO parameters are validated", "[solver][pso]") {
  auto with = [](auto set) { return fieldOf([&] { PsoParams p; set(p); PsoSolver s(p); }); };
  CHECK(with([](PsoParams& p) { p.inertia = 1.0; }) == "PsoParams::inertia");
  CHECK(with([](PsoParams& p) { p.inertia = NAN; }) == "PsoParams::inertia");
  CHECK(with([](PsoParams& p) { p.cognitive = -0.1; }) == "PsoParams::cognitive");
  CHECK(with([](PsoParams& p) { p.social = 5; }) == "PsoParams::social");
  CHECK(with([](PsoParams& p) { p.social = 0; p.cognitive = 0; }) == "PsoParams::social");
  CHECK(with([](PsoParams& p) { p.max_velocity = 0; }) == "PsoParams::max_velocity");
  CHECK(with([](PsoParams& p) { p.max_velocity = 1.5; }) == "PsoParams::max_velocity");
  CHECK(with([](PsoParams&) {}).empty());
}

TEST_CASE("LM and hybrid parameters are validated", "[solver][lm]") {
  auto lm = [](auto set) { return fieldOf([&] { LmParams p; set(p); LmSolver s(p); }); };
  CHECK(lm([](LmParams& p) { p.max_iterations = 0; }) == "LmParams::max_iterations");
  CHECK(lm([](LmParams& p) { p.initial_damping = 0; }) == "LmParams::initial_damping");
  CHECK(lm([](LmParams& p) { p.min_step = -1; }) == "LmParams::min_step");
  CHECK(lm([](LmParams& p) { p.max_damping = INFINITY; }) == "LmParams::max_damping");
  CHECK(lm([](LmParams& p) { p.stall_iterations = -1; }) == "LmParams::stall_iterations");
  CHECK(lm([](LmParams& p) { p.stall_iterations = kMaxStallIterations + 1; }) == "LmParams::stall_iterations");
  CHECK(lm([](LmParams& p) { p.stall_decrease = 1.0; }) == "LmParams::stall_decrease");
  CHECK(lm([](LmParams& p) { p.gradient_tolerance = -1e-3; }) == "LmParams::gradient_tolerance");
  CHECK(lm([](LmParams& p) { p.gradient_tolerance = NAN; }) == "LmParams::gradient_tolerance");
  auto hy = [](auto set) { return fieldOf([&] { PsoLmParams p; set(p); PsoLmSolver s(p); }); };
  CHECK(hy([](PsoLmParams& p) { p.polish_every = 0; }) == "PsoLmParams::polish_every");
  CHECK(hy([](PsoLmParams& p) { p.restart_samples = 0; }) == "PsoLmParams::restart_samples");
  CHECK(hy([](PsoLmParams& p) { p.restart_exclusion = -0.1; }) == "PsoLmParams::restart_exclusion");
  CHECK(hy([](PsoLmParams& p) { p.restart_exclusion = 1.5; }) == "PsoLmParams::restart_exclusion");
  CHECK(hy([](PsoLmParams& p) { p.restart_exclusion = NAN; }) == "PsoLmParams::restart_exclusion");
  CHECK(hy([](PsoLmParams& p) { p.restart_samples = 1; p.restart_exclusion = 0.0; }).empty());
  CHECK(hy([](PsoLmParams& p) { p.pso.inertia = -1; }) == "PsoParams::inertia");
  CHECK(hy([](PsoLmParams& p) { p.lm.max_iterations = -3; }) == "LmParams::max_iterations");
}

TEST_CASE("the hybrid converges to 1e-6 mm on random reachable targets", "[solver][pso_lm]") {
  const Robot robot = dcmSCdcr();
  const PsoLmSolver solver;
  Rng rng(2024);
  int converged = 0;
  const int n = 200;
  for (int i = 0; i < n; ++i) {
    SolveOptions o = tightStop(i);
    o.stop_at_tolerance = false;
    const SolveResult r = solver.solve(IkProblem(robot, randomTarget(robot, rng)), o);
    converged += r.converged();
    CHECK(robot.withinBounds(r.q));
  }
  CHECK(converged == n);
}

TEST_CASE("LM polishes to machine precision from a nearby start", "[solver][lm]") {
  const Robot robot = dcmSCdcr();
  Eigen::VectorXd q(4);
  q << 0.5, 0.7, -0.3, 1.2;
  SolveOptions o;
  o.initial_guess = q + Eigen::VectorXd::Constant(4, 0.05);
  o.tolerance_mm = 1e-10;
  o.iterations = 1;
  const SolveResult r = LmSolver().solve(IkProblem(robot, tipPosition(robot, q)), o);
  CHECK(r.converged());
  CHECK(r.error_mm < 1e-10);
  CHECK(r.evaluations < 20 * (1 + 4));  // quadratic convergence: a handful of Jacobians (1 + n each)
}

// ------------------------------------------------------------------ budget semantics (LM, pso_lm)

namespace {
const Eigen::Vector3d kPaperTarget(60, 60, 270);  // Djedili et al., section 4
}  // namespace

TEST_CASE("lm and pso_lm with stop_at_tolerance=false spend the whole budget", "[solver][lm][pso_lm]") {
  const IkProblem problem(dcmSCdcr(), kPaperTarget);
  const LmSolver lm;
  const PsoLmSolver hybrid;
  for (const Solver* solver : {static_cast<const Solver*>(&lm), static_cast<const Solver*>(&hybrid)}) {
    INFO(solver->name());
    SolveOptions o;
    o.seed = 3;
    // The iterations: every one is run, converged or not.
    const SolveResult full = solver->solve(problem, o);
    CHECK(full.converged());
    CHECK(full.iterations == o.iterations);
    CHECK(full.history.size() == static_cast<std::size_t>(o.iterations) + 1);
    // stop_at_tolerance ends the same search at its first converged evaluation.
    o.stop_at_tolerance = true;
    const SolveResult early = solver->solve(problem, o);
    CHECK(early.converged());
    CHECK(early.iterations < o.iterations);
    CHECK(early.evaluations < full.evaluations);
    // An evaluation cap: never exceeded, and the search stops only when it cannot pay for the
    // next residual with its Jacobian (1 + n evaluations).
    o.stop_at_tolerance = false;
    o.iterations = 1000000;
    o.max_evaluations = 3000;
    const SolveResult capped = solver->solve(problem, o);
    CHECK(capped.converged());
    CHECK(capped.evaluations <= o.max_evaluations);
    CHECK(capped.evaluations > o.max_evaluations - (1 + problem.robot().numVariables()));
    // A time limit: run until it.
    o.max_evaluations = 0;
    o.time_limit_ms = 30.0;
    const SolveResult timed = solver->solve(problem, o);
    CHECK(timed.converged());
    CHECK(timed.time_ms >= 30.0);
    CHECK(timed.iterations > 1);
  }
}

// Hand counts: with LmParams::max_iterations = 1 a local run is the Jacobian at its start and one
// trial step (each of the 3 sampled starts is far from a minimum, so the step is never below
// min_step): 2 residuals with their Jacobians. The analytic position Jacobian is counted as its
// cost, the n residuals of a forward-difference Jacobian (1 + n per residual with it); a term of
// the variables adds one residual per forward-difference column of its rows (1 + 2 n).
TEST_CASE("lm and pso_lm evaluations equal a hand count", "[solver][lm][pso_lm]") {
  const Robot robot = dcmSCdcr();
  const int n = robot.numVariables();
  IkProblem plain(robot, kPaperTarget);
  IkProblem with_term(robot, kPaperTarget);
  with_term.addTerm(std::make_shared<ClosenessTerm>(Eigen::VectorXd::Zero(n), 1e-3));
  LmParams one_step;
  one_step.max_iterations = 1;
  SolveOptions o;
  o.seed = 11;
  o.iterations = 3;
  o.population = 7;
  o.tolerance_mm = 1e-12;  // not reached in one step: no early end in either mode
  const int jac = 1 + n, jac_term = 1 + 2 * n;
  // lm: the start (1), then per iteration the run's Jacobian and its trial (2 each).
  CHECK(LmSolver(one_step).solve(plain, o).evaluations == 1 + 3 * 2 * jac);
  CHECK(LmSolver(one_step).solve(with_term, o).evaluations == 1 + 3 * 2 * jac_term);
  // pso_lm, polishing after every swarm iteration: the swarm's initialisation (population), the
  // first polish (2), then per iteration a swarm step (population) and a polish (2).
  PsoLmParams hp;
  hp.lm = one_step;
  hp.polish_every = 1;
  hp.restart_samples = 1;  // a restart from one uniform point evaluates nothing before its polish
  CHECK(PsoLmSolver(hp).solve(plain, o).evaluations == 7 + 2 * jac + 3 * (7 + 2 * jac));
  CHECK(PsoLmSolver(hp).solve(with_term, o).evaluations == 7 + 2 * jac_term + 3 * (7 + 2 * jac_term));
  // Restarts from the best of 5 points: an iteration is the swarm step (7) and the polish
  // (2 jac), plus the 5 sample points when it restarts (the swarm's best had not improved).
  // Pose goals restart from one uniform point: no samples.
  {
    PsoLmParams sampled = hp;
    sampled.restart_samples = 5;
    auto deltas = [&](const IkProblem& problem, int run) {
      std::vector<long long> d, seen;
      SolveOptions w = o;
      w.callback = [&](const IterationInfo& info) {
        seen.push_back(info.evaluations);
        return true;
      };
      const long long total = PsoLmSolver(sampled).solve(problem, w).evaluations;
      CAPTURE(seen, total);
      CHECK(seen.back() == total);
      for (std::size_t k = 1; k < seen.size(); ++k) d.push_back(seen[k] - seen[k - 1] - run);
      return d;
    };
    const auto position = deltas(plain, 7 + 2 * jac);
    CHECK(position.size() == 3);
    CHECK(std::all_of(position.begin(), position.end(), [](long long e) { return e == 0 || e == 5; }));
    CHECK(std::count(position.begin(), position.end(), 5) >= 1);
    const IkProblem pose(robot, TipGoal::atPose(kPaperTarget, Eigen::Matrix3d::Identity()));
    const auto rotation = deltas(pose, 7 + 2 * jac);
    CHECK(std::all_of(rotation.begin(), rotation.end(), [](long long e) { return e == 0; }));
  }
  // The same counts with stop_at_tolerance (the tolerance is not reached).
  o.stop_at_tolerance = true;
  CHECK(LmSolver(one_step).solve(plain, o).evaluations == 1 + 3 * 2 * jac);
  CHECK(PsoLmSolver(hp).solve(plain, o).evaluations == 7 + 2 * jac + 3 * (7 + 2 * jac));
  // A cap that cannot pay for the next Jacobian ends the search there, below the cap.
  o.stop_at_tolerance = false;
  o.max_evaluations = 1 + jac + 2;
  const SolveResult capped = LmSolver(one_step).solve(plain, o);
  CHECK(capped.evaluations == 1 + jac);
  CHECK(capped.status == SolveStatus::BudgetExhausted);
}

// ------------------------------------------------------- runs that will not converge end early

namespace {
LmParams rulesOff() {
  LmParams p;
  p.stall_iterations = 0;
  p.gradient_tolerance = 0.0;
  return p;
}
}  // namespace

// A target 2 m straight above the base, from a nearly straight start: the run creeps towards the
// straight robot, the point of best approach, where the residual (along z) is orthogonal to every
// Jacobian column (a stationary point with r != 0). Without the tests it spends all its
// max_iterations creeping; the gradient test ends it once the cosines are below 3e-3, within a
// micrometre of the same error.
TEST_CASE("the gradient test ends a run near a stationary point", "[solver][lm]") {
  const IkProblem problem(dcmSCdcr(), Eigen::Vector3d(0, 0, 2000));
  SolveOptions o;
  o.iterations = 1;
  o.initial_guess = Eigen::VectorXd::Constant(4, 0.01);
  const LmParams off = rulesOff();
  LmParams gradient = off;
  gradient.gradient_tolerance = 3e-3;
  const SolveResult full = LmSolver(off).solve(problem, o);
  const SolveResult early = LmSolver(gradient).solve(problem, o);
  const int jac = 1 + problem.robot().numVariables();
  CHECK(full.evaluations == 1 + (off.max_iterations + 1) * jac);
  CHECK(early.evaluations < full.evaluations / 2);
  CHECK(full.error_mm == Approx(2000.0 - 4 * 90.0).epsilon(1e-6));  // straight up: 2000 mm - reach
  CHECK(early.error_mm == Approx(full.error_mm).epsilon(1e-6));
}

// The stall test by a hand count: stall_iterations = 1 with stall_decrease just below 1 ends a
// run at iteration 2 (the first checked) unless the objective fell a million-fold in one step:
// the start's Jacobian and two trials.
TEST_CASE("the stall test ends a run whose objective stopped falling", "[solver][lm]") {
  const IkProblem problem(dcmSCdcr(), kPaperTarget);
  SolveOptions o;
  o.iterations = 1;
  o.seed = 5;
  o.tolerance_mm = 1e-12;
  LmParams stall = rulesOff();
  stall.stall_iterations = 1;
  stall.stall_decrease = 1.0 - 1e-6;
  const int jac = 1 + problem.robot().numVariables();
  CHECK(LmSolver(stall).solve(problem, o).evaluations == 1 + 3 * jac);
  CHECK(LmSolver(rulesOff()).solve(problem, o).evaluations > 1 + 3 * jac);
}

// Neither test ends a converging run: one local run from each of 300 random starts towards
// reachable targets converges as often with the tests as without (within one run in a hundred),
// and every goal still converges with restarts.
TEST_CASE("the tests keep converging runs", "[solver][lm]") {
  const Robot robot = dcmSCdcr();
  Rng rng(99);
  const LmSolver with, without(rulesOff());
  int ok_with = 0, ok_without = 0, ok_restarts = 0;
  const int n = 300;
  for (int i = 0; i < n; ++i) {
    const IkProblem problem(robot, randomTarget(robot, rng));
    SolveOptions o = tightStop(i);
    o.iterations = 1;
    ok_with += with.solve(problem, o).converged();
    ok_without += without.solve(problem, o).converged();
    o.iterations = 100;
    ok_restarts += with.solve(problem, o).converged();
  }
  CHECK(ok_with >= ok_without - n / 100);
  CHECK(ok_without > n / 2);
  CHECK(ok_restarts == n);
}

// From the straight robot (a saddle for goals just off its axis: the residual along z, the
// columns lateral), a run first creeps sideways with its residual nearly orthogonal to the
// columns. The tests must let it escape: every run that converges with them off converges with
// them on.
TEST_CASE("the tests keep runs that start at a saddle", "[solver][lm]") {
  const Robot robot = dcmSCdcr();
  int lost = 0, converging = 0;
  for (double e = 0.01; e < 20.0; e *= 2.0) {
    for (double z = 200.0; z <= 355.0; z += 15.0) {
      const IkProblem problem(robot, Eigen::Vector3d(e, e, z));
      SolveOptions o;
      o.iterations = 1;
      o.initial_guess = Eigen::VectorXd::Zero(4);
      o.tolerance_mm = 1e-9;
      const bool off = LmSolver(rulesOff()).solve(problem, o).error_mm <= 1e-6;
      const bool on = LmSolver().solve(problem, o).error_mm <= 1e-6;
      converging += off;
      lost += off && !on;
    }
  }
  CHECK(converging > 50);
  CHECK(lost == 0);
}

// ------------------------------------------------------------------------------------ restarts

namespace {
// The exclusion's distance, written out: in units of each variable's range, a full-turn plane
// (the extensible robot's, [-pi, pi]) the shorter way round.
double rangeDistance(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const Robot& robot) {
  double d2 = 0.0;
  for (int j = 0; j < a.size(); ++j) {
    const double range = robot.upperBounds()[j] - robot.lowerBounds()[j];
    double d = std::abs(a[j] - b[j]) / range;
    bool periodic = false;
    for (int k = 0; k < robot.numSections(); ++k)
      periodic = periodic || (robot.section(k).phi_free && robot.phiIndex(k) == j);
    if (periodic) d = std::min(d, 1.0 - d);
    d2 += d * d;
  }
  return std::sqrt(d2);
}
}  // namespace

// The rule, replayed with a second context of the same seed (the same random stream), on a robot
// whose variables have unequal ranges and full-turn planes: a restart draws restart_samples
// uniform points and starts from the best one outside the exclusion of every minimum recorded.
// The minima are placed so that the exclusion's three parts show: one at the best point, one
// across the periodic wrap from the second best (near only the shorter way round), one at 0.4
// range units of a length from the third best (near only in range units: 0.4 x 140 mm).
TEST_CASE("a restart starts from the best sample point away from the minima found", "[solver][pso_lm]") {
  const Robot robot = testing::extensibleOnPlacedBase(120.0, 60.0, 200.0, Eigen::Vector3d(10.0, -5.0, 20.0));
  const int n = robot.numVariables();
  const IkProblem problem(robot, tipPosition(robot, Eigen::VectorXd::Constant(n, 0.0).cwiseMax(robot.lowerBounds())));
  SolveOptions o;
  o.seed = 5;
  PsoLmParams p;
  p.restart_samples = 12;
  p.restart_exclusion = 0.5;
  SearchContext actual(problem, o), replay(problem, o);
  detail::Restarts restarts(actual, p);
  Eigen::MatrixXd x(n, p.restart_samples);
  Eigen::VectorXd f(p.restart_samples);
  for (int i = 0; i < p.restart_samples; ++i) {
    replay.randomPoint(x.col(i));
    f[i] = replay.evaluate(x.col(i));
  }
  std::vector<int> order(static_cast<std::size_t>(p.restart_samples));
  for (int i = 0; i < p.restart_samples; ++i) order[static_cast<std::size_t>(i)] = i;
  std::sort(order.begin(), order.end(), [&](int a, int b) { return f[a] < f[b]; });
  std::vector<Eigen::VectorXd> minima;
  minima.push_back(x.col(order[0]));
  Eigen::VectorXd wrapped = x.col(order[1]);
  const int phi = robot.phiIndex(0);
  wrapped[phi] += wrapped[phi] < 0.0 ? 2.0 * kPi - 0.3 : -(2.0 * kPi - 0.3);  // 0.3 rad the short way
  minima.push_back(wrapped);
  Eigen::VectorXd along = x.col(order[2]);
  const int length = robot.lengthIndex(0);
  along[length] += (along[length] < 130.0 ? 1.0 : -1.0) * 0.4 * 140.0;
  minima.push_back(along);
  for (const auto& m : minima) restarts.addMinimum(m);
  // The three constructed exclusions hold by the written-out distance.
  REQUIRE(rangeDistance(x.col(order[1]), wrapped, robot) < p.restart_exclusion);
  REQUIRE((x.col(order[1]) - wrapped).cwiseQuotient(robot.upperBounds() - robot.lowerBounds()).norm() > 0.9);
  REQUIRE(rangeDistance(x.col(order[2]), along, robot) < p.restart_exclusion);
  REQUIRE((x.col(order[2]) - along).norm() > 50.0);
  int expected = -1;
  for (int i : order) {
    bool near = false;
    for (const auto& m : minima) near = near || rangeDistance(x.col(i), m, robot) < p.restart_exclusion;
    CHECK(restarts.nearMinimum(x.col(i)) == near);
    if (!near) {
      expected = i;
      break;
    }
  }
  REQUIRE(expected >= 0);
  CHECK(expected != order[0]);
  CHECK(expected != order[1]);
  CHECK(expected != order[2]);
  Eigen::VectorXd q(n);
  restarts.start(q);
  CHECK(q == x.col(expected));
  // The next restart draws the next sample: every point of it a recorded minimum gives the best.
  Eigen::MatrixXd y(n, p.restart_samples);
  Eigen::VectorXd g(p.restart_samples);
  for (int i = 0; i < p.restart_samples; ++i) {
    replay.randomPoint(y.col(i));
    g[i] = replay.evaluate(y.col(i));
    restarts.addMinimum(y.col(i));
  }
  int best = 0;
  g.minCoeff(&best);
  restarts.start(q);
  CHECK(q == y.col(best));
}

// The minima are a ring of the latest 64; pose goals and problems with terms restart from
// uniform points and record none.
TEST_CASE("restarts keep the latest 64 minima; pose goals and terms restart uniformly", "[solver][pso_lm]") {
  const Robot robot = dcmSCdcr();
  const IkProblem problem(robot, kPaperTarget);
  SolveOptions o;
  o.seed = 9;
  PsoLmParams p;
  p.restart_exclusion = 0.05;
  {
    SearchContext s(problem, o);
    detail::Restarts restarts(s, p);
    std::vector<Eigen::VectorXd> points(70, Eigen::VectorXd(4));
    for (auto& m : points) s.randomPoint(m);
    for (std::size_t k = 0; k < points.size(); ++k)
      for (std::size_t l = 0; l < k; ++l) REQUIRE(rangeDistance(points[k], points[l], robot) > 0.05);
    for (const auto& m : points) restarts.addMinimum(m);
    for (std::size_t k = 0; k < points.size(); ++k) {
      CAPTURE(k);
      CHECK(restarts.nearMinimum(points[k]) == (k >= 6));
    }
  }
  {
    Eigen::Matrix3d rotation = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX()).toRotationMatrix();
    IkProblem with_term(robot, kPaperTarget);
    with_term.addTerm(std::make_shared<ClosenessTerm>(Eigen::VectorXd::Zero(4), 1e-3));
    for (const IkProblem& problem_k : {IkProblem(robot, TipGoal::atPose(kPaperTarget, rotation)), with_term}) {
      SearchContext s(problem_k, o), replay(problem_k, o);
      detail::Restarts restarts(s, p);
      Eigen::VectorXd q(4), u(4);
      s.randomPoint(q);
      replay.randomPoint(u);
      restarts.addMinimum(q);
      CHECK_FALSE(restarts.nearMinimum(q));
      for (int k = 0; k < 3; ++k) {
        restarts.start(q);
        replay.randomPoint(u);
        CHECK(q == u);
      }
    }
  }
}

// What the rule is for: on the goals whose first polish fails, restarts from the best of a
// sample need fewer evaluations than uniform ones (docs/solvers.md, "Restarts"), every goal
// still converges, and the goals that never restart are solved identically. With the target
// seeds 1-8 instead of 31 the ratio was 0.53-0.67 (0.59 here).
TEST_CASE("restarts from the best of a sample cut the slow goals' evaluations", "[solver][pso_lm]") {
  const Robot robot = dcmSCdcr();
  PsoLmParams uniform;
  uniform.restart_samples = 1;
  const PsoLmSolver sampled, plain(uniform);
  Rng rng(31);
  long long slow_sampled = 0, slow_uniform = 0;
  int ok = 0, slow = 0, same = 0;
  const int n = 2000;
  for (int i = 0; i < n; ++i) {
    const IkProblem problem(robot, randomTarget(robot, rng));
    const SolveOptions o = tightStop(i);
    const SolveResult a = sampled.solve(problem, o), b = plain.solve(problem, o);
    ok += a.converged();
    // The same start and first polish: they part at the first restart.
    if (b.iterations == 0) {
      same += a.evaluations == b.evaluations && a.q == b.q;
      continue;
    }
    ++slow;
    slow_sampled += a.evaluations;
    slow_uniform += b.evaluations;
  }
  CAPTURE(slow, slow_sampled, slow_uniform);
  CHECK(ok == n);
  CHECK(same == n - slow);
  CHECK(slow >= 50);
  CHECK(slow_sampled < 0.8 * slow_uniform);
}

// With a fixed budget (the paper's experiments) the search goes on after converging, restarting
// every iteration: from uniform points then, as before, so a solve whose first polish converges
// is the same bit for bit with or without samples (the samples would cost 20 evaluations a
// restart: 9162 instead of 6342 per solve on the paper's target).
TEST_CASE("restarts are uniform points once the solve has converged", "[solver][pso_lm]") {
  const IkProblem problem(dcmSCdcr(), kPaperTarget);
  PsoLmParams uniform;
  uniform.restart_samples = 1;
  const PsoLmSolver sampled, plain(uniform);
  int identical = 0;
  for (int i = 0; i < 20; ++i) {
    SolveOptions o;
    o.seed = static_cast<std::uint64_t>(i);
    o.tolerance_mm = 1e-6;
    const SolveResult a = sampled.solve(problem, o), b = plain.solve(problem, o);
    CHECK(a.evaluations > 20 * 80);  // the whole budget: 80 swarm iterations and their polishes
    identical += a.q == b.q && a.evaluations == b.evaluations && a.history == b.history;
  }
  CHECK(identical == 20);
}
