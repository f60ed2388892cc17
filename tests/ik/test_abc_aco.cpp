#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <thread>
#include <vector>

#include "arcik/errors.hpp"
#include "arcik/cost/closeness_term.hpp"
#include "arcik/ik/problem.hpp"
#include "arcik/ik/search_context.hpp"
#include "arcik/ik/solvers/abc.hpp"
#include "arcik/ik/solvers/aco.hpp"
#include "arcik/kinematics/forward_kinematics.hpp"
#include "arcik/model/presets.hpp"
#include "support/solver_checks.hpp"

using namespace arcik;

namespace {

const Eigen::Vector3d kPaperTarget(60, 60, 270);
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Records every configuration the objective is evaluated at (single-threaded tests only: the
// term is const, so it writes through a pointer to a vector the test owns).
class RecordingTerm final : public ResidualTerm {
 public:
  explicit RecordingTerm(std::vector<Eigen::VectorXd>* seen) : seen_(seen) {}
  std::string name() const override { return "recording"; }
  int size() const override { return 0; }
  void residuals(const Eigen::VectorXd& q, const Eigen::Vector3d&, Eigen::Ref<Eigen::VectorXd>) const override {
    seen_->push_back(q);
  }

 private:
  std::vector<Eigen::VectorXd>* seen_;
};

// Karaboga's ABC as AbcSolver documents it (with either update), one visit and one evaluate() at
// a time: the oracle of the solver, which computes the FK of a phase's visits ahead in one batch.
SolveResult sequentialAbc(const IkProblem& problem, const SolveOptions& o, const AbcParams& p) {
  SearchContext s(problem, o);
  const int d = s.dim(), sn = std::max(2, s.populationSize() / 2);
  const long long limit = p.limit > 0 ? p.limit : static_cast<long long>(sn) * d;
  auto& rng = s.rng();
  Eigen::MatrixXd x;
  Eigen::VectorXd fx, v(d), cumulative(sn);
  s.initPopulation(x, fx, sn);
  Eigen::VectorXi trials = Eigen::VectorXi::Zero(sn);
  auto visit = [&](int i) {
    if (p.update == AbcParams::Update::paper) {
      // Djedili et al. Eq. 2: x_new = x_old + r (x_old - x_r), every dimension, r in [0, 1].
      int k = rng.index(sn - 1);
      if (k >= i) ++k;
      const double r = rng.uniform();
      for (int j = 0; j < d; ++j) v[j] = std::clamp(x(j, i) + r * (x(j, i) - x(j, k)), s.lower()[j], s.upper()[j]);
    } else {
      int j, k;
      rng.indexPair(d, sn - 1, j, k);
      if (k >= i) ++k;
      const double phi = rng.uniform(-1.0, 1.0);
      v = x.col(i);
      v[j] = std::clamp(x(j, i) + phi * (x(j, i) - x(j, k)), s.lower()[j], s.upper()[j]);
    }
    const double f = s.evaluate(v);
    if (f < fx[i]) {
      x.col(i) = v;
      fx[i] = f;
      trials[i] = 0;
    } else {
      ++trials[i];
    }
  };
  while (s.nextIteration()) {
    for (int i = 0; i < sn; ++i) visit(i);
    double total = 0.0;
    for (int i = 0; i < sn; ++i) {
      total += fx[i] >= 0.0 ? 1.0 / (1.0 + fx[i]) : 1.0 + std::abs(fx[i]);
      cumulative[i] = total;
    }
    for (int t = 0; t < sn; ++t) {
      int i = 0;
      if (total > 0.0) {
        const double r = rng.uniform() * total;
        while (i < sn - 1 && cumulative[i] <= r) ++i;
      } else {
        i = rng.index(sn);
      }
      visit(i);
    }
    Eigen::Index worn;
    if (trials.maxCoeff(&worn) >= limit) {
      s.randomPoint(v);
      x.col(worn) = v;
      fx[worn] = s.evaluate(v);
      trials[worn] = 0;
    }
  }
  return s.finish("abc");
}


bool withinBounds(const Robot& robot, const Eigen::VectorXd& q) {
  return q.size() == robot.numVariables() && (q.array() >= robot.lowerBounds().array()).all() &&
         (q.array() <= robot.upperBounds().array()).all();
}

void checkEvaluatedWithinBounds(const Solver& solver, const Eigen::Vector3d& target) {
  std::vector<Eigen::VectorXd> seen;
  IkProblem problem(dcmSCdcr(), target);
  problem.addTerm(std::make_shared<RecordingTerm>(&seen));
  SolveOptions o;
  o.seed = 7;
  const SolveResult r = solver.solve(problem, o);
  // Every evaluation, plus the final evaluation of the result.
  REQUIRE(static_cast<long long>(seen.size()) == r.evaluations + 1);
  int outside = 0;
  for (const auto& q : seen) outside += withinBounds(problem.robot(), q) ? 0 : 1;
  CHECK(outside == 0);
  CHECK(withinBounds(problem.robot(), r.q));
}

void checkDeterminism(const Solver& solver) {
  const IkProblem problem(dcmSCdcr(), kPaperTarget);
  SolveOptions o;
  o.seed = 42;
  const SolveResult a = solver.solve(problem, o), b = solver.solve(problem, o);
  CHECK(a.q == b.q);  // bit-identical
  CHECK(a.history == b.history);
  CHECK(a.evaluations == b.evaluations);
  o.seed = 43;
  const SolveResult c = solver.solve(problem, o);
  CHECK(c.q != a.q);
  CHECK(c.history != a.history);
}

void checkUnreachable(const Solver& solver) {
  // The robot is 360 mm long: the closest it gets to (0, 0, 1000) is straight, 640 mm away.
  const IkProblem problem(dcmSCdcr(), Eigen::Vector3d(0, 0, 1000));
  const SolveResult r = solver.solve(problem, SolveOptions{});
  CHECK(r.status != SolveStatus::Converged);
  CHECK(std::isfinite(r.error_mm));
  CHECK(r.error_mm >= 640.0 - 1e-9);
  CHECK(r.error_mm < 645.0);
  CHECK_THAT(r.message, Catch::Contains("residual"));
}

void checkEvaluationCap(const Solver& solver) {
  const IkProblem problem(dcmSCdcr(), kPaperTarget);
  for (long long cap : {5LL, 137LL, 1000LL}) {
    SolveOptions o;
    o.max_evaluations = cap;
    o.tolerance_mm = 0.0;  // never converged, so the cap is what stops it
    const SolveResult r = solver.solve(problem, o);
    CHECK(r.evaluations <= cap);
    CHECK(r.evaluations == cap);  // the default budget is larger than every cap here
    CHECK(r.status == SolveStatus::BudgetExhausted);
    CHECK_THAT(r.message, Catch::Contains("evaluation cap"));
    CHECK(withinBounds(problem.robot(), r.q));
  }
}

void checkCancel(const Solver& solver) {
  const IkProblem problem(dcmSCdcr(), kPaperTarget);
  SolveOptions o;
  int calls = 0;
  o.callback = [&calls](const IterationInfo& info) {
    ++calls;
    CHECK(info.iteration == calls - 1);
    return info.iteration < 3;
  };
  const SolveResult r = solver.solve(problem, o);
  CHECK(r.status == SolveStatus::Cancelled);
  CHECK(r.iterations == 3);
  CHECK(calls == 4);  // after initialisation and iterations 1..3
  CHECK_THAT(r.message, Catch::Contains("cancelled"));
}

void checkThreads(const Solver& solver) {
  const IkProblem problem(dcmSCdcr(), kPaperTarget);
  SolveOptions o1, o2;
  o1.seed = 11;
  o2.seed = 12;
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

template <typename F>
void checkField(F make, const std::string& field) {
  try {
    make();
    FAIL("no ParameterError for " << field);
  } catch (const ParameterError& e) {
    CHECK(e.field() == field);
  }
}

}  // namespace

// ---- ABC ----

TEST_CASE("abc reaches the paper's target", "[solver][abc]") {
  // Karaboga's ABC perturbs one variable per move by a step that does not shrink while the food
  // sources stay spread along the 1-D solution curve, so it converges slowly here: give it
  // 1200 cycles and few scouts (measured over 10,000 seeds: all below 0.5 mm; with 400 cycles
  // 2 % of seeds ended above).
  const AbcSolver solver(AbcParams{1000});
  SolveOptions o;
  o.seed = 1;
  o.iterations = 1200;
  const SolveResult r = solver.solve(IkProblem(dcmSCdcr(), kPaperTarget), o);
  CHECK(r.error_mm < 0.5);
  CHECK(r.solver == "abc");
  const Eigen::VectorXd& theta = r.q;
  CHECK((tipPosition(dcmSCdcr(), theta) - kPaperTarget).norm() == Approx(r.error_mm));
}

TEST_CASE("abc with default parameters improves on its initial colony", "[solver][abc]") {
  // Per seed the final objective is below 1 % of the initial one in 97 % of 10,000 seeds (one
  // ended at 91 %), and the error reaches 19.3 mm: the median over 9 seeds is what holds (no
  // window of 9 seeds violated either bound in 1,111).
  const AbcSolver solver;
  std::vector<double> ratios, errors;
  for (std::uint64_t seed = 1; seed <= 9; ++seed) {
    SolveOptions o;
    o.seed = seed;
    const SolveResult r = solver.solve(IkProblem(dcmSCdcr(), kPaperTarget), o);
    REQUIRE(r.history.size() == 81);
    for (std::size_t i = 1; i < r.history.size(); ++i) CHECK(r.history[i] <= r.history[i - 1]);
    CHECK(r.history.back() < r.history.front());
    ratios.push_back(r.history.back() / r.history.front());
    errors.push_back(r.error_mm);
  }
  std::nth_element(ratios.begin(), ratios.begin() + 4, ratios.end());
  std::nth_element(errors.begin(), errors.begin() + 4, errors.end());
  CHECK(ratios[4] < 1e-2);
  CHECK(errors[4] < 20.0);
}

TEST_CASE("abc spends 2 SN evaluations per cycle plus at most one scout", "[solver][abc]") {
  const IkProblem problem(dcmSCdcr(), kPaperTarget);
  for (int population : {2, 3, 20, 21}) {
    SolveOptions o;
    o.population = population;
    o.iterations = 30;
    const long long sn = std::max(2, population / 2);
    for (int limit : {0, 1, 1000000}) {
      const SolveResult r = AbcSolver(AbcParams{limit}).solve(problem, o);
      CHECK(r.iterations == 30);
      CHECK(r.evaluations >= sn + 30 * 2 * sn);
      CHECK(r.evaluations <= sn + 30 * (2 * sn + 1));
      if (limit == 1) CHECK(r.evaluations > sn + 30 * 2 * sn);  // scouts after any failed trial
    }
  }
}

TEST_CASE("abc evaluates only within the bounds", "[solver][abc]") {
  checkEvaluatedWithinBounds(AbcSolver(), kPaperTarget);
  checkEvaluatedWithinBounds(AbcSolver(), Eigen::Vector3d(300, 300, -100));  // pushes against the bounds
  checkEvaluatedWithinBounds(AbcSolver(AbcParams{1}), Eigen::Vector3d(300, 300, -100));
}

TEST_CASE("abc is deterministic per seed", "[solver][abc]") { checkDeterminism(AbcSolver()); }

TEST_CASE("abc rejects invalid parameters", "[solver][abc]") {
  checkField([] { AbcSolver(AbcParams{-1}); }, "AbcParams::limit");
  checkField([] { AbcParams{-5}.validate(); }, "AbcParams::limit");
  CHECK_NOTHROW(AbcSolver(AbcParams{0}));
  CHECK_NOTHROW(AbcSolver(AbcParams{1}));
}

TEST_CASE("abc's paper update (Eq. 2) is its own deterministic variant within the bounds", "[solver][abc]") {
  AbcParams paper;
  paper.update = AbcParams::Update::paper;
  const AbcSolver solver(paper);
  checkDeterminism(solver);
  checkEvaluatedWithinBounds(solver, kPaperTarget);
  checkEvaluatedWithinBounds(solver, Eigen::Vector3d(300, 300, -100));  // pushes against the bounds
  const IkProblem problem(dcmSCdcr(), kPaperTarget);
  SolveOptions o;
  o.seed = 3;
  const SolveResult a = solver.solve(problem, o), b = AbcSolver().solve(problem, o);
  CHECK(a.history.front() == b.history.front());  // the same initial colony
  CHECK(a.q != b.q);
  CHECK(a.history != b.history);
  CHECK(a.history.back() < a.history.front());  // it does search
  checkField([] {
    AbcParams bad;
    bad.update = static_cast<AbcParams::Update>(7);
    bad.validate();
  }, "AbcParams::update");
}

TEST_CASE("abc's paper update equals the plain loop of Eq. 2 bit for bit", "[solver][abc]") {
  AbcParams p;
  p.update = AbcParams::Update::paper;
  for (std::uint64_t seed : {1, 2, 9}) {
    SolveOptions o;
    o.seed = seed;
    const IkProblem problem(dcmSCdcr(), kPaperTarget);
    testing::checkSameSolve(AbcSolver(p).solve(problem, o), sequentialAbc(problem, o, p));
  }
  SECTION("small colony, scouts, evaluation cap inside a phase, an extra term") {
    p.limit = 2;
    SolveOptions o;
    o.population = 7;
    o.iterations = 50;
    o.max_evaluations = 3 * 2 * 30 + 2;
    IkProblem problem(dcmSCdcr(), Eigen::Vector3d(-40, 25, 250));
    testing::checkSameSolve(AbcSolver(p).solve(problem, o), sequentialAbc(problem, o, p));
    problem.addTerm(std::make_shared<ClosenessTerm>(problem.robot().straightConfiguration(), 0.3));
    testing::checkSameSolve(AbcSolver(p).solve(problem, o), sequentialAbc(problem, o, p));
  }
}

TEST_CASE("abc on an unreachable target", "[solver][abc]") { checkUnreachable(AbcSolver()); }
TEST_CASE("abc respects the evaluation cap", "[solver][abc]") { checkEvaluationCap(AbcSolver()); }
TEST_CASE("abc can be cancelled", "[solver][abc]") { checkCancel(AbcSolver()); }
TEST_CASE("abc solves concurrently with one solver object", "[solver][abc]") { checkThreads(AbcSolver()); }

// ---- ACO_R ----

TEST_CASE("aco reaches the paper's target", "[solver][aco]") {
  // The best of 3 seeds: a single solve ends in a local minimum for 0.44 % of 10,000 seeds; the
  // best of 3 never did (3,333 windows).
  const AcoSolver solver;
  double best = std::numeric_limits<double>::infinity();
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    SolveOptions o;
    o.seed = seed;
    const SolveResult r = solver.solve(IkProblem(dcmSCdcr(), kPaperTarget), o);
    CHECK(r.solver == "aco");
    CHECK((tipPosition(dcmSCdcr(), r.q) - kPaperTarget).norm() == Approx(r.error_mm));
    CHECK(r.evaluations == 20 + 80 * 20);  // k initial solutions, then m ants per iteration
    best = std::min(best, r.error_mm);
  }
  CHECK(best < 0.5);
}

TEST_CASE("aco reaches the paper's target for at least 8 of seeds 1..10", "[solver][aco]") {
  // 4.3 % of 1,000 windows of 10 seeds held one solve above 0.5 mm, one window two, none more.
  const AcoSolver solver;
  const IkProblem problem(dcmSCdcr(), kPaperTarget);
  int within = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    SolveOptions o;
    o.seed = seed;
    within += solver.solve(problem, o).error_mm < 0.5;
  }
  CHECK(within >= 8);
}

TEST_CASE("aco archive size and evaluation count", "[solver][aco]") {
  const IkProblem problem(dcmSCdcr(), kPaperTarget);
  SolveOptions o;
  o.population = 3;
  o.iterations = 10;
  for (int k : {0, 2, 7}) {
    AcoParams p;
    p.archive_size = k;
    const SolveResult r = AcoSolver(p).solve(problem, o);
    CHECK(r.evaluations == (k == 0 ? 3 : k) + 10 * 3);
    CHECK(withinBounds(problem.robot(), r.q));
  }
}

TEST_CASE("aco evaluates only within the bounds", "[solver][aco]") {
  checkEvaluatedWithinBounds(AcoSolver(), kPaperTarget);
  checkEvaluatedWithinBounds(AcoSolver(), Eigen::Vector3d(300, 300, -100));
  AcoParams wide;  // spreads far beyond the range, so the fallback clamp is exercised too
  wide.xi = 50.0;
  wide.q = 1.0;
  checkEvaluatedWithinBounds(AcoSolver(wide), Eigen::Vector3d(300, 300, -100));
}

TEST_CASE("aco is deterministic per seed", "[solver][aco]") { checkDeterminism(AcoSolver()); }

TEST_CASE("aco rejects invalid parameters", "[solver][aco]") {
  for (int k : {-1, 1, 1000001}) {
    AcoParams p;
    p.archive_size = k;
    checkField([p] { AcoSolver{p}; }, "AcoParams::archive_size");
  }
  for (double v : {kNan, kInf, -kInf, 0.0, -0.1}) {
    AcoParams p;
    p.q = v;
    checkField([p] { AcoSolver{p}; }, "AcoParams::q");
    p = AcoParams{};
    p.xi = v;
    checkField([p] { AcoSolver{p}; }, "AcoParams::xi");
  }
  CHECK_NOTHROW(AcoSolver(AcoParams{}));
}

TEST_CASE("aco on an unreachable target", "[solver][aco]") { checkUnreachable(AcoSolver()); }
TEST_CASE("aco respects the evaluation cap", "[solver][aco]") { checkEvaluationCap(AcoSolver()); }
TEST_CASE("aco can be cancelled", "[solver][aco]") { checkCancel(AcoSolver()); }
TEST_CASE("aco solves concurrently with one solver object", "[solver][aco]") { checkThreads(AcoSolver()); }

TEST_CASE("ABC equals Karaboga's sequential loop bit for bit", "[solver][abc]") {
  const Robot robot = dcmSCdcr();
  const AbcSolver solver;
  for (std::uint64_t seed : {1, 2, 3, 17, 123456789}) {
    SolveOptions o;
    o.seed = seed;
    const IkProblem problem(robot, kPaperTarget);
    testing::checkSameSolve(solver.solve(problem, o), sequentialAbc(problem, o, solver.params()));
  }
  SECTION("odd colony, small limit (scouts), evaluation cap inside a phase, early stop") {
    AbcParams p;
    p.limit = 3;
    SolveOptions o;
    o.population = 37;
    o.iterations = 60;
    o.max_evaluations = 18 * 2 * 25 + 7;
    const IkProblem problem(robot, Eigen::Vector3d(-40, 25, 250));
    testing::checkSameSolve(AbcSolver(p).solve(problem, o), sequentialAbc(problem, o, p));
    o.max_evaluations = 0;
    o.stop_at_tolerance = true;
    o.tolerance_mm = 0.5;
    testing::checkSameSolve(AbcSolver(p).solve(problem, o), sequentialAbc(problem, o, p));
  }
  SECTION("with an extra term (evaluated on acceptance)") {
    IkProblem problem(robot, kPaperTarget);
    problem.addTerm(std::make_shared<ClosenessTerm>(robot.straightConfiguration(), 0.3));
    for (std::uint64_t seed : {4, 5}) {
      SolveOptions o;
      o.seed = seed;
      testing::checkSameSolve(solver.solve(problem, o), sequentialAbc(problem, o, solver.params()));
    }
  }
}
