// PSO: the asynchronous swarm, whose FK is computed ahead in batches, against a straightforward
// sequential implementation of the same algorithm (one evaluate() per particle, the global best
// updated after each one): the results must be the same bit for bit.

#include <catch2/catch.hpp>
#include <algorithm>
#include <memory>

#include "arcik/cost/closeness_term.hpp"
#include "arcik/ik/search_context.hpp"
#include "arcik/ik/solvers/pso.hpp"
#include "arcik/model/presets.hpp"
#include "support/solver_checks.hpp"

using namespace arcik;

namespace {

const Eigen::Vector3d kPaperTarget(60, 60, 270);  // Djedili et al., section 4

// Kennedy & Eberhart's loop as PsoSolver documents it, particle by particle.
SolveResult sequentialPso(const IkProblem& problem, const SolveOptions& o, const PsoParams& p) {
  SearchContext s(problem, o);
  const int n = s.populationSize(), d = s.dim();
  auto& rng = s.rng();
  Eigen::MatrixXd x;
  Eigen::VectorXd fx;
  s.initPopulation(x, fx, n);
  const Eigen::VectorXd vmax = p.max_velocity * s.range();
  Eigen::MatrixXd v(d, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < d; ++j) v(j, i) = rng.uniform(-vmax[j], vmax[j]);
  Eigen::MatrixXd pbest = x;
  Eigen::VectorXd fpbest = fx;
  Eigen::Index g;
  double fgbest = fpbest.minCoeff(&g);
  Eigen::VectorXd gbest = pbest.col(g), xi(d);
  while (s.nextIteration()) {
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < d; ++j) {
        double r1, r2;
        rng.uniformPair(r1, r2);
        double vj = p.inertia * v(j, i) + p.cognitive * r1 * (pbest(j, i) - x(j, i)) +
                    p.social * r2 * (gbest[j] - x(j, i));
        vj = std::clamp(vj, -vmax[j], vmax[j]);
        double xj = x(j, i) + vj;
        if (xj < s.lower()[j]) {
          xj = s.lower()[j];
          vj = 0.0;
        }
        if (xj > s.upper()[j]) {
          xj = s.upper()[j];
          vj = 0.0;
        }
        v(j, i) = vj;
        xi[j] = xj;
      }
      x.col(i) = xi;
      const double f = s.evaluate(xi);
      if (f < fpbest[i]) {
        fpbest[i] = f;
        pbest.col(i) = xi;
        if (f < fgbest) {
          fgbest = f;
          gbest = xi;
        }
      }
    }
  }
  return s.finish("pso");
}


}  // namespace

TEST_CASE("asynchronous PSO equals the sequential loop bit for bit", "[solver][pso]") {
  const Robot robot = dcmSCdcr();
  const PsoSolver solver;
  REQUIRE_FALSE(solver.params().synchronous);
  for (std::uint64_t seed : {1, 2, 3, 17, 123456789}) {
    SolveOptions o;
    o.seed = seed;
    const IkProblem problem(robot, kPaperTarget);
    testing::checkSameSolve(solver.solve(problem, o), sequentialPso(problem, o, solver.params()));
  }
  SECTION("odd population, evaluation cap inside an iteration, early stop") {
    SolveOptions o;
    o.population = 37;
    o.iterations = 30;
    o.max_evaluations = 37 * 20 + 11;
    const IkProblem problem(robot, Eigen::Vector3d(-40, 25, 250));
    testing::checkSameSolve(solver.solve(problem, o), sequentialPso(problem, o, solver.params()));
    o.max_evaluations = 0;
    o.stop_at_tolerance = true;
    o.tolerance_mm = 0.5;
    testing::checkSameSolve(solver.solve(problem, o), sequentialPso(problem, o, solver.params()));
  }
  SECTION("with an extra term (evaluated on acceptance) and other coefficients") {
    IkProblem problem(robot, kPaperTarget);
    problem.addTerm(std::make_shared<ClosenessTerm>(robot.straightConfiguration(), 0.3));
    PsoParams p;
    p.inertia = 0.4;
    p.social = 2.5;
    p.max_velocity = 0.5;
    for (std::uint64_t seed : {4, 5}) {
      SolveOptions o;
      o.seed = seed;
      testing::checkSameSolve(PsoSolver(p).solve(problem, o), sequentialPso(problem, o, p));
    }
  }
}

TEST_CASE("synchronous PSO stays available and differs from the asynchronous one", "[solver][pso]") {
  PsoParams p;
  p.synchronous = true;
  const IkProblem problem(dcmSCdcr(), kPaperTarget);
  SolveOptions o;
  const SolveResult sync = PsoSolver(p).solve(problem, o), async = PsoSolver().solve(problem, o);
  CHECK(sync.evaluations == async.evaluations);
  CHECK(sync.q != async.q);
  // Within 0.5 mm in the best of 3 seeds (one seed alone missed for 3 of 10,000).
  double best = sync.error_mm;
  for (std::uint64_t seed : {2u, 3u}) {
    o.seed = seed;
    best = std::min(best, PsoSolver(p).solve(problem, o).error_mm);
  }
  CHECK(best < 0.5);
}
